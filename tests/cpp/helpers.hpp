#pragma once
// Shared helpers of the C++ tests (not part of the library).

#include <cmath>
#include <initializer_list>
#include <string>

#include "hhpso/scenario.hpp"
#include "hhpso/scenario_generator.hpp"
#include "hhpso/types.hpp"

namespace hhpso_test {

/// The paper's scenario k (1..4), generated once per test program.
inline const hhpso::Scenario& paper(int k) {
  static const hhpso::Scenario s[4] = {hhpso::generate_scenario(hhpso::paper_scenario_options(1)),
                                       hhpso::generate_scenario(hhpso::paper_scenario_options(2)),
                                       hhpso::generate_scenario(hhpso::paper_scenario_options(3)),
                                       hhpso::generate_scenario(hhpso::paper_scenario_options(4))};
  return s[k - 1];
}

constexpr double kPi = 3.14159265358979323846;

inline double deg(double d) { return d * kPi / 180.0; }

/// An empty flat 100 m × 100 m world with the paper's start, goal and defaults.
inline hhpso::Scenario flat_world() {
  hhpso::Scenario s;
  s.name = "test";
  s.terrain = hhpso::Terrain::flat(0, 0, 100, 100);
  s.start = hhpso::Vector3(5, 5, 10);
  s.goal = hhpso::Vector3(95, 95, 10);
  return s;
}

/// Waypoints from a list of rows {x, y, z}.
inline hhpso::Points points(std::initializer_list<std::initializer_list<double>> rows) {
  hhpso::Points p(static_cast<Eigen::Index>(rows.size()), 3);
  Eigen::Index i = 0;
  for (const auto& r : rows) {
    Eigen::Index j = 0;
    for (double v : r) p(i, j++) = v;
    ++i;
  }
  return p;
}

/// n evenly spaced points from a to b.
inline hhpso::Points straight(const hhpso::Vector3& a, const hhpso::Vector3& b, int n) {
  hhpso::Points p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) = (a + (b - a) * (double(i) / (n - 1))).transpose();
  return p;
}

/// Eq. 15–16 written out with the paper's default coefficients.
inline double alpha_paper(double z) { return -1.5377e-10 * z * z - 2.6997e-5 * z + 0.4211; }
inline double beta_paper(double z) { return 2.5063e-9 * z * z - 6.3014e-6 * z - 0.3257; }

inline std::string source_path(const std::string& relative) { return std::string(HHPSO_SOURCE_DIR) + "/" + relative; }

}  // namespace hhpso_test
