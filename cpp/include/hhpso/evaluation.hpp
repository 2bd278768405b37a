#pragma once

namespace hhpso {

/// The full breakdown of one path under the paper's model (docs/model.md).
struct Evaluation {
  // Objectives (eq. 8–12).
  double f1_length = 0, f2_altitude = 0, f3_radar = 0, f4_missile = 0, f5_smoothness = 0;
  // Constraints (eq. 13–19), each <= 0 when satisfied, and eq. 20.
  double g1_climb = 0, g2_glide = 0, g3_turn = 0, g4_altitude = 0;
  int h1_nfz = 0;
  /// CV = Σ max(0, g)² + h1 (the bracket of eq. 29).
  double constraint_value = 0;
  /// F = Σ ω_k f_k (eq. 7).
  double objective = 0;
  /// The paper's criterion: CV <= 0.1 and at least 3 of the 5 conditions hold.
  bool success = false;
  /// All five conditions hold and the whole polyline is clear of every no-fly zone (exact)
  /// and at least H_safe above the terrain along every segment. Only set by full evaluations.
  bool strict_success = false;
  /// Strict details: first polyline segment touching a zone (−1: none), and the lowest
  /// clearance above terrain along the whole polyline (NaN when the strict checks did not
  /// run, as in the hot path).
  int first_segment_in_nfz = -1;
  double min_polyline_clearance = 0;

  /// Penalized fitness for penalty factor r (eq. 28–29).
  double fitness(double r) const { return objective + r * constraint_value; }
  /// How many of g1..g4 <= 0 and h1 == 0 hold (0..5).
  int conditions_met() const {
    return (g1_climb <= 0) + (g2_glide <= 0) + (g3_turn <= 0) + (g4_altitude <= 0) + (h1_nfz == 0);
  }
};

/// Penalty factor of eq. 31 at iteration alpha of i_max: r = 10 α² / I_max².
inline double penalty_factor(double alpha, double i_max) { return 10.0 * alpha * alpha / (i_max * i_max); }

/// The penalty factor that reported fitness uses (the schedule's final value).
constexpr double kFinalPenalty = 10.0;
constexpr double kSuccessMaxConstraintValue = 0.1;
constexpr int kSuccessMinConditions = 3;

}  // namespace hhpso
