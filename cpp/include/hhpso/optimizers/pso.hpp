#pragma once

#include <vector>

#include <Eigen/Core>

#include <optional>

#include "hhpso/heuristic_init.hpp"
#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/option_fields.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

class Search;

/// Settings of the PSO loop behind HHPSO and its ablations (eq. 21–27, 31–33, Table 1).
/// The four pieces are separate switches; when a switch is unset the algorithm decides it
/// (the registry's variants hhpso, heuristic-pso, hybrid-pso: PsoOptions::with_pieces).
struct PsoOptions {
  double w = 1.0;   ///< inertia (Table 1)
  double c1 = 1.5;  ///< cognitive factor (Table 1)
  double c2 = 1.5;  ///< social factor (Table 1)
  /// |v_d| <= velocity_clamp × (upper_d − lower_d) a step; 0 = no clamp (the paper has
  /// none; with w = 1 an unclamped swarm never settles, so the default clamps).
  double velocity_clamp = 0.03;
  double cauchy_scale = 2.0;     ///< γ of eq. 32 (metres)
  double injection_decay = 0.9;  ///< ζ of eq. 33
  /// λ_1 in particles (λ is rounded each iteration); unset = half the swarm.
  std::optional<double> first_injection;
  double mission_margin = 5.0;  ///< Δd of eq. 24–25 (metres; the paper gives no value)
  /// Keep initial control points at least H_safe above the terrain (the paper's z rule is a
  /// random walk in clearance that can start below ground).
  bool init_clearance_floor = true;
  /// How y^R is kept inside the mission band (section 3.2): clamped onto its edges (the
  /// default: it plans better, docs/model.md) or drawn from the window ∩ band.
  LateralBand init_lateral_band = LateralBand::Clamp;
  /// Seed part of the initial swarm with coarse routes where the heuristic cannot reach a
  /// strict plan: a detour through gaps in ground-to-sky zones, or the lengthened path of a
  /// climb or descent too steep for the straight line (RouteSeed, route_seed.hpp). It
  /// triggers only in such worlds: the paper's scenarios plan as without it.
  bool route_seed = true;
  /// Fraction of the initial swarm drawn from the route seeds when they trigger.
  double route_share = 1.0 / 3.0;

  std::optional<bool> heuristic_init;    ///< section 3.2 rules (else uniform in the bounds)
  std::optional<bool> penalty_schedule;  ///< r_α = 10 α²/I_max² (else r = 10 throughout)
  std::optional<bool> mutation;          ///< Cauchy mutation of the worse half
  std::optional<bool> injection;         ///< injection of λ_α new particles

  /// The four pieces, decided.
  struct Pieces {
    bool heuristic_init, penalty_schedule, mutation, injection;
  };
  /// The variants' pieces: HHPSO has all four; heuristic-PSO the initialization only, with
  /// r = 10 throughout; hybrid-PSO the hybrid operators from a uniform start.
  static constexpr Pieces kHhpso{true, true, true, true};
  static constexpr Pieces kHeuristicPso{true, false, false, false};
  static constexpr Pieces kHybridPso{false, true, true, true};

  /// These options with the unset switches set as `variant` has them.
  PsoOptions with_pieces(const Pieces& variant) const;
  /// The switches, those unset on (HHPSO's).
  Pieces pieces() const;
  /// λ_1 for a swarm of `particles`: first_injection, or particles / 2 when unset.
  double first_injection_count(int particles) const { return first_injection ? *first_injection : 0.5 * particles; }

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<PsoOptions>& fields();
  /// Throws InvalidInput naming the first bad field ("pso.w") and its value.
  void validate() const;
};

/// The population of a PSO run: positions, velocities, personal bests and the global best.
/// Each point carries its objective F and constraint value CV separately, so its penalized
/// fitness F + r·CV under any penalty factor r is known without re-evaluating.
struct Swarm {
  using Matrix = DecisionMatrix;
  Matrix x, v, best_x;  // N × dim
  Eigen::VectorXd f, cv, best_f, best_cv;
  Eigen::VectorXd global_x;
  double global_f = 0, global_cv = 0;

  int size() const { return static_cast<int>(x.rows()); }
  int dimension() const { return static_cast<int>(x.cols()); }
};

/// HHPSO (Algorithm 1) with its pieces switchable: heuristic-PSO and hybrid-PSO are this
/// optimizer with pieces off (PsoOptions::pieces()). It holds only the swarm and its
/// moves; evaluation, comparison, bounds and randomness come from the Search it runs in.
class Pso final : public Optimizer {
 public:
  using Options = PsoOptions;

  /// `problem` is the searched problem (Search::problem()), used by the heuristic
  /// initialization; it must outlive the optimizer. The context's route seeds (may be
  /// null; rows of problem.dimension() values, RouteSeed::fit) must outlive it too: with
  /// the heuristic initialization and route_seed on, route_share of the initial swarm
  /// starts from them. Unset pieces are on (PsoOptions::with_pieces picks a variant's).
  Pso(const Problem& problem, const PsoOptions& options, const OptimizerContext& context);

  void initialize(Search& search, double r) override;
  /// select_global, move, then mutation and injection as the pieces say.
  void step(Search& search, double progress, double r) override;
  void finish(Search& search, double r) override { select_global(search, r); }
  BestPoint best() const override { return {swarm_.global_x.data(), swarm_.global_f, swarm_.global_cv}; }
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
  const PsoOptions::Pieces& pieces() const { return pieces_; }

 private:
  void draw(Search& search, double* xi);
  /// Particle k of the routed part of the initial swarm: route seed k mod R, the first R
  /// as fitted, the others jittered more the later they come.
  void draw_routed(Search& search, int k, double* xi);
  void consider_global(const Search& search, const double* xi, double f, double cv, double r);

  PsoOptions options_;
  PsoOptions::Pieces pieces_;
  OptimizerContext context_;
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
