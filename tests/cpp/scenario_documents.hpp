#pragma once
// The scenario JSON tests' document (test_scenario.cpp, test_scenario_bad_input.cpp): a small
// valid one that tests change one piece of at a time, and the check of a refused one.

#include <exception>
#include <initializer_list>
#include <string>
#include <typeinfo>

#include <gtest/gtest.h>

#include "hhpso/error.hpp"
#include "hhpso/scenario.hpp"

namespace hhpso_test {

// A small valid document; tests replace one piece of it at a time.
inline const char* const kValid = R"({
  "name": "unit",
  "map": {"x_min": 0, "x_max": 60, "y_min": 0, "y_max": 40, "z_max": 80},
  "start": [5, 5, 10],
  "goal": [55, 35, 12],
  "terrain": {"type": "flat", "spacing": 2},
  "radars": [{"position": [30, 20], "range": 10}],
  "missiles": [{"position": [20, 30, 1.5], "range": 8}],
  "no_fly_zones": [
    {"shape": "box", "center": [40, 10], "size": [6, 3], "yaw_deg": 30},
    {"shape": "cylinder", "center": [15, 25], "radius": 3, "z_min": 0, "z_max": 20},
    {"shape": "polygon", "vertices": [[45, 25], [50, 25], [48, 30]]}
  ],
  "vehicle": {"h_safe": 4, "theta_max_deg": 60, "climb": [0, -2e-5, 0.5], "glide": [0, 0, -0.4]},
  "radar_model": {"sigma_dbsm": -23.8, "zeta1": 1, "zeta2": 3.75e-6},
  "weights": [0.2, 0.1, 0.3, 0.3, 0.1]
})";

// Replace the first occurrence of `from` in the valid document.
inline std::string with(const std::string& from, const std::string& to) {
  std::string s = kValid;
  const auto pos = s.find(from);
  if (pos == std::string::npos) ADD_FAILURE() << "test bug: '" << from << "' not in the document";
  else s.replace(pos, from.size(), to);
  return s;
}

// Parsing must throw InvalidInput whose message holds every given fragment.
inline void expect_invalid(const std::string& text, std::initializer_list<const char*> fragments) {
  try {
    hhpso::Scenario::from_json(text);
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const hhpso::InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_FALSE(what.empty());
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    for (const char* f : fragments) EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a " << typeid(e).name() << " instead of InvalidInput: " << e.what();
  }
}

}  // namespace hhpso_test
