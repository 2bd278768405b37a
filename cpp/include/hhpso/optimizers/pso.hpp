#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/heuristic_init.hpp"
#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/planner_options.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

class Search;

/// The population of a PSO run: positions, velocities, personal bests and the global best.
/// Each point carries its objective F and constraint value CV separately, so its penalized
/// fitness F + r·CV under any penalty factor r is known without re-evaluating.
struct Swarm {
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  Matrix x, v, best_x;                 // N × dim
  Eigen::VectorXd f, cv, best_f, best_cv;
  Eigen::VectorXd global_x;
  double global_f = 0, global_cv = 0;

  int size() const { return static_cast<int>(x.rows()); }
  int dimension() const { return static_cast<int>(x.cols()); }
};

/// HHPSO (Algorithm 1) with its pieces switchable: heuristic-PSO and hybrid-PSO are this
/// optimizer with pieces off (PlannerOptions::pieces()). It holds only the swarm and its
/// moves; evaluation, comparison, bounds and randomness come from the Search it runs in.
class Pso final : public Optimizer {
 public:
  /// `problem` is the searched problem (Search::problem()), used by the heuristic
  /// initialization; it must outlive the optimizer. `route_seeds` (may be null; rows of
  /// problem.dimension() values, RouteSeed::fit) must outlive it too: with the heuristic
  /// initialization on, pso.route_share of the initial swarm starts from them.
  Pso(const Problem& problem, const PlannerOptions& options,
      const Swarm::Matrix* route_seeds = nullptr);

  void initialize(Search& search, double r) override;
  /// select_global, move, then mutation and injection as the pieces say.
  void step(Search& search, double progress, double r) override;
  void finish(Search& search, double r) override { select_global(search, r); }
  BestPoint best() const override {
    return {swarm_.global_x.data(), swarm_.global_f, swarm_.global_cv};
  }
  bool penalty_schedule() const override { return pieces_.penalty_schedule; }

  // The pieces, public so that tests can drive them one by one.

  /// λ at schedule progress p: λ_1 ζ^(p·I_max − 1), i.e. λ_α = λ_1 ζ^(α−1) (eq. 33).
  double injection_count(double progress) const;
  /// Re-select the global best among the personal bests (and itself) under penalty r.
  void select_global(const Search& search, double r);
  /// One PSO move of every particle (eq. 21–22) with clamping and bounds; evaluates them
  /// and updates personal and global bests.
  void move(Search& search, double r);
  /// Cauchy mutation of the worse half (eq. 32): a trial replaces a particle (velocity reset)
  /// only if it is better under r. Returns the number of accepted trials.
  int mutate(Search& search, double r);
  /// Draw `count` new particles (heuristic or uniform, as the initialization) and keep the
  /// best N of the swarm and them together; a replaced particle's memory is dropped.
  /// Returns how many new particles entered the swarm.
  int inject(Search& search, int count, double r);

  const Swarm& swarm() const { return swarm_; }
  Swarm& swarm() { return swarm_; }
  const PlannerOptions::Pieces& pieces() const { return pieces_; }

 private:
  void draw(Search& search, double* xi);
  /// Particle k of the routed part of the initial swarm: route seed k mod R, the first R
  /// as fitted, the others jittered more the later they come.
  void draw_routed(Search& search, int k, double* xi);
  void consider_global(const Search& search, const double* xi, double f, double cv, double r);

  PlannerOptions options_;
  PlannerOptions::Pieces pieces_;
  HeuristicInitializer init_;
  const Swarm::Matrix* route_seeds_ = nullptr;
  int routed_ = 0;  // initial particles drawn from the route seeds
  Swarm swarm_;
  // Indices and scratch for sorting, preallocated.
  std::vector<int> order_, inject_order_;
  Swarm::Matrix new_x_, trials_;  // injected newcomers, mutation trials (worse half)
  Eigen::VectorXd new_f_, new_cv_, trial_f_, trial_cv_, leader_, vmax_;
};

}  // namespace hhpso
