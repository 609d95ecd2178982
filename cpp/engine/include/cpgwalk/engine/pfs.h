// Partial Fourier Series oscillators, f(t) = sum_{n=0}^{N} A_n sin(n beta t + phi_n), and
// the LIPM coupling the paper's engine rests on: if the COM follows a PFS, the ZMP
// p = c - c''/omega0^2 is the same series with amplitudes scaled by 1 + (n beta/omega0)^2.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace cpgwalk::engine {

struct PfsTerm {
  double amplitude = 0.0;  // A_n (m, or rad for angles)
  double phase_rad = 0.0;  // phi_n
};

class PfsOscillator {
 public:
  PfsOscillator() = default;
  /// terms[n] is the n-th harmonic of the base angular velocity beta (rad/s).
  PfsOscillator(double beta_rad_s, std::vector<PfsTerm> terms);

  double beta_rad_s() const { return beta_; }
  const std::vector<PfsTerm>& terms() const { return terms_; }
  int harmonics() const { return static_cast<int>(terms_.size()) - 1; }

  double value(double t_s) const;
  double derivative(double t_s) const;         // per second
  double second_derivative(double t_s) const;  // per second squared
  /// The n-th term alone (for plots of the terms).
  double term_value(int n, double t_s) const;

  /// The ZMP series of this COM series under the LIPM with natural frequency omega0.
  PfsOscillator lipm_zmp(double omega0_rad_s) const;

 private:
  double beta_ = 0.0;
  std::vector<PfsTerm> terms_;
};

/// One planar COM-fitting problem over a step of duration T (beta = pi / T): find the COM
/// series whose LIPM ZMP follows `zmp_reference` (sampled at `sample_times_s`) in the
/// least-squares sense, while starting at c0 with velocity v0 and ending at c_end.
struct ComFitProblem {
  double omega0_rad_s = 0.0;
  double beta_rad_s = 0.0;
  int harmonics = 3;
  Eigen::VectorXd sample_times_s;
  Eigen::VectorXd zmp_reference_m;
  double start_position_m = 0.0;
  double start_velocity_mps = 0.0;
  double end_position_m = 0.0;
  double boundary_weight = 30.0;  // residual weight of the boundary conditions (1/m scale)
};

struct ComFitResult {
  PfsOscillator com;
  double rms_zmp_error_m = 0.0;
  double boundary_error_m = 0.0;  // largest of |c(0)-c0|, |c(T)-c_end|, T*|c'(0)-v0|
  int iterations = 0;
  int function_evaluations = 0;
};

/// Nonlinear least squares on (A_0, A_n, phi_n) by Eigen's Levenberg-Marquardt, started at
/// `warm_start` if it has the right number of harmonics (the engine passes the previous
/// step's fit; consecutive steps differ little, so it converges in a few iterations).
ComFitResult fit_com(const ComFitProblem& problem, const PfsOscillator* warm_start = nullptr);

}  // namespace cpgwalk::engine
