// PfsOscillator: f(t) = sum_n A_n sin(n beta t + phi_n). Evaluated in C++ over whole numpy
// time arrays, so plotting a trajectory or its terms costs one call, not one per sample.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <string>
#include <vector>

#include "bind.h"
#include "checks.h"
#include "cpgwalk/engine/pfs.h"

namespace cpgwalk::bindings {

using engine::PfsOscillator;
using engine::PfsTerm;

namespace {

/// f applied to a scalar time (returns a float) or to every entry of a time array of any
/// shape (returns an array of that shape).
template <class F>
py::object map_times(const py::object& t, F f) {
  if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t)) return py::float_(f(t.cast<double>()));
  const auto a = numeric_array_arg(t, "t_s");
  py::array_t<double> out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  const double* in = a.data();
  double* o = out.mutable_data();
  for (py::ssize_t i = 0; i < a.size(); ++i) o[i] = f(in[i]);
  return out;
}

void check_term(const PfsOscillator& p, int n) {
  if (n < 0 || n > p.harmonics()) {
    throw py::index_error("term n = " + std::to_string(n) + " is outside [0, " + std::to_string(p.harmonics()) + "]");
  }
}

py::array_t<double> column(const PfsOscillator& p, bool phases) {
  py::array_t<double> out(static_cast<py::ssize_t>(p.terms().size()));
  for (std::size_t i = 0; i < p.terms().size(); ++i) {
    out.mutable_data()[i] = phases ? p.terms()[i].phase_rad : p.terms()[i].amplitude;
  }
  return out;
}

}  // namespace

void bind_pfs(py::module_& m) {
  py::class_<PfsOscillator>(m, "PfsOscillator",
                            "Partial Fourier series f(t) = sum_{n=0}^{N} A_n sin(n beta t + phi_n). "
                            "Time arguments are floats or numpy arrays of any shape (s).")
      .def(py::init([](double beta, const py::object& amplitudes, const py::object& phases) {
             const auto a = numeric_array_arg(amplitudes, "amplitudes");
             if (a.ndim() != 1 || a.size() < 1) throw py::value_error("amplitudes: expected a non-empty 1-D array");
             const Eigen::VectorXd amp = vector_arg(amplitudes, a.size(), "amplitudes");
             const Eigen::VectorXd phi = vector_arg(phases, a.size(), "phases_rad");
             std::vector<PfsTerm> terms(static_cast<std::size_t>(a.size()));
             for (Eigen::Index i = 0; i < amp.size(); ++i) terms[i] = {amp[i], phi[i]};
             return PfsOscillator(finite_arg(beta, "beta_rad_s"), std::move(terms));
           }),
           py::arg("beta_rad_s"), py::arg("amplitudes"), py::arg("phases_rad"),
           "amplitudes[n] = A_n, phases_rad[n] = phi_n, n = 0..N.")
      .def_property_readonly("beta_rad_s", &PfsOscillator::beta_rad_s, "base angular velocity (rad/s)")
      .def_property_readonly("harmonics", &PfsOscillator::harmonics, "N: the terms are n = 0..N")
      .def_property_readonly("amplitudes", [](const PfsOscillator& p) { return column(p, false); })
      .def_property_readonly("phases_rad", [](const PfsOscillator& p) { return column(p, true); })
      .def("value", [](const PfsOscillator& p, const py::object& t) { return map_times(t, [&](double s) { return p.value(s); }); },
           py::arg("t_s"))
      .def("derivative",
           [](const PfsOscillator& p, const py::object& t) { return map_times(t, [&](double s) { return p.derivative(s); }); },
           py::arg("t_s"), "per second")
      .def("second_derivative",
           [](const PfsOscillator& p, const py::object& t) {
             return map_times(t, [&](double s) { return p.second_derivative(s); });
           },
           py::arg("t_s"), "per second squared")
      .def("term_value",
           [](const PfsOscillator& p, int n, const py::object& t) {
             check_term(p, n);
             return map_times(t, [&](double s) { return p.term_value(n, s); });
           },
           py::arg("n"), py::arg("t_s"), "The n-th term A_n sin(n beta t + phi_n) alone (IndexError outside 0..N).")
      .def("term_values",
           [](const PfsOscillator& p, const py::object& t) {
             const auto a = numeric_array_arg(t, "t_s");
             std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(p.terms().size())};
             shape.insert(shape.end(), a.shape(), a.shape() + a.ndim());
             py::array_t<double> out(shape);
             double* o = out.mutable_data();
             for (int n = 0; n <= p.harmonics(); ++n) {
               for (py::ssize_t i = 0; i < a.size(); ++i) *o++ = p.term_value(n, a.data()[i]);
             }
             return out;
           },
           py::arg("t_s"), "Every term at once: shape (N + 1,) + t.shape.")
      .def("lipm_zmp",
           [](const PfsOscillator& p, double omega0) {
             if (!(omega0 > 0.0) || !std::isfinite(omega0)) throw py::value_error("omega0_rad_s must be positive and finite");
             return p.lipm_zmp(omega0);
           },
           py::arg("omega0_rad_s"), "The LIPM ZMP series of this COM series: A_n scaled by 1 + (n beta / omega0)^2.")
      .def("__repr__", [](const PfsOscillator& p) {
        return "PfsOscillator(beta_rad_s=" + std::to_string(p.beta_rad_s()) + ", harmonics=" +
               std::to_string(p.harmonics()) + ")";
      });
}

}  // namespace cpgwalk::bindings
