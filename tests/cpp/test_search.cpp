// The search layer shared by every optimizer: the penalty schedule, the comparisons,
// the zone margin on segments, and the archives, history and final choice, tested once with a
// scripted optimizer (what holds here holds for every algorithm, which all run in it).
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/collision.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/scenario_generator.hpp"
#include "hhpso/segment_zone_intersector.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

// An optimizer that evaluates a fixed list of points at initialization and then reports,
// as its best, the point best_at(iteration) of that list.
class Scripted final : public Optimizer {
 public:
  Scripted(std::vector<Eigen::VectorXd> points, std::function<int(int)> best_at)
      : points_(std::move(points)), best_at_(std::move(best_at)) {}
  void initialize(Search& search, double) override {
    f_.resize(points_.size());
    cv_.resize(points_.size());
    for (std::size_t k = 0; k < points_.size(); ++k) search.evaluate(points_[k].data(), f_[k], cv_[k]);
    current_ = best_at_(0);
  }
  void step(Search&, double, double) override { current_ = best_at_(++iteration_); }
  BestPoint best() const override { return {points_[current_].data(), f_[current_], cv_[current_]}; }
  int steps() const { return iteration_; }

 private:
  std::vector<Eigen::VectorXd> points_;
  std::function<int(int)> best_at_;
  std::vector<double> f_, cv_;
  int current_ = 0, iteration_ = 0;
};

// ξ of a strictly successful plan and a point under the ground (violating g4).
struct Points2 {
  Eigen::VectorXd strict, buried;
};
Points2 two_points(const Problem& p) {
  PlannerOptions o;
  // The swarm's plan, which keeps the search's margins (a refined plan is polished on the
  // constraints as given: strict, but inside the margins).
  o.refine.enabled = false;
  const Result r = plan(p.scenario(), o);
  EXPECT_TRUE(r.strict_success());
  Points2 out;
  out.strict.resize(p.dimension());
  for (int j = 0; j < p.decision_points(); ++j) out.strict.segment<3>(3 * j) = r.control_points.row(j + 1).transpose();
  out.buried = out.strict;
  for (int d = 2; d < p.dimension(); d += 3) out.buried[d] = p.lower()[d];
  return out;
}

}  // namespace

TEST(Search, PenaltyScheduleOfEq31) {
  for (int alpha = 1; alpha <= 25; ++alpha) {
    EXPECT_DOUBLE_EQ(scheduled_penalty(alpha / 25.0, true), 10.0 * alpha * alpha / 625.0);
    EXPECT_DOUBLE_EQ(scheduled_penalty(alpha / 25.0, true), penalty_factor(alpha, 25));
    EXPECT_DOUBLE_EQ(scheduled_penalty(alpha / 25.0, false), 10.0);
  }
  EXPECT_DOUBLE_EQ(scheduled_penalty(1.0, true), 10.0);
  EXPECT_LT(scheduled_penalty(0.5, true), scheduled_penalty(0.6, true));  // increasing (eq. 30)
}

TEST(Search, FeasibilityFirstComparison) {
  PlannerOptions o;
  const Problem p(paper(1), o.problem);
  o.feasibility_first = true;
  const Search ff(p, p, o);
  EXPECT_TRUE(ff.better(5.0, 0.0, 1.0, 1e-9, 10));  // feasible beats infeasible
  EXPECT_FALSE(ff.better(1.0, 1e-9, 5.0, 0.0, 10));
  EXPECT_TRUE(ff.better(1.0, 0.0, 2.0, 0.0, 10));  // both feasible: objective
  EXPECT_TRUE(ff.better(1.0, 0.1, 1.5, 0.1, 10));  // both infeasible: penalized fitness
  EXPECT_TRUE(ff.better(2.0, 0.1, 1.0, 0.3, 10));
  o.feasibility_first = false;
  const Search pen(p, p, o);
  EXPECT_TRUE(pen.better(1.0, 1e-3, 1.5, 0.0, 10));  // pure penalty: 1.01 < 1.5
}

TEST(Search, EvaluateAppliesTheMarginsAndCountsEvaluations) {
  PlannerOptions o = PlannerOptions::paper();
  const Problem p(paper(4), o.problem);
  const Points2 pts = two_points(p);
  Search plain(p, p, o);
  double f0, cv0;
  plain.evaluate(pts.strict.data(), f0, cv0);
  EXPECT_EQ(plain.evaluations(), 1);
  Evaluation e;
  Problem::Workspace ws(p);
  p.evaluate(pts.strict.data(), ws, e);
  EXPECT_EQ(f0, e.objective);
  EXPECT_EQ(cv0, e.constraint_value);
  // An altitude margin larger than the plan's clearance above H_safe makes it infeasible
  // for the search, with the same objective.
  o.margins.altitude = 100.0;
  Search tight(p, p, o);
  double f1, cv1;
  tight.evaluate(pts.strict.data(), f1, cv1);
  EXPECT_EQ(f1, f0);
  EXPECT_GT(cv1, 0.0);
}

