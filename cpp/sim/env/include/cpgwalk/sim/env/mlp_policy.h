// A trained policy evaluated without Python: its observation normalizer and MLP (mean
// action) from the plain-text export of `cpgwalk export-policy`, computed with Eigen.
//
// File format (whitespace-separated, one header line first):
//   cpgwalk-mlp <2|3>
//   obs_size <O> act_size <A> activation <tanh|elu|relu> layers <L> clip <c> epsilon <e> physics <preset>
//     (format 3 only:) step_adjustment <gain> <max_m> <deadband_m>
//   mean <O numbers>   var <O numbers>
//   then L times: layer <in> <out>  <out x in weights, row-major>  <out biases>
// The last layer is linear; the others apply the activation. `physics` names the preset the
// policy's training ended under (a policy belongs under the solver it learned on); format 1
// files, written before it was recorded, have no such field. `step_adjustment` is the
// engine's step adjustment the policy was trained with (engine::StepAdjustment): an export
// writes it, as format 3, only for a policy trained with it on, so that every other export
// stays the format 2 file it was (and an older reader refuses a format 3 file by its
// version rather than playing the policy without the engine it learned on).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cpgwalk/engine/walk_engine.h"

namespace cpgwalk::sim {

class MlpPolicy {
 public:
  /// Throws std::runtime_error naming the file and what is wrong (missing, wrong header,
  /// truncated, sizes that do not chain, non-finite numbers).
  explicit MlpPolicy(const std::string& path);

  int observation_size() const { return static_cast<int>(mean_.size()); }
  int action_size() const { return action_size_; }
  /// The deterministic action (the Gaussian's mean) for one raw observation.
  Eigen::VectorXd act(const Eigen::VectorXd& raw_observation) const;
  /// The physics preset the policy was trained under; empty for a format 1 file.
  const std::string& physics_preset() const { return physics_preset_; }
  /// The engine's step adjustment the policy was trained with; off (gain 0) for a file
  /// without it (formats 1 and 2).
  const engine::StepAdjustment& step_adjustment() const { return step_adjustment_; }

 private:
  struct Layer {
    Eigen::MatrixXd weight;  // out x in
    Eigen::VectorXd bias;
  };
  std::string path_, activation_, physics_preset_;
  Eigen::VectorXd mean_, inv_std_;
  engine::StepAdjustment step_adjustment_;
  double clip_ = 10.0;
  int action_size_ = 0;
  std::vector<Layer> layers_;
};

}  // namespace cpgwalk::sim
