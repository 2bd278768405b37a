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

/// `message` with control characters shown as \uXXXX: an error quoting the input (a key,
/// a token, a name) stays on one line.
inline std::string printable(const std::string& message) {
  std::string out;
  for (const char c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace hhpso::detail
