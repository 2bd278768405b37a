#pragma once

#include <cstdint>
#include <string>

#include "hhpso/scenario.hpp"

namespace hhpso {

/// How to draw a random scenario of the paper's kind (section 4.1; docs/model.md, "The four scenarios").
struct GeneratorOptions {
  int radars = 4;
  int missiles = 4;
  int no_fly_zones = 4;
  bool rugged = false;  ///< Perlin hills instead of flat ground
  std::uint64_t seed = 0;
  double threat_range = 10.0;          ///< radar and missile range (m)
  double start_goal_clearance = 10.0;  ///< start/goal height above terrain (m)
  std::string name = "generated";
};

/// Map 100 m × 100 m, start (5, 5), goal (95, 95). Sites and zones are drawn uniformly in
/// the band 15–85 % of the way along the start–goal line and ±15 m across it, none within
/// 10 m of start or goal; zones are boxes of area U(10, 30) m², aspect ratio ≤ 2, any yaw.
/// The same options give the same scenario.
Scenario generate_scenario(const GeneratorOptions& options);

/// The paper's scenario k (1..4), drawn from fixed seeds. pyhhpso ships these as JSON.
GeneratorOptions paper_scenario_options(int k);

}  // namespace hhpso