TEST(Search, BatchEvaluationEqualsOneByOne) {
  // Populations about a strict plan (some feasible, some cutting zones or too low) through
  // evaluate_batch and through evaluate() one by one: the same F, CV, archive and count,
  // with the defaults (margins, segment checks, inflated zones) and in the paper's mode, with
  // the batch kernels of every instruction set.
  std::vector<Isa> levels{Isa::Baseline};
  if (best_isa() == Isa::Avx2) levels.push_back(Isa::Avx2);
  const Isa before = active_isa();
  for (const Isa isa : levels)
    for (bool paper_mode : {false, true}) {
      set_active_isa(isa);
      PlannerOptions o = paper_mode ? PlannerOptions::paper() : PlannerOptions();
      o.particles = 12;  // chunks of 12: populations of 30 take three
      const SearchProblems problems(paper(4), o);
      const Points2 pts = two_points(problems.report());
      const int dim = problems.search().dimension();
      std::mt19937_64 rng(paper_mode ? 1 : 2);
      std::normal_distribution<double> jitter(0.0, 2.0);
      std::vector<double> xs;
      const int count = 30;
      for (int q = 0; q < count; ++q)
        for (int d = 0; d < dim; ++d)
          xs.push_back(std::clamp(pts.strict[d] + (q % 3 == 0 ? 0.0 : jitter(rng) * (1 + q % 4)),
                                  problems.search().lower()[d], problems.search().upper()[d]));
      Search one(problems.search(), problems.report(), o), batch(problems.search(), problems.report(), o);
      one.reset(5);
      batch.reset(5);
      std::vector<double> f1(count), cv1(count), f2(count), cv2(count);
      for (int q = 0; q < count; ++q) one.evaluate(xs.data() + q * dim, f1[q], cv1[q]);
      batch.evaluate_batch(xs.data(), count, f2.data(), cv2.data());
      EXPECT_EQ(f1, f2);
      EXPECT_EQ(cv1, cv2);
      EXPECT_EQ(one.evaluations(), batch.evaluations());
      ASSERT_EQ(one.feasible_point() != nullptr, batch.feasible_point() != nullptr);
      if (one.feasible_point()) EXPECT_EQ(*one.feasible_point(), *batch.feasible_point());
      int feasible = 0, infeasible = 0;
      for (double cv : cv1) (cv <= 0 ? feasible : infeasible) += 1;
      EXPECT_GT(feasible, 0);
      EXPECT_GT(infeasible, 0);
    }
  set_active_isa(before);
}

TEST(Search, FeasibleArchiveWinsOverAnInfeasibleBest) {
  PlannerOptions o;
  o.iterations = 5;
  o.repair = false;
  const Problem p(paper(4), o.problem);
  const Points2 pts = two_points(p);
  for (bool archive : {true, false}) {
    o.feasible_archive = archive;
    Search search(p, p, o);
    Scripted opt({pts.buried, pts.strict}, [](int) { return 0; });  // best: always buried
    const Result r = search.run(opt, 1);
    EXPECT_EQ(opt.steps(), 5);
    EXPECT_EQ(r.iterations, 5);
    EXPECT_EQ(r.history_fitness.size(), 5u);
    EXPECT_EQ(r.history_constraint_value.size(), 5u);
    EXPECT_GT(r.history_constraint_value.back(), 0.0);  // the history follows the best
    EXPECT_GE(r.evaluations, 2);
    if (archive) {
      ASSERT_NE(search.feasible_point(), nullptr);
      EXPECT_EQ(*search.feasible_point(), pts.strict);
      EXPECT_EQ(r.waypoints, p.waypoints(pts.strict));
      EXPECT_TRUE(r.strict_success());
    } else {
      EXPECT_EQ(search.feasible_point(), nullptr);
      EXPECT_EQ(r.waypoints, p.waypoints(pts.buried));
      EXPECT_FALSE(r.success());
    }
  }
}

TEST(Search, StrictArchiveKeepsAStrictBestThatWasLost) {
  PlannerOptions o;
  o.iterations = 4;
  o.repair = false;
  o.feasible_archive = false;
  o.strict_archive = true;
  const Problem p(paper(4), o.problem);
  const Points2 pts = two_points(p);
  Search search(p, p, o);
  // Strict best after the first iteration, buried from the second on.
  Scripted opt({pts.buried, pts.strict}, [](int it) { return it == 1 ? 1 : 0; });
  const Result r = search.run(opt, 2);
  ASSERT_NE(search.strict_point(), nullptr);
  EXPECT_EQ(*search.strict_point(), pts.strict);
  EXPECT_EQ(r.waypoints, p.waypoints(pts.strict));
  EXPECT_TRUE(r.strict_success());
  // The history is the best's at each iteration: feasible once, then not.
  EXPECT_EQ(r.history_constraint_value[0], 0.0);
  EXPECT_GT(r.history_constraint_value[3], 0.0);
}

TEST(Search, RepairLiftsABuriedPathToStrictSuccess) {
  PlannerOptions o;
  o.iterations = 2;
  o.feasible_archive = false;
  const Problem p(paper(1), o.problem);
  const Points2 pts = two_points(p);
  Search search(p, p, o);
  Scripted opt({pts.buried}, [](int) { return 0; });
  const Result r = search.run(opt, 3);
  EXPECT_TRUE(r.strict_success());  // flat terrain: lifting the path is enough
  EXPECT_NE(r.waypoints, p.waypoints(pts.buried));
}

TEST(Search, ZoneMarginHoldsForTheSegmentsToo) {
  // With margins.nfz the segments between the waypoints keep the margin as well (checked
  // against the inflated zones), not only the waypoints: what a vehicle of that radius needs.
  for (int k : {1, 2}) {
    PlannerOptions o;
    o.margins.nfz = 0.7;
    int clear = 0;
    for (std::uint64_t seed = 0; seed < 5; ++seed) {
      o.seed = seed;
      const Result r = plan(paper(k), o);
      ConstraintMargins zones_only;
      zones_only.nfz = 0.7;
      const SegmentZoneIntersector inflated(tightened_scenario(paper(k), zones_only).no_fly_zones);
      const Points& w = r.waypoints;
      if (r.evaluation.strict_success && inflated.segments_hit(w.data(), static_cast<int>(w.rows())) == 0) ++clear;
    }
    EXPECT_EQ(clear, 5) << "scenario " << k;
  }
}
