#include "cpgwalk/engine/pfs.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <unsupported/Eigen/LevenbergMarquardt>

namespace cpgwalk::engine {

PfsOscillator::PfsOscillator(double beta_rad_s, std::vector<PfsTerm> terms)
    : beta_(beta_rad_s), terms_(std::move(terms)) {}

double PfsOscillator::term_value(int n, double t) const {
  return terms_[n].amplitude * std::sin(n * beta_ * t + terms_[n].phase_rad);
}

double PfsOscillator::value(double t) const {
  double s = 0.0;
  for (int n = 0; n < static_cast<int>(terms_.size()); ++n) s += term_value(n, t);
  return s;
}

double PfsOscillator::derivative(double t) const {
  double s = 0.0;
  for (int n = 1; n < static_cast<int>(terms_.size()); ++n) {
    const double w = n * beta_;
    s += terms_[n].amplitude * w * std::cos(w * t + terms_[n].phase_rad);
  }
  return s;
}

double PfsOscillator::second_derivative(double t) const {
  double s = 0.0;
  for (int n = 1; n < static_cast<int>(terms_.size()); ++n) {
    const double w = n * beta_;
    s -= terms_[n].amplitude * w * w * std::sin(w * t + terms_[n].phase_rad);
  }
  return s;
}

PfsOscillator PfsOscillator::lipm_zmp(double omega0) const {
  std::vector<PfsTerm> z = terms_;
  for (int n = 0; n < static_cast<int>(z.size()); ++n) {
    const double k = n * beta_ / omega0;
    z[n].amplitude *= 1.0 + k * k;
  }
  return PfsOscillator(beta_, std::move(z));
}

namespace {

// Parameters x = [A_0, A_1, phi_1, ..., A_N, phi_N]. The n = 0 term is the constant A_0
// (its phase is fixed at pi/2 so that sin(phi_0) = 1).
struct ComFitFunctor : Eigen::DenseFunctor<double> {
  const ComFitProblem& p;
  ComFitFunctor(const ComFitProblem& problem)
      : Eigen::DenseFunctor<double>(2 * problem.harmonics + 1,
                                    static_cast<int>(problem.sample_times_s.size()) + 3),
        p(problem) {}

  // Row of the linear maps value/derivative at t for term n with (A, phi).
  int operator()(const InputType& x, ValueType& fvec) const {
    const int m = static_cast<int>(p.sample_times_s.size());
    const double w0sq = p.omega0_rad_s * p.omega0_rad_s;
    const double t_end = M_PI / p.beta_rad_s;
    double c0 = x[0], v0 = 0.0, ce = x[0];
    for (int i = 0; i < m; ++i) fvec[i] = x[0] - p.zmp_reference_m[i];
    for (int n = 1; n <= p.harmonics; ++n) {
      const double a = x[2 * n - 1], ph = x[2 * n], w = n * p.beta_rad_s;
      const double zmp_gain = 1.0 + w * w / w0sq;
      for (int i = 0; i < m; ++i) fvec[i] += a * zmp_gain * std::sin(w * p.sample_times_s[i] + ph);
      c0 += a * std::sin(ph);
      v0 += a * w * std::cos(ph);
      ce += a * std::sin(w * t_end + ph);
    }
    const double wb = p.boundary_weight;
    fvec[m] = wb * (c0 - p.start_position_m);
    fvec[m + 1] = wb * t_end * (v0 - p.start_velocity_mps);
    fvec[m + 2] = wb * (ce - p.end_position_m);
    return 0;
  }

