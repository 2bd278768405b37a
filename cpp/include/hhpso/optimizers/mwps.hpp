#pragma once

#include <vector>

#include <Eigen/Core>

#include "hhpso/optimizers/optimizer.hpp"
#include "hhpso/option_fields.hpp"
#include "hhpso/problem.hpp"

namespace hhpso {

class Search;

/// mWPS [17] (Table 1: Eliminated-Qty 5, Safari-Wolves-Qty 5); the algorithm: Mwps below.
struct MwpsOptions {
  int eliminated = 5;           ///< worst wolves replaced by new ones each cycle (at most N − 1)
  int scouts = 5;               ///< safari (scout) wolves (at most N − 1)
  int directions = 4;           ///< h: directions a scout tries
  double step_fraction = 0.05;  ///< scouting step as a fraction of each range (raid 2×, siege ½×)

  /// The field table: names, docs and ranges (validation and the bindings read it).
  static const OptionFields<MwpsOptions>& fields();
  /// Throws InvalidInput naming the first bad field ("mwps.scouts") and its value.
  void validate() const;
};

/// mWPS [17]: the modified wolf pack search the HHPSO paper compares with, with Table 1's
/// Eliminated-Qty 5 and Safari-Wolves-Qty 5. [17]'s modifications could not be read here;
/// this is the wolf pack algorithm it modifies (H.-S. Wu and F.-M. Zhang, "Wolf pack
/// algorithm for unconstrained global optimization", Math. Probl. Eng. 2014), with its
/// phases run as one cycle over the pack:
/// 1. the lead wolf is the best; the `scouts` best other wolves are the safari (scout)
///    wolves, each trying h = `directions` steps x + sin(2π p / h + φ_d) × step_a (p = 1..h,
///    φ_d a random phase per gene, so that the steps do not all lie on the diagonal) and
///    moving to the best of them if it improves on its place;
/// 2. the other (ferocious) wolves raid: x_d += step_b × sign(lead_d − x_d), unconditionally;
/// 3. siege: every wolf but the lead tries x_d + λ step_c (λ uniform in [−1, 1] per gene)
///    and keeps it if better (WPA multiplies by |lead_d − x_d| too; with step_c in metres
///    that would square the units, so the factor is dropped);
/// 4. the `eliminated` worst wolves are replaced by new ones uniform in the bounds.
/// A wolf that beats the lead becomes the lead at once. Steps: step_a = step_fraction ×
/// range, step_b = 2 step_a, step_c = step_a / 2 (WPA's ratios; the fraction 0.05 is ours).
///
/// Budget: a cycle costs more than one evaluation per wolf (h per scout, then raid, siege
/// and renewal: 78 at N = 30), so mWPS gets HHPSO's fitness evaluations instead
/// (PlannerOptions::matched_evaluations(), 1294 at the defaults): N for the initial pack and
/// an equal share of the rest each iteration; the cycle runs on across iterations, a step
/// doing as many wolf moves as its share (with the carried-over remainder) pays for.
class Mwps final : public Optimizer {
 public:
  using Matrix = DecisionMatrix;
  using Options = MwpsOptions;

  /// On `problem`'s box (the searched problem), spending context.matched_evaluations.
  Mwps(const Problem& problem, const MwpsOptions& options, const OptimizerContext& context);

  void initialize(Search& search, double r) override;
  void step(Search& search, double progress, double r) override;
  void finish(Search& search, double r) override { select_lead(search, r); }
  BestPoint best() const override { return {x_.row(lead_).data(), f_[lead_], cv_[lead_]}; }

  /// Evaluations a step may spend.
  double evaluations_per_step() const { return per_step_; }
  const Matrix& pack() const { return x_; }

 private:
  enum class Phase { Scout, Raid, Siege, Renew };
  void select_lead(const Search& search, double r);
  void rank(const Search& search, double r);
  /// Consider wolf k's new point (f, cv) for the lead.
  void consider_lead(const Search& search, int k, double r);
  /// Evaluations the next move costs.
  int next_cost() const;
  void move(Search& search, double r);
  /// The next move: the next wolf of the phase, or the first of the next phase with wolves.
  void advance();
  void skip_finished_phases();

  MwpsOptions options_;
  int scouts_, eliminated_;
  Matrix x_, scout_trials_;  // the pack; one scout's trials, one a direction
  Eigen::VectorXd f_, cv_, step_a_, trial_, best_trial_, phase_offsets_, scout_f_, scout_cv_;
  int lead_ = 0;
  std::vector<int> order_;
  double per_step_ = 0, allowance_ = 0;
  Phase phase_ = Phase::Scout;
  int index_ = 0;  // position within the phase
};

}  // namespace hhpso
