// Argument checks shared by every binding file: numpy arrays of the expected shape and a
// numeric dtype, finite values, ranges, rigid transforms. Errors name the argument, so a
// Python caller sees which input was wrong (TypeError for the dtype, ValueError otherwise).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>

namespace cpgwalk::bindings {

namespace py = pybind11;

/// A 1-D float array of length n as an Eigen vector; rejects other shapes, non-numeric
/// dtypes and non-finite entries.
Eigen::VectorXd vector_arg(const py::handle& obj, Eigen::Index n, const char* name);

/// A (rows, cols) float array, finite, as an Eigen matrix.
Eigen::MatrixXd matrix_arg(const py::handle& obj, Eigen::Index rows, Eigen::Index cols, const char* name);

/// A 4x4 homogeneous rigid transform: bottom row (0, 0, 0, 1), orthonormal rotation with
/// determinant +1 (to 1e-6, so a matrix that went through float32 still passes).
Eigen::Isometry3d rigid_transform_arg(const py::handle& obj, const char* name);

/// Every entry of v in [lo, hi].
void check_range(const Eigen::VectorXd& v, double lo, double hi, const char* name);

/// A finite scalar, or ValueError naming it.
double finite_arg(double v, const char* name);

/// v in [lo, hi] (finite), or ValueError naming it, the range and the unit.
double range_arg(double v, double lo, double hi, const char* name, const char* unit);

/// A Python real number (int or float; not bool, not str), finite: TypeError naming the
/// argument and the type given, ValueError if not finite. Taking arguments as objects
/// keeps pybind's "incompatible function arguments" dump away from the caller.
double number_arg(const py::handle& obj, const char* name);

/// As number_arg, but NaN and inf pass (for callees that name them better themselves).
double real_arg(const py::handle& obj, const char* name);

/// A Python integer (not bool) in [lo, hi]: TypeError for another type, ValueError outside.
long long integer_arg(const py::handle& obj, const char* name, long long lo, long long hi);

/// A seed: a Python integer in [0, 2**64 - 1] (the engine's RNGs take 64 bits).
std::uint64_t seed_arg(const py::handle& obj, const char* name);

/// Any-shaped numeric array (or a scalar) as contiguous doubles; used for time arrays.
py::array_t<double, py::array::c_style | py::array::forcecast> numeric_array_arg(const py::handle& obj,
                                                                                  const char* name);

/// A copy of a fixed-size C++ array as a 1-D numpy array.
template <std::size_t N>
py::array_t<double> to_numpy(const std::array<double, N>& a) {
  py::array_t<double> out(static_cast<py::ssize_t>(N));
  std::copy(a.begin(), a.end(), out.mutable_data());
  return out;
}

/// A 1-D numpy array as a fixed-size C++ array (checked like vector_arg).
template <std::size_t N>
std::array<double, N> array_arg(const py::handle& obj, const char* name) {
  const Eigen::VectorXd v = vector_arg(obj, static_cast<Eigen::Index>(N), name);
  std::array<double, N> a{};
  for (std::size_t i = 0; i < N; ++i) a[i] = v[static_cast<Eigen::Index>(i)];
  return a;
}

}  // namespace cpgwalk::bindings