  int df(const InputType& x, JacobianType& jac) const {
    const int m = static_cast<int>(p.sample_times_s.size());
    const double w0sq = p.omega0_rad_s * p.omega0_rad_s;
    const double t_end = M_PI / p.beta_rad_s;
    const double wb = p.boundary_weight;
    jac.setZero();
    for (int i = 0; i < m; ++i) jac(i, 0) = 1.0;
    jac(m, 0) = wb;
    jac(m + 2, 0) = wb;
    for (int n = 1; n <= p.harmonics; ++n) {
      const double a = x[2 * n - 1], ph = x[2 * n], w = n * p.beta_rad_s;
      const double zmp_gain = 1.0 + w * w / w0sq;
      for (int i = 0; i < m; ++i) {
        const double arg = w * p.sample_times_s[i] + ph;
        jac(i, 2 * n - 1) = zmp_gain * std::sin(arg);
        jac(i, 2 * n) = a * zmp_gain * std::cos(arg);
      }
      jac(m, 2 * n - 1) = wb * std::sin(ph);
      jac(m, 2 * n) = wb * a * std::cos(ph);
      jac(m + 1, 2 * n - 1) = wb * t_end * w * std::cos(ph);
      jac(m + 1, 2 * n) = -wb * t_end * a * w * std::sin(ph);
      jac(m + 2, 2 * n - 1) = wb * std::sin(w * t_end + ph);
      jac(m + 2, 2 * n) = wb * a * std::cos(w * t_end + ph);
    }
    return 0;
  }
};

}  // namespace

ComFitResult fit_com(const ComFitProblem& p, const PfsOscillator* warm_start) {
  if (p.harmonics < 1 || p.harmonics > 12) {
    throw std::invalid_argument("COM fit: harmonics must be in [1, 12], got " + std::to_string(p.harmonics));
  }
  if (!(p.omega0_rad_s > 0) || !(p.beta_rad_s > 0) || !std::isfinite(p.omega0_rad_s) ||
      !std::isfinite(p.beta_rad_s)) {
    throw std::invalid_argument("COM fit: omega0 and beta must be positive and finite");
  }
  if (p.sample_times_s.size() != p.zmp_reference_m.size() || p.sample_times_s.size() < 2) {
    throw std::invalid_argument("COM fit: need >= 2 samples with one reference each");
  }
  if (!p.zmp_reference_m.allFinite() || !std::isfinite(p.start_position_m) ||
      !std::isfinite(p.start_velocity_mps) || !std::isfinite(p.end_position_m)) {
    throw std::invalid_argument("COM fit: non-finite reference or boundary condition");
  }
  Eigen::VectorXd x(2 * p.harmonics + 1);
  if (warm_start && warm_start->harmonics() == p.harmonics) {
    x[0] = warm_start->terms()[0].amplitude;
    for (int n = 1; n <= p.harmonics; ++n) {
      x[2 * n - 1] = warm_start->terms()[n].amplitude;
      x[2 * n] = warm_start->terms()[n].phase_rad;
    }
  } else {
    // Cold start: the S-curve from c0 to c_end as the first harmonic, small higher ones
    // (a zero amplitude would make its phase column of the Jacobian vanish).
    x[0] = 0.5 * (p.start_position_m + p.end_position_m);
    x[1] = 0.5 * (p.end_position_m - p.start_position_m);
    x[2] = -M_PI / 2;
    for (int n = 2; n <= p.harmonics; ++n) {
      x[2 * n - 1] = 1e-4;
      x[2 * n] = 0.0;
    }
  }
  ComFitFunctor functor(p);
  Eigen::LevenbergMarquardt<ComFitFunctor> lm(functor);
  lm.setMaxfev(400);
  lm.setXtol(1e-10);
  lm.setFtol(1e-12);
  lm.minimize(x);

  std::vector<PfsTerm> terms(p.harmonics + 1);
  terms[0] = {x[0], M_PI / 2};
  for (int n = 1; n <= p.harmonics; ++n) {
    // Canonical form: non-negative amplitude, phase in (-pi, pi].
    double a = x[2 * n - 1], ph = x[2 * n];
    if (a < 0) {
      a = -a;
      ph += M_PI;
    }
    terms[n] = {a, std::remainder(ph, 2 * M_PI)};
  }
  ComFitResult r;
  r.com = PfsOscillator(p.beta_rad_s, std::move(terms));
  const PfsOscillator zmp = r.com.lipm_zmp(p.omega0_rad_s);
  double sq = 0.0;
  for (int i = 0; i < p.sample_times_s.size(); ++i) {
    const double e = zmp.value(p.sample_times_s[i]) - p.zmp_reference_m[i];
    sq += e * e;
  }
  r.rms_zmp_error_m = std::sqrt(sq / p.sample_times_s.size());
  const double t_end = M_PI / p.beta_rad_s;
  r.boundary_error_m = std::max({std::fabs(r.com.value(0) - p.start_position_m),
                                 std::fabs(r.com.value(t_end) - p.end_position_m),
                                 t_end * std::fabs(r.com.derivative(0) - p.start_velocity_mps)});
  r.iterations = static_cast<int>(lm.iterations());
  r.function_evaluations = static_cast<int>(lm.nfev());
  return r;
}

}  // namespace cpgwalk::engine
