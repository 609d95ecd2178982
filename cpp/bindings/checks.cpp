#include "checks.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace cpgwalk::bindings {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shape_text(const std::vector<py::ssize_t>& shape) {
  std::ostringstream s;
  s << "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s << (i ? ", " : "") << shape[i];
  s << (shape.size() == 1 ? ",)" : ")");
  return s.str();
}

std::vector<py::ssize_t> shape_of(const py::array& a) {
  return std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim());
}

/// A numeric numpy array of exactly `shape`, as contiguous doubles, every entry finite.
DoubleArray checked_array(const py::handle& obj, const std::vector<py::ssize_t>& shape, const char* name) {
  DoubleArray f = numeric_array_arg(obj, name);
  if (shape_of(f) != shape) {
    throw py::value_error(std::string(name) + ": expected shape " + shape_text(shape) + ", got " +
                          shape_text(shape_of(f)));
  }
  const double* d = f.data();
  for (py::ssize_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(d[i])) {
      std::string where;
      if (shape.size() == 1) {
        where = "[" + std::to_string(i) + "]";
      } else {  // (row, col) of a C-ordered matrix
        where = "[" + std::to_string(i / shape[1]) + ", " + std::to_string(i % shape[1]) + "]";
      }
      throw py::value_error(std::string(name) + where + " is not finite (" + std::to_string(d[i]) + ")");
    }
  }
  return f;
}

}  // namespace

DoubleArray numeric_array_arg(const py::handle& obj, const char* name) {
  py::array arr = py::array::ensure(obj);
  if (!arr) throw py::type_error(std::string(name) + ": expected a numpy array or sequence of floats");
  const char kind = arr.dtype().kind();
  // Booleans and strings would cast silently; only numbers are meant.
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(std::string(name) + ": expected a float array, got dtype " +
                         std::string(py::str(arr.dtype())));
  }
  return DoubleArray::ensure(arr);
}

Eigen::VectorXd vector_arg(const py::handle& obj, Eigen::Index n, const char* name) {
  const DoubleArray f = checked_array(obj, {static_cast<py::ssize_t>(n)}, name);
  return Eigen::Map<const Eigen::VectorXd>(f.data(), n);
}

Eigen::MatrixXd matrix_arg(const py::handle& obj, Eigen::Index rows, Eigen::Index cols, const char* name) {
  const DoubleArray f = checked_array(obj, {static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(cols)}, name);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(f.data(), rows, cols);
}

Eigen::Isometry3d rigid_transform_arg(const py::handle& obj, const char* name) {
  const Eigen::Matrix4d m = matrix_arg(obj, 4, 4, name);
  const Eigen::RowVector4d bottom(0, 0, 0, 1);
  if ((m.row(3) - bottom).cwiseAbs().maxCoeff() > 1e-9) {
    throw py::value_error(std::string(name) + ": bottom row must be (0, 0, 0, 1)");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  const double orth = (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-6 || r.determinant() < 0) {
    std::ostringstream s;
    s << name << ": the 3x3 rotation block is not a rotation (max |R^T R - I| = " << orth
      << ", det = " << r.determinant() << ")";
    throw py::value_error(s.str());
  }
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

void check_range(const Eigen::VectorXd& v, double lo, double hi, const char* name) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (v[i] < lo || v[i] > hi) {
      throw py::value_error(std::string(name) + "[" + std::to_string(i) + "] = " + std::to_string(v[i]) +
                            " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }
}

double finite_arg(double v, const char* name) {
  if (!std::isfinite(v)) throw py::value_error(std::string(name) + " is not finite (" + std::to_string(v) + ")");
  return v;
}

double range_arg(double v, double lo, double hi, const char* name, const char* unit) {
  finite_arg(v, name);
  if (!(v >= lo && v <= hi)) {
    std::ostringstream s;
    s << name << " = " << v << " is outside [" << lo << ", " << hi << "]" << (*unit ? " " : "") << unit;
    throw py::value_error(s.str());
  }
  return v;
}

namespace {

std::string type_and_value(const py::handle& obj) {
  std::string r = py::repr(obj);
  if (r.size() > 40) r = r.substr(0, 37) + "...";
  return std::string(py::str(py::type::handle_of(obj).attr("__name__"))) + " " + r;
}

bool is_integer(const py::handle& obj) {
  // numpy integers count; bools do not (True is not a count or a seed).
  return !PyBool_Check(obj.ptr()) && !py::isinstance<py::float_>(obj) && PyIndex_Check(obj.ptr());
}

}  // namespace

double real_arg(const py::handle& obj, const char* name) {
  static const py::handle real = py::object(py::module_::import("numbers").attr("Real")).release();
  if (PyBool_Check(obj.ptr()) || !py::isinstance(obj, real)) {
    throw py::type_error(std::string(name) + ": expected a number, got " + type_and_value(obj));
  }
  return py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(obj)));
}

double number_arg(const py::handle& obj, const char* name) { return finite_arg(real_arg(obj, name), name); }

long long integer_arg(const py::handle& obj, const char* name, long long lo, long long hi) {
  if (!is_integer(obj)) {
    throw py::type_error(std::string(name) + ": expected an integer in [" + std::to_string(lo) + ", " +
                         std::to_string(hi) + "], got " + type_and_value(obj));
  }
  const py::int_ v = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
  if (v < py::int_(lo) || v > py::int_(hi)) {
    throw py::value_error(std::string(name) + " = " + std::string(py::str(v)) + " is outside [" +
                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return v.cast<long long>();
}

std::uint64_t seed_arg(const py::handle& obj, const char* name) {
  const char* range = "[0, 2**64 - 1]";
  if (!is_integer(obj)) {
    throw py::type_error(std::string(name) + ": expected an integer in " + range + ", got " + type_and_value(obj));
  }
  const py::int_ v = py::reinterpret_steal<py::int_>(PyNumber_Index(obj.ptr()));
  if (v < py::int_(0) || v > py::int_(std::numeric_limits<std::uint64_t>::max())) {
    throw py::value_error(std::string(name) + " = " + std::string(py::str(v)) + " is outside " + range);
  }
  return v.cast<std::uint64_t>();
}

}  // namespace cpgwalk::bindings
