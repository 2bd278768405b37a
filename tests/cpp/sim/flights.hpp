#pragma once
// What the simulator's tests share: an open field, straight lines, a held set point, and
// the refusals of bad options and of a start.

#include <cmath>
#include <string>

#include "hhpso/error.hpp"
#include "hhpso/simulator.hpp"

namespace hhpso {

inline Scenario open_field() {
  Scenario s;
  s.terrain = Terrain::flat(0, 0, 100, 100, 10);
  return s;
}

inline Points line(const Vector3& a, const Vector3& b, int n = 6) {
  Points p(n, 3);
  for (int i = 0; i < n; ++i) p.row(i) = (a + (b - a) * (double(i) / (n - 1))).transpose();
  return p;
}

inline TrajectorySample hold(const Vector3& p) {
  TrajectorySample s;
  s.position = p;
  return s;
}

// The InvalidInput message of a simulator built with these options, or "no error".
inline std::string options_error(const VehicleProfile& v, const SimOptions& o) {
  try {
    Simulator sim(open_field(), v, o);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "no error";
}

// The InvalidInput message of a hover at `p` for `duration` s that the simulator refuses,
// or "flown" when it flies it.
inline std::string refusal(Simulator& sim, const Vector3& p, double duration = 1.0) {
  try {
    sim.fly([&](double) { return hold(p); }, duration, p, 0.0, p);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "flown";
}

}  // namespace hhpso
