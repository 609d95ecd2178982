// PFS oscillators and the LIPM COM fit.
#include <gtest/gtest.h>

#include <cmath>

#include "cpgwalk/engine/pfs.h"

namespace cpgwalk::engine {
namespace {

TEST(Pfs, LipmZmpEqualsComMinusAccelerationOverOmegaSquared) {
  const PfsOscillator com(M_PI / 0.3, {{0.01, M_PI / 2}, {0.02, -0.4}, {0.004, 1.1}, {0.001, 2.0}});
  const double w0 = std::sqrt(9.81 / 0.5);
  const PfsOscillator zmp = com.lipm_zmp(w0);
  for (double t = 0.0; t < 0.6; t += 0.01) {
    EXPECT_NEAR(zmp.value(t), com.value(t) - com.second_derivative(t) / (w0 * w0), 1e-12);
  }
  // The derivative is consistent with the value.
  const double h = 1e-6;
  EXPECT_NEAR(com.derivative(0.17), (com.value(0.17 + h) - com.value(0.17 - h)) / (2 * h), 1e-6);
  double terms = 0.0;
  for (int n = 0; n <= com.harmonics(); ++n) terms += com.term_value(n, 0.21);
  EXPECT_NEAR(terms, com.value(0.21), 1e-15);
}

ComFitProblem problem_from(const PfsOscillator& com, double w0, double duration) {
  ComFitProblem p;
  p.omega0_rad_s = w0;
  p.beta_rad_s = M_PI / duration;
  p.harmonics = com.harmonics();
  const int m = 48;
  p.sample_times_s.resize(m);
  p.zmp_reference_m.resize(m);
  const PfsOscillator zmp = com.lipm_zmp(w0);
  for (int i = 0; i < m; ++i) {
    p.sample_times_s[i] = (i + 0.5) * duration / m;
    p.zmp_reference_m[i] = zmp.value(p.sample_times_s[i]);
  }
  p.start_position_m = com.value(0.0);
  p.start_velocity_mps = com.derivative(0.0);
  p.end_position_m = com.value(duration);
  return p;
}

TEST(ComFit, RecoversAKnownComFromItsZmp) {
  const double w0 = std::sqrt(9.81 / 0.52), duration = 0.3;
  const PfsOscillator truth(M_PI / duration, {{0.03, M_PI / 2}, {0.012, -1.3}, {0.002, 0.7}, {0.0005, 2.1}});
  const ComFitResult r = fit_com(problem_from(truth, w0, duration));
  EXPECT_LT(r.rms_zmp_error_m, 1e-7);
  EXPECT_LT(r.boundary_error_m, 1e-7);
  for (double t = 0.0; t <= duration; t += 0.005) EXPECT_NEAR(r.com.value(t), truth.value(t), 1e-6);
}

TEST(ComFit, WarmStartConvergesFaster) {
  const double w0 = std::sqrt(9.81 / 0.52), duration = 0.3;
  const PfsOscillator truth(M_PI / duration, {{0.03, M_PI / 2}, {0.012, -1.3}, {0.002, 0.7}, {0.0005, 2.1}});
  const ComFitProblem p = problem_from(truth, w0, duration);
  const ComFitResult cold = fit_com(p);
  // A neighbouring problem (a slightly longer stride), warm-started from the first fit.
  ComFitProblem next = p;
  next.end_position_m += 0.002;
  const ComFitResult warm = fit_com(next, &cold.com);
  const ComFitResult next_cold = fit_com(next);
  EXPECT_LT(warm.function_evaluations, next_cold.function_evaluations);
  EXPECT_NEAR(warm.rms_zmp_error_m, next_cold.rms_zmp_error_m, 1e-5);
}

TEST(ComFit, BadProblemsThrowWithTheReason) {
  ComFitProblem p;
  p.omega0_rad_s = 4.3;
  p.beta_rad_s = 10.0;
  p.sample_times_s = Eigen::VectorXd::LinSpaced(10, 0.0, 0.3);
  p.zmp_reference_m = Eigen::VectorXd::Zero(9);
  EXPECT_THROW(fit_com(p), std::invalid_argument);  // sizes differ
  p.zmp_reference_m = Eigen::VectorXd::Zero(10);
  p.zmp_reference_m[3] = NAN;
  EXPECT_THROW(fit_com(p), std::invalid_argument);
  p.zmp_reference_m[3] = 0.0;
  p.omega0_rad_s = 0.0;
  EXPECT_THROW(fit_com(p), std::invalid_argument);
  p.omega0_rad_s = 4.3;
  p.harmonics = 0;
  EXPECT_THROW(fit_com(p), std::invalid_argument);
}

}  // namespace
}  // namespace cpgwalk::engine
