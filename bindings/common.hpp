#pragma once
// Shared helpers of the pyhhpso._core bindings: the bind_<group> declarations and the
// checked conversions from Python arrays (errors are ValueError naming the argument).

#include <charconv>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "hhpso/limits.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/types.hpp"

namespace hhpso_py {

namespace py = pybind11;

// One per bindings/<group>.cpp, called in this order from module.cpp.
void bind_limits(py::module_& m);
void bind_terrain(py::module_& m);
void bind_threats(py::module_& m);
void bind_no_fly_zone(py::module_& m);
void bind_scenario(py::module_& m);
void bind_bspline(py::module_& m);
void bind_collision(py::module_& m);
void bind_certification(py::module_& m);
void bind_cost(py::module_& m);
void bind_violations(py::module_& m);
void bind_problem(py::module_& m);
void bind_auto_size(py::module_& m);
void bind_route_seed(py::module_& m);
void bind_planner(py::module_& m);
void bind_trajectory(py::module_& m);
void bind_lcm(py::module_& m);
void bind_sim(py::module_& m);
void bind_isa(py::module_& m);

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A seed from a Python integer in [0, 2^64), or ValueError naming `name` (pybind11's own
/// conversion would raise TypeError for -1 or 2^64).
inline std::uint64_t as_seed(const py::handle& value, const char* name) {
  if (!py::isinstance<py::int_>(value) || py::isinstance<py::bool_>(value))
    throw py::value_error(std::string(name) + " must be an integer in [0, 2**64), got " +
                          py::repr(value).cast<std::string>());
  const py::int_ v = py::reinterpret_borrow<py::int_>(value);
  if (v < py::int_(0) || v >= py::int_(py::module_::import("builtins").attr("pow")(2, 64)))
    throw py::value_error(std::string(name) + " must be an integer in [0, 2**64), got " +
                          py::repr(value).cast<std::string>());
  return v.cast<std::uint64_t>();
}

inline std::string shape_str(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) s << ",";
  s << ")";
  return s.str();
}

/// Shortest text that reads back as the same double (like Python's repr).
inline std::string number_str(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A float64 C-contiguous array from a real-number array-like, or ValueError naming `name`.
/// Floating arrays are taken as they are and integer arrays converted when exact (|v| <=
/// 2^53); bool, complex, string, bytes, object and other arrays are rejected, never cast.
inline Array as_array(const py::handle& obj, const char* name) {
  py::array raw;
  try {
    raw = py::array::ensure(obj);
  } catch (const py::error_already_set&) {
    raw = py::array();
  }
  if (!raw) throw py::value_error(std::string(name) + " must be an array of numbers");
  const char kind = raw.dtype().kind();
  if (kind == 'i' || kind == 'u') {
    if (raw.size() > 0) {
      // Exactly representable as doubles? Compare the extremes, computed in NumPy.
      py::module_ np = py::module_::import("numpy");
      const py::object lo = np.attr("min")(raw), hi = np.attr("max")(raw);
      const py::int_ limit(std::int64_t{1} << 53);
      if (lo < -limit || hi > limit)
        throw py::value_error(std::string(name) + " holds integers beyond +-2**53, which have no exact float value");
    }
  } else if (kind != 'f') {
    const char* what = kind == 'b'                    ? "bool"
                       : kind == 'c'                  ? "complex"
                       : (kind == 'U' || kind == 'S') ? "string"
                       : kind == 'O'                  ? "object"
                                                      : "non-numeric";
    throw py::value_error(std::string(name) + " must be an array of real numbers, got a " + what + " array (dtype " +
                          std::string(py::str(raw.dtype())) + ")");
  }
  if (!py::isinstance<py::array>(obj) && raw.size() > 0) {
    // NumPy turns True into 1.0 inside a list of numbers: look at the items themselves.
    py::module_ np = py::module_::import("numpy");
    const py::object items = np.attr("asarray")(obj, py::arg("dtype") = "O").attr("ravel")();
    const py::object np_bool = np.attr("bool_");
    for (const py::handle item : items)
      if (PyBool_Check(item.ptr()) || py::isinstance(item, np_bool))
        throw py::value_error(std::string(name) + " must hold real numbers, got the bool " +
                              std::string(py::repr(item)));
  }
  Array a = Array::ensure(raw);
  if (!a) throw py::value_error(std::string(name) + " must be an array of numbers");
  return a;
}

/// A real number from a Python float or int (not bool, not a string), finite, within
/// [lo, hi]; else ValueError naming `name`.
inline double to_real(const py::handle& obj, const char* name, double lo, double hi) {
  if (PyBool_Check(obj.ptr()) || !(PyFloat_Check(obj.ptr()) || PyLong_Check(obj.ptr()) ||
                                   py::isinstance(obj, py::module_::import("numbers").attr("Real"))))
    throw py::value_error(std::string(name) + " must be a number, got " + std::string(py::repr(obj)));
  const double v = PyFloat_AsDouble(obj.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " is too large for a float: " + std::string(py::repr(obj)));
  }
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream s;
    s << name << " must be finite and in [" << number_str(lo) << ", " << number_str(hi) << "], got " << number_str(v);
    throw py::value_error(s.str());
  }
  return v;
}

