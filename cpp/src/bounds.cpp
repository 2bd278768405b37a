#include "hhpso/bounds.hpp"

#include <algorithm>

#include "hhpso/error.hpp"
#include "hhpso/random.hpp"

namespace hhpso {

std::string to_string(BoundsHandling handling) {
  switch (handling) {
    case BoundsHandling::Clamp: return "clamp";
    case BoundsHandling::Reflect: return "reflect";
    case BoundsHandling::Random: return "random";
  }
  return "clamp";
}

BoundsHandling bounds_handling_from_string(const std::string& name) {
  if (name == "clamp") return BoundsHandling::Clamp;
  if (name == "reflect") return BoundsHandling::Reflect;
  if (name == "random") return BoundsHandling::Random;
  throw InvalidInput("bounds must be one of clamp, reflect, random, got '" + name + "'");
}

void enforce_bounds(double* x, double* v, const double* lower, const double* upper, int dim, BoundsHandling handling,
                    std::mt19937_64& rng) {
  for (int d = 0; d < dim; ++d) {
    const double lo = lower[d], hi = upper[d];
    double xd = x[d];
    if (xd >= lo && xd <= hi) continue;
    switch (handling) {
      case BoundsHandling::Clamp:
        xd = xd > hi ? hi : lo;  // NaN goes to the lower bound
        if (v) v[d] = 0.0;
        break;
      case BoundsHandling::Reflect:
        xd = xd > hi ? hi - (xd - hi) : lo + (lo - xd);
        xd = std::min(std::max(xd, lo), hi);
        if (v) v[d] = -v[d];
        break;
      case BoundsHandling::Random:
        xd = hi > lo ? uniform(rng, lo, hi) : lo;
        if (v) v[d] = 0.0;
        break;
    }
    // NaN positions (an unbounded velocity) end on the lower bound rather than propagate.
    if (!(xd >= lo && xd <= hi)) xd = lo;
    x[d] = xd;
  }
}

}  // namespace hhpso
