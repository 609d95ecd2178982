#include "cpgwalk/sim/mlp_policy.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cpgwalk::sim {
namespace {

class Reader {
 public:
  Reader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw std::runtime_error(path + ": cannot open the policy file");
  }
  std::string word(const char* what) {
    std::string w;
    if (!(in_ >> w)) fail(std::string("truncated: expected ") + what);
    return w;
  }
  void expect(const std::string& w) {
    const std::string got = word(w.c_str());
    if (got != w) fail("expected '" + w + "', found '" + got + "'");
  }
  double number(const char* what) {
    const std::string w = word(what);
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !std::isfinite(v)) fail(std::string("bad number for ") + what + ": '" + w + "'");
    return v;
  }
  int count(const char* what) {
    const double v = number(what);
    if (v < 1 || v > 1e6 || v != std::floor(v)) fail(std::string(what) + " must be a positive integer");
    return static_cast<int>(v);
  }
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(path_ + ": " + why); }

 private:
  std::string path_;
  std::ifstream in_;
};

}  // namespace

MlpPolicy::MlpPolicy(const std::string& path) : path_(path) {
  Reader r(path);
  if (r.word("header") != "cpgwalk-mlp") r.fail("not a cpgwalk MLP export (first word must be 'cpgwalk-mlp')");
  if (r.number("version") != 1) r.fail("unsupported format version");
  r.expect("obs_size");
  const int obs = r.count("obs_size");
  r.expect("act_size");
  action_size_ = r.count("act_size");
  r.expect("activation");
  activation_ = r.word("activation");
  if (activation_ != "tanh" && activation_ != "elu" && activation_ != "relu") r.fail("unknown activation '" + activation_ + "'");
  r.expect("layers");
  const int n_layers = r.count("layers");
  r.expect("clip");
  clip_ = r.number("clip");
  r.expect("epsilon");
  const double eps = r.number("epsilon");
  r.expect("mean");
  mean_.resize(obs);
  for (int i = 0; i < obs; ++i) mean_[i] = r.number("mean");
  r.expect("var");
  inv_std_.resize(obs);
  for (int i = 0; i < obs; ++i) inv_std_[i] = 1.0 / std::sqrt(r.number("var") + eps);
  int width = obs;
  for (int l = 0; l < n_layers; ++l) {
    r.expect("layer");
    const int in = r.count("layer inputs"), out = r.count("layer outputs");
    if (in != width) r.fail("layer " + std::to_string(l) + " takes " + std::to_string(in) + " inputs, the previous gives " + std::to_string(width));
    Layer layer{Eigen::MatrixXd(out, in), Eigen::VectorXd(out)};
    for (int i = 0; i < out; ++i)
      for (int j = 0; j < in; ++j) layer.weight(i, j) = r.number("weight");
    for (int i = 0; i < out; ++i) layer.bias[i] = r.number("bias");
    layers_.push_back(std::move(layer));
    width = out;
  }
  if (width != action_size_) r.fail("the last layer gives " + std::to_string(width) + " outputs, act_size is " + std::to_string(action_size_));
}

Eigen::VectorXd MlpPolicy::act(const Eigen::VectorXd& raw) const {
  if (raw.size() != mean_.size()) {
    throw std::invalid_argument(path_ + ": observation has " + std::to_string(raw.size()) + " entries, the policy takes " +
                                std::to_string(mean_.size()));
  }
  Eigen::VectorXd h = ((raw - mean_).array() * inv_std_.array()).max(-clip_).min(clip_).matrix();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    h = layers_[l].weight * h + layers_[l].bias;
    if (l + 1 == layers_.size()) break;
    if (activation_ == "tanh") h = h.array().tanh().matrix();
    else if (activation_ == "relu") h = h.array().max(0.0).matrix();
    else h = (h.array() > 0).select(h.array(), h.array().exp() - 1.0).matrix();
  }
  return h;
}

}  // namespace cpgwalk::sim
