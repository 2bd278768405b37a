#pragma once

#include <random>
#include <string>

namespace hhpso {

/// What happens to a coordinate that leaves the search box [lower, upper]. Shared by every
/// optimizer so that all search the same space in the same way.
enum class BoundsHandling {
  Clamp,    ///< put it on the bound and zero that velocity component
  Reflect,  ///< mirror it back inside and reverse that velocity component
  Random,   ///< redraw it uniformly inside and zero that velocity component
};

std::string to_string(BoundsHandling handling);
/// "clamp", "reflect" or "random"; InvalidInput otherwise.
BoundsHandling bounds_handling_from_string(const std::string& name);

/// Bring x (dim values) back into [lower, upper] with the given rule. `v` (the velocity,
/// may be null) is adjusted as the rule says. `rng` is only used by Random.
void enforce_bounds(double* x, double* v, const double* lower, const double* upper, int dim, BoundsHandling handling,
                    std::mt19937_64& rng);

}  // namespace hhpso
