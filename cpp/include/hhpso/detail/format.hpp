#pragma once

#include <cstdio>
#include <string>

namespace hhpso::detail {

/// A number as error messages quote it: `precision` significant digits, shortest form
/// ("0.5", "1e+20", "nan"). One definition, so every message of the library reads alike.
inline std::string num(double v, int precision = 10) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

}  // namespace hhpso::detail
