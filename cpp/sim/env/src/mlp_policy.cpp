#include "cpgwalk/sim/env/mlp_policy.h"

#include "cpgwalk/sim/physics/physics_settings.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cpgwalk::sim {
namespace {

// Whitespace-separated words, each with the line it came from, so that every error can
// say where the file went wrong.
class Reader {
 public:
  Reader(const std::string& path) : path_(path), in_(path) {
    if (!in_) throw std::runtime_error(path + ": cannot open the policy file");
  }
  std::string word(const char* what) {
    if (!next_word()) {
      if (line_ == 0) fail("empty file: not a cpgwalk MLP export");
      fail("truncated after line " + std::to_string(line_) + ": expected " + what);
    }
    return current_;
  }
  void expect(const std::string& w) {
    const std::string got = word(w.c_str());
    if (got != w) fail_here("expected '" + w + "', found '" + got + "'");
  }
  double number(const std::string& what) { return parse(word(what.c_str()), what); }
  /// n numbers, what[0] .. what[n-1]; a short file says how many it holds.
  std::vector<double> numbers(int n, const std::string& what) {
    std::vector<double> v;
    v.reserve(n);
    for (int i = 0; i < n; ++i) {
      if (!next_word()) {
        fail("truncated after line " + std::to_string(line_) + ": " + what + " needs " + std::to_string(n) +
             " numbers, the file ends after " + std::to_string(i));
      }
      v.push_back(parse(current_, what + "[" + std::to_string(i) + "]"));
    }
    return v;
  }
  int count(const char* what) {
    const double v = number(what);
    if (v < 1 || v > 1e6 || v != std::floor(v)) {
      fail_here(std::string(what) + " must be an integer in [1, 1000000], got '" + current_ + "'");
    }
    return static_cast<int>(v);
  }
  const std::string& last() const { return current_; }
  bool more() {
    if (!next_word()) return false;
    pending_ = true;
    return true;
  }
  [[noreturn]] void fail(const std::string& why) const { throw std::runtime_error(path_ + ": " + why); }
  [[noreturn]] void fail_here(const std::string& why) const { fail("line " + std::to_string(line_) + ": " + why); }

 private:
  bool next_word() {
    if (pending_) {
      pending_ = false;
      return true;
    }
    while (!(words_ >> current_)) {
      std::string line;
      if (!std::getline(in_, line)) return false;
      ++line_;
      words_.clear();
      words_.str(line);
    }
    return true;
  }
  double parse(const std::string& w, const std::string& what) const {
    char* end = nullptr;
    const double v = std::strtod(w.c_str(), &end);
    if (end == w.c_str() || *end != '\0' || !std::isfinite(v)) fail_here("bad number for " + what + ": '" + w + "'");
    return v;
  }

  std::string path_, current_;
  std::ifstream in_;
  std::istringstream words_;
  int line_ = 0;
  bool pending_ = false;  // more() read a word ahead
};

// The format 3 field `step_adjustment <gain> <max_m> <deadband_m>`, checked by the engine's
// rule for a named adjustment (the ranges Python's training config accepted).
engine::StepAdjustment read_step_adjustment(Reader& r) {
  r.expect("step_adjustment");
  engine::StepAdjustment sa;
  sa.gain = r.number("step_adjustment gain");
  sa.max_m = r.number("step_adjustment max_m");
  sa.deadband_m = r.number("step_adjustment deadband_m");
  if (const engine::StepAdjustmentViolation bad = engine::check_step_adjustment(sa, true)) {
    r.fail_here("step_adjustment " + bad.message());
  }
  return sa;
}

}  // namespace

MlpPolicy::MlpPolicy(const std::string& path) : path_(path) {
  Reader r(path);
  if (r.word("header") != "cpgwalk-mlp") r.fail("not a cpgwalk MLP export (first word must be 'cpgwalk-mlp')");
  const double version = r.number("version");
  if (version != 1 && version != 2 && version != 3) {
    r.fail_here("unsupported format version '" + r.last() + "' (this reads 1, 2 and 3)");
  }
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
  // clip 0 would zero every observation: a policy blind to its inputs, not a policy.
  if (!(clip_ > 0.0)) r.fail_here("clip must be > 0, got " + std::to_string(clip_));
  r.expect("epsilon");
  const double eps = r.number("epsilon");
  if (!(eps > 0.0)) r.fail_here("epsilon must be > 0, got " + std::to_string(eps));
  if (version >= 2) {
    r.expect("physics");
    physics_preset_ = r.word("physics preset");
    try {
      sim::physics_preset(physics_preset_);  // throws for an unknown name
    } catch (const std::invalid_argument& e) {
      r.fail_here(std::string("physics: ") + e.what());
    }
  }
  if (version >= 3) step_adjustment_ = read_step_adjustment(r);
  r.expect("mean");
  const std::vector<double> mean = r.numbers(obs, "mean");
  mean_ = Eigen::Map<const Eigen::VectorXd>(mean.data(), obs);
  r.expect("var");
  const std::vector<double> var = r.numbers(obs, "var");
  inv_std_.resize(obs);
  for (int i = 0; i < obs; ++i) {
    if (var[i] < 0.0) r.fail_here("var[" + std::to_string(i) + "] is negative (" + std::to_string(var[i]) + ")");
    inv_std_[i] = 1.0 / std::sqrt(var[i] + eps);
  }
  int width = obs;
  for (int l = 0; l < n_layers; ++l) {
    r.expect("layer");
    const int in = r.count("layer inputs"), out = r.count("layer outputs");
    if (in != width) r.fail_here("layer " + std::to_string(l) + " takes " + std::to_string(in) + " inputs, the previous gives " + std::to_string(width));
    if (static_cast<long long>(in) * out > 100'000'000) {
      r.fail_here("layer " + std::to_string(l) + " of " + std::to_string(out) + " x " + std::to_string(in) +
                  " weights is larger than any policy this reads (1e8)");
    }
    const std::string name = "layer " + std::to_string(l);
    const std::vector<double> w = r.numbers(out * in, name + " weights (" + std::to_string(out) + " x " +
                                                          std::to_string(in) + ")");
    const std::vector<double> b = r.numbers(out, name + " biases");
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    Layer layer{Eigen::Map<const RowMajor>(w.data(), out, in), Eigen::Map<const Eigen::VectorXd>(b.data(), out)};
    layers_.push_back(std::move(layer));
    width = out;
  }
  if (width != action_size_) r.fail_here("the last layer gives " + std::to_string(width) + " outputs, act_size is " + std::to_string(action_size_));
  if (r.more()) r.fail_here("unexpected '" + r.word("") + "' after the last layer (is layers right?)");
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