/// An integer from a Python int (not bool, not a float) within [lo, hi]; else ValueError
/// naming `name` (before pybind11's own conversion could give a TypeError).
inline long long to_integer(const py::handle& obj, const char* name, long long lo, long long hi) {
  if (PyBool_Check(obj.ptr()) || !py::isinstance(obj, py::module_::import("numbers").attr("Integral")))
    throw py::value_error(std::string(name) + " must be an integer, got " + std::string(py::repr(obj)));
  const py::object index = py::reinterpret_steal<py::object>(PyNumber_Index(obj.ptr()));
  int overflow = 0;
  const long long v = index ? PyLong_AsLongLongAndOverflow(index.ptr(), &overflow) : 0;
  if (PyErr_Occurred()) PyErr_Clear();
  if (!index || overflow != 0 || v < lo || v > hi)
    throw py::value_error(std::string(name) + " must be an integer in [" + std::to_string(lo) + ", " +
                          std::to_string(hi) + "], got " + std::string(py::repr(obj)));
  return v;
}

/// A bool from a Python bool only (strict='no' is an error, not True).
inline bool to_flag(const py::handle& obj, const char* name) {
  if (!PyBool_Check(obj.ptr()))
    throw py::value_error(std::string(name) + " must be True or False, got " + std::string(py::repr(obj)));
  return obj.ptr() == Py_True;
}

/// A Python str as UTF-8, or ValueError naming `name` (None, bytes, lone surrogates).
inline std::string to_text(const py::handle& obj, const char* name) {
  if (!PyUnicode_Check(obj.ptr()))
    throw py::value_error(std::string(name) + " must be a str, got " +
                          std::string(py::str(obj.get_type().attr("__name__"))));
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(obj.ptr(), &size);
  if (!data) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + " is not valid Unicode text (a lone surrogate?)");
  }
  return std::string(data, static_cast<std::size_t>(size));
}

/// The penalty factor r of F + r CV, checked.
inline double to_penalty(const py::handle& obj) { return to_real(obj, "r", 0.0, hhpso::Limits::kMaxPenalty); }

/// Throws ValueError naming the first non-finite entry of a (rows × cols) block.
/// A 1-D array passes rows = 1 and `matrix` = false (the message then says name[j]).
inline void require_finite(const double* data, py::ssize_t rows, py::ssize_t cols, const char* name,
                           bool matrix = true) {
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t j = 0; j < cols; ++j) {
      const double v = data[i * cols + j];
      if (!std::isfinite(v)) {
        std::ostringstream s;
        s << name;
        if (matrix) s << "[" << i << "]";
        s << "[" << j << "]";
        s << " must be finite, got " << number_str(v);
        throw py::value_error(s.str());
      }
    }
}

/// An (n, cols) array with n >= min_rows, all finite.
inline Array as_matrix(const py::handle& obj, const char* name, py::ssize_t cols, py::ssize_t min_rows) {
  Array a = as_array(obj, name);
  if (a.ndim() != 2 || a.shape(1) != cols || a.shape(0) < min_rows) {
    std::ostringstream s;
    s << name << " must be an (n, " << cols << ") array";
    if (min_rows > 0) s << " with n >= " << min_rows;
    s << ", got shape " << shape_str(a);
    throw py::value_error(s.str());
  }
  require_finite(a.data(), a.shape(0), cols, name);
  return a;
}

/// An (n, 3) point list with n >= min_rows, all finite, as hhpso::Points.
inline hhpso::Points to_points(const py::handle& obj, const char* name, py::ssize_t min_rows) {
  Array a = as_matrix(obj, name, 3, min_rows);
  hhpso::Points p(a.shape(0), 3);
  if (a.shape(0) > 0) std::copy(a.data(), a.data() + a.size(), p.data());
  return p;
}

/// A 1-D array of exactly `size` finite values.
inline Eigen::VectorXd to_vector(const py::handle& obj, const char* name, py::ssize_t size) {
  Array a = as_array(obj, name);
  if (a.ndim() != 1 || a.shape(0) != size) {
    std::ostringstream s;
    s << name << " must be a 1-D array of " << size << " values, got shape " << shape_str(a);
    throw py::value_error(s.str());
  }
  require_finite(a.data(), 1, size, name, false);
  Eigen::VectorXd v(size);
  std::copy(a.data(), a.data() + size, v.data());
  return v;
}

/// A point of 3 finite coordinates within +-Limits::kMaxCoordinate.
inline hhpso::Vector3 to_point(const py::handle& obj, const char* name) {
  Eigen::VectorXd v = to_vector(obj, name, 3);
  for (int d = 0; d < 3; ++d)
    if (std::abs(v[d]) > hhpso::Limits::kMaxCoordinate)
      throw py::value_error(std::string(name) + "[" + std::to_string(d) + "] must be within +-" +
                            number_str(hhpso::Limits::kMaxCoordinate) + ", got " + number_str(v[d]));
  return hhpso::Vector3(v[0], v[1], v[2]);
}

/// Every entry of an (n, 3)-style row-major block inside the world box (axis = column % 3).
inline void require_in_world(const double* data, py::ssize_t rows, py::ssize_t cols, const hhpso::WorldBox& w,
                             const char* name) {
  const double lo[3] = {w.x_min, w.y_min, w.z_min}, hi[3] = {w.x_max, w.y_max, w.z_max};
  for (py::ssize_t i = 0; i < rows; ++i)
    for (py::ssize_t j = 0; j < cols; ++j) {
      const double v = data[i * cols + j];
      if (!(v >= lo[j % 3] && v <= hi[j % 3])) {
        std::ostringstream s;
        s << name << "[" << i << "][" << j << "] = " << number_str(v) << " is outside the world box " << w.describe();
        throw py::value_error(s.str());
      }
    }
}

}  // namespace hhpso_py
