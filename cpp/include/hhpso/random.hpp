#pragma once

// Portable random draws.
//
// std::mt19937_64 is fully specified by the standard, but std::uniform_real_distribution,
// std::normal_distribution and std::cauchy_distribution are not: each standard library
// (libstdc++, libc++, MSVC) uses its own algorithm, so the same seed gives different plans
// depending on which one the planner was built with. These functions turn the engine's
// output into doubles with fixed formulas of our own, so a seed gives the same draws
// everywhere (up to the last-bit accuracy of std::log, std::cos, std::sin and std::tan).

#include <cmath>
#include <cstdint>
#include <random>

namespace hhpso {

/// Uniform double in [0, 1) from the top 53 bits of one engine output.
inline double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Uniform double in [lo, hi): lo + (hi − lo)·uniform01 (one engine output).
inline double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

/// Uniform integer in [0, n) for n >= 1: floor(n·uniform01) (one engine output).
inline int uniform_index(std::mt19937_64& rng, int n) {
  const int k = static_cast<int>(uniform01(rng) * n);
  return k < n ? k : n - 1;
}

/// Standard normal N(0, 1) by the Box–Muller transform: two engine outputs a call, one
/// value returned (the sine half is not kept, so there is no cached state).
inline double standard_normal(std::mt19937_64& rng) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double u1 = 1.0 - uniform01(rng);  // in (0, 1]: log(u1) is finite
  const double u2 = uniform01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
}

/// Two independent standard normals by the Box–Muller transform, both halves kept: two
/// engine outputs for two values (for samplers that need many, as the refinement's CMA-ES).
inline void standard_normal_pair(std::mt19937_64& rng, double& a, double& b) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double u1 = 1.0 - uniform01(rng);
  const double u2 = uniform01(rng);
  const double radius = std::sqrt(-2.0 * std::log(u1));
  a = radius * std::cos(kTwoPi * u2);
  b = radius * std::sin(kTwoPi * u2);
}

/// Cauchy with location 0 and the given scale, by inversion (one engine output).
inline double cauchy(std::mt19937_64& rng, double scale) {
  constexpr double kPi = 3.141592653589793238462643383279;
  return scale * std::tan(kPi * (uniform01(rng) - 0.5));
}

}  // namespace hhpso
