#pragma once

#include <stdexcept>
#include <string>

namespace hhpso {

/// Thrown for every bad input (scenario files, waypoint arrays, options).
/// The message names the offending field and value, e.g.
/// "radars[3].range must be > 0, got -2". The bindings map it to ValueError.
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace hhpso
