#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hhpso/certification.hpp"
#include "hhpso/evaluation.hpp"
#include "hhpso/types.hpp"

namespace hhpso {

class Problem;

/// What a planner returns. One type for every optimizer (HHPSO, its ablations, baselines).
struct Result {
  std::string algorithm;
  std::uint64_t seed = 0;
  std::string scenario;  ///< the scenario's name
  /// The whole control polygon [S, ξ, T], (m + 1) × 3.
  Points control_points;
  /// The sampled path, n × 3 (w_0 = S, w_{n−1} = T).
  Points waypoints;
  /// Full breakdown on the scenario as given (strict checks included).
  Evaluation evaluation;
  /// FCL's check of the waypoints' polyline (set by plan(): the returned plan).
  Certification certification;
  /// Per iteration: the global best's fitness at r = 10 and its constraint value
  /// (on the scenario as given).
  std::vector<double> history_fitness;
  std::vector<double> history_constraint_value;
  long evaluations = 0;  ///< fitness evaluations, all restarts together
  int iterations = 0;    ///< iterations of the winning run
  int restart = 0;       ///< index of the winning restart
  double time_s = 0.0;   ///< wall time of the whole plan

  /// Fitness at the final penalty r = 10 (eq. 28–29).
  double fitness() const { return evaluation.fitness(kFinalPenalty); }
  bool success() const { return evaluation.success; }
  bool strict_success() const { return evaluation.strict_success; }
  bool certified() const { return certification.certified; }

  /// JSON with top-level keys algorithm seed scenario success strict_success certified
  /// fitness constraint_value objectives constraints certification (zone_clearance,
  /// nearest_zone, terrain_clearance: null when infinite or not certified) waypoints
  /// control_points evaluations time_s history. Numbers are written so that from_json gives the same doubles back.
  std::string to_json(int indent = 2) const;
  /// Parse what to_json wrote; InvalidInput naming the field on malformed input.
  static Result from_json(const std::string& text);
};

/// The order plans are ranked in (among a run's candidates and among restarts): strict
/// success, then success, then fitness at r = 10 (then the lower restart index). True if a
/// is better.
bool better_result(const Result& a, const Result& b);

/// The Result of decision vector ξ on `problem` (control polygon, waypoints, full
/// evaluation); the caller fills the run's bookkeeping (history, evaluations, time).
Result make_result(const Problem& problem, const double* xi, const std::string& algorithm, std::uint64_t seed);

}  // namespace hhpso
