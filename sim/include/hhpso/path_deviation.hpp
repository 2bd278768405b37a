#pragma once

#include <Eigen/Core>

#include "hhpso/flight_report.hpp"
#include "hhpso/trajectory.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

/// How far a flown path strayed from the planned one, whatever the clock: per flown
/// position its distance to the planned path (the polyline through the planned path at
/// three points per interval of its timing grid), the largest and the RMS over the history. Vehicle metres. Beside the
/// tracking error (against the reference at the same time), it measures a flight of a
/// reference other than the plan's trajectory (its Crazyflie polynomials) against the plan.
struct PathDeviation {
  double max = 0.0, rms = 0.0;

  /// Calls visit(key, value) for each field of the JSON form, in order (the one list of the
  /// keys, as FlightReport::visit_fields).
  template <class Visit>
  void visit_fields(Visit&& visit) const {
    visit("plan_deviation_max_m", max);
    visit("plan_deviation_rms_m", rms);
  }
};

/// Distances of `points` (rows) to the polyline through `path`'s rows (≥ 1): the largest and
/// the RMS; non-finite points are skipped.
PathDeviation path_deviation(const Points& points, const Points& path);
/// The deviation of a flight's history from the planned trajectory's path.
PathDeviation path_deviation(const FlightHistory& history, const Trajectory& planned);

}  // namespace hhpso
