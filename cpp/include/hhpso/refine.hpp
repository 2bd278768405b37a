#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "hhpso/planner_options.hpp"
#include "hhpso/search.hpp"

namespace hhpso {

/// Local refinement on the search layer, for every optimizer: a CMA-ES (Hansen's (μ/μ_w, λ)
/// with cumulative step-size adaptation) started at one point with a small step, each
/// generation one call of Search::evaluate_batch. Candidates are ranked as the search ranks
/// points (Search::better at the final penalty: feasibility first by default), so from a
/// feasible start it lowers F along the feasible set and from an infeasible one it first
/// moves into it. The result is checked for strict success on the scenario as given
/// (Search::strict_violation) before it counts: run() never returns a point less strict than
/// its start, nor a strict one of higher F.
///
/// Why a CMA-ES and not NLopt: on the benchmark worlds (docs/refinement-and-budgets.md) it reached
/// lower F in the same evaluations than NLopt's BOBYQA and Sbplx with strictness as a wall,
/// and a generation is a batch (NLopt's local methods ask for one point at a time).
class Refiner {
 public:
  /// `dimension` = Search::dimension() of the searches it refines in.
  Refiner(int dimension, const RefineOptions& options);

  /// What a refinement ended with.
  struct Outcome {
    bool improved = false;  ///< x was replaced
    bool strict = false;    ///< x is strictly successful (checked, or known from the start)
    long evaluations = 0;   ///< fitness evaluations spent (batch and strict checks)
  };
  /// Refine x in place until the step size has shrunk below tolerance, F has stalled, or
  /// `max_evaluations` (> 0) evaluations or the deadline are reached. `strict` says whether
  /// x is already known to be strictly successful (its check is then skipped). x is replaced
  /// only by a point that is strictly successful with a lower search F, or, when x is not
  /// strict, by a strictly successful one. The search's best is checked for strictness every
  /// few generations and when the refinement converges; at a cut only if `check_at_cut`:
  /// without it the checks do not depend on where a budget cuts, so a larger budget finds
  /// every point a smaller one found.
  Outcome run(Search& search, Eigen::VectorXd& x, bool strict, long max_evaluations, Search::Clock::time_point deadline,
              bool check_at_cut);

 private:
  void decompose();  // B, D from C

  RefineOptions options_;
  int n_, lambda_, mu_;
  Eigen::VectorXd weights_;
  double mu_eff_, c_sigma_, d_sigma_, c_c_, c_1_, c_mu_, chi_n_;
  // State, in box-scaled coordinates (u = (x − lower) / range).
  Eigen::VectorXd mean_, old_mean_, p_sigma_, p_c_, eig_, step_, whitened_;
  Eigen::MatrixXd C_, B_, BD_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver_;
  // A generation: candidates (row-major λ × n, in the box) and their scaled steps.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> xs_;
  Eigen::MatrixXd ys_;  // n × λ
  std::vector<double> f_, cv_;
  std::vector<int> order_;
  Eigen::VectorXd range_, lower_, best_x_, verified_x_;
};

/// `start` (a plan of `search`'s problem, from a run in it) refined by `refiner`: the refined
/// plan when it is better by better_result (strictness first, then fitness), else `start`.
/// Its evaluations add the refinement's. `check_at_cut` as in Refiner::run.
Result refine_result(Search& search, Refiner& refiner, Result start, long max_evaluations,
                     Search::Clock::time_point deadline, bool check_at_cut);

}  // namespace hhpso
