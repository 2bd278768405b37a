#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/bspline.hpp"
#include "hhpso/cost.hpp"
#include "hhpso/limits.hpp"
#include "hhpso/option_fields.hpp"

namespace hhpso {

/// Sizes of the decision problem.
struct ProblemOptions {
  int waypoints = 35;  ///< n, sampled along the spline (4 ..= Limits::kMaxPlanWaypoints)
  /// Decision control points m − 1 (>= 2: a cubic needs 4 with S and T). 4 is the planner's
  /// measured default (docs/results-planner.md).
  int control_points = 4;
  /// Fixed points flown before the start (k × 3, k <= Limits::kMaxLeadIn; none by default):
  /// the paper's replanning puts the previous plan's last points here so that the turning
  /// terms (f5, g3) see the turn at the new start (CostModel::add_lead_in_turn). They must be
  /// finite and inside the world box.
  Points lead_in = Points(0, 3);

  /// The sizes' table (waypoints, control_points): validation, the Python bindings and
  /// pyhhpso.plan's keywords read it. The lead-in, a matrix, is checked apart.
  static const OptionFields<ProblemOptions>& fields();

  /// Throws InvalidInput naming the first bad size and its value (and a lead-in too long or
  /// not finite). The one place the sizes are checked: Problem's constructor and
  /// PlannerOptions::validate() call it; Problem's also checks the lead-in against the world box.
  void validate() const;
};

/// The optimization problem of the paper: decision vector ξ = (p_1 … p_{m−1}) flattened
/// point-major (x1, y1, z1, x2, …), the spline that turns [S, ξ, T] into waypoints, the
/// search bounds and the cost model. Immutable; each thread brings its own Workspace.
class Problem {
 public:
  /// Per-thread scratch so that fitness() allocates nothing.
  struct Workspace {
    explicit Workspace(const Problem& problem);
    Points control;    // (m + 1) × 3
    Points waypoints;  // n × 3
  };
  /// Per-thread scratch of the batch evaluation: up to `capacity` decision vectors at once,
  /// their control polygons and waypoints as structures of arrays (coordinate c of point j
  /// of path p at [(3 j + c) · stride + p], the stride `capacity` rounded up to a multiple of
  /// CostModel::kBatchBlock so that the kernels run over whole vectors).
  struct BatchWorkspace {
    BatchWorkspace(const Problem& problem, int capacity);
    int capacity;
    int stride;
    int waypoint_count;  ///< n
    std::vector<double> control, waypoints;
    std::vector<Evaluation> evaluations;  ///< the last batch's breakdowns
    /// The waypoints of path p of the last batch as a row-major n × 3 array into out.
    void copy_waypoints(int p, double* out) const;
  };

  Problem(const Scenario& scenario, const ProblemOptions& options = {});

  const Scenario& scenario() const { return cost_.scenario(); }
  const CostModel& cost() const { return cost_; }
  const BSpline& spline() const { return spline_; }
  const ProblemOptions& options() const { return options_; }
  int decision_points() const { return options_.control_points; }
  int dimension() const { return 3 * options_.control_points; }
  /// Box bounds of ξ: x and y within the map, z from the lowest ground to the ceiling.
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  /// Penalized fitness F + r·CV of ξ (dimension() values). Allocation-free.
  double fitness(const double* xi, double r, Workspace& ws) const;
  /// The hot-path breakdown (no strict checks) of ξ.
  void evaluate(const double* xi, Workspace& ws, Evaluation& out) const;
  /// Batch hot path: the breakdowns of `count` <= ws.capacity decision vectors (xs row-major,
  /// count × dimension()) into ws.evaluations[0, count), each equal to the single
  /// evaluate() to the last bit. Allocation-free; the loops over the vectors vectorize.
  void evaluate_batch(const double* xs, int count, BatchWorkspace& ws) const;
  /// Penalized fitness of any number of decision vectors (in chunks of ws.capacity).
  void fitness_batch(const double* xs, int count, double r, BatchWorkspace& ws, double* out) const;
  /// Full breakdown including strict success.
  Evaluation evaluate(const Eigen::VectorXd& xi) const;

  /// [S, ξ, T] as an (m + 1) × 3 array.
  Points control_polygon(const Eigen::VectorXd& xi) const;
  Points waypoints(const Eigen::VectorXd& xi) const;

 private:
  void fill_control(const double* xi, Points& control) const;

  ProblemOptions options_;
  CostModel cost_;
  bool has_lead_in_ = false;
  Eigen::Vector2d lead_in_heading_ = Eigen::Vector2d::Zero();  // CostModel::lead_in_heading
  BSpline spline_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace hhpso
