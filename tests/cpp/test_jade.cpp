// JADE: plans every built-in scenario in both modes, deterministically; its adaptation of
// μ_CR and μ_F and its archive follow Zhang & Sanderson (2009).
#include <algorithm>
#include <vector>

#include <gtest/gtest.h>

#include "baseline_helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

using namespace hhpso;
using namespace hhpso_test;

TEST(Jade, PlansEveryBuiltInScenarioInBothModes) { expect_plans_every_scenario("jade"); }

TEST(Jade, DeterministicPerSeedAndThreadCount) { expect_deterministic("jade"); }

TEST(Jade, SpendsOneEvaluationPerIndividualAGeneration) {
  PlannerOptions o = PlannerOptions::paper("jade");
  EXPECT_EQ(plan(paper(2), o).evaluations, 30 + 25 * 30);
}

TEST(Jade, AdaptationAndArchiveFollowThePaper) {
  PlannerOptions o = PlannerOptions::paper("jade");
  o.particles = 10;
  o.iterations = 12;
  o.jade.archive_factor = 0.5;  // 5 places: the archive fills and is cut back
  const Problem p(paper(1), o.problem);
  Search search(p, p, o);
  Jade jade(p, o.jade, o.context());
  EXPECT_EQ(jade.archive_capacity(), 5);
  EXPECT_EQ(jade.pbest_count(), 1);  // ceil(0.05 × 10)
  search.reset(42);
  const double r = 10.0;
  jade.initialize(search, r);
  EXPECT_EQ(jade.mu_cr(), 0.5);
  EXPECT_EQ(jade.mu_f(), 0.5);
  EXPECT_EQ(jade.archive_size(), 0);
  std::vector<Eigen::VectorXd> replaced;  // every parent a trial has replaced so far
  int generations_with_success = 0, cuts = 0;
  for (int g = 1; g <= o.iterations; ++g) {
    const AdaptiveDe::Matrix before = jade.population();
    const Eigen::VectorXd f_before = jade.objectives(), cv_before = jade.constraint_values();
    const double mu_cr = jade.mu_cr(), mu_f = jade.mu_f();
    const int archived = jade.archive_size();
    jade.step(search, static_cast<double>(g) / o.iterations, r);
    const auto& s_cr = jade.successful_cr();
    const auto& s_f = jade.successful_f();
    ASSERT_EQ(s_cr.size(), s_f.size());
    // The replaced parents are exactly those whose row changed, each for a better trial.
    int changed = 0;
    for (int i = 0; i < o.particles; ++i) {
      if (jade.population().row(i) == before.row(i)) continue;
      ++changed;
      EXPECT_TRUE(search.better(jade.objectives()[i], jade.constraint_values()[i], f_before[i], cv_before[i], r));
      replaced.push_back(before.row(i).transpose());
    }
    EXPECT_EQ(static_cast<std::size_t>(changed), s_cr.size());
    // The archive gains the replaced parents and never exceeds its size.
    EXPECT_EQ(jade.archive_size(), std::min(jade.archive_capacity(), archived + changed));
    cuts += archived + changed > jade.archive_capacity();
    for (int a = 0; a < jade.archive_size(); ++a) {
      const Eigen::VectorXd member = jade.archive().row(a).transpose();
      EXPECT_TRUE(std::any_of(replaced.begin(), replaced.end(), [&](const Eigen::VectorXd& x) { return x == member; }))
          << "archive member " << a << " was never a replaced parent";
    }
    if (s_cr.empty()) {
      EXPECT_EQ(jade.mu_cr(), mu_cr);
      EXPECT_EQ(jade.mu_f(), mu_f);
      continue;
    }
    ++generations_with_success;
    // μ_CR moves toward the arithmetic mean of S_CR, μ_F toward the Lehmer mean of S_F.
    double sum_cr = 0, sum_f = 0, sum_f2 = 0;
    for (double v : s_cr) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
      sum_cr += v;
    }
    for (double v : s_f) {
      EXPECT_GT(v, 0.0);
      EXPECT_LE(v, 1.0);
      sum_f += v;
      sum_f2 += v * v;
    }
    const double c = o.jade.c;
    EXPECT_NEAR(jade.mu_cr(), (1 - c) * mu_cr + c * sum_cr / s_cr.size(), 1e-12);
    EXPECT_NEAR(jade.mu_f(), (1 - c) * mu_f + c * sum_f2 / sum_f, 1e-12);
    EXPECT_GE(sum_f2 / sum_f, sum_f / s_f.size() - 1e-12);  // Lehmer mean >= arithmetic mean
  }
  EXPECT_GE(generations_with_success, 5);
  EXPECT_GE(cuts, 1);  // the archive was full at least once
}

TEST(Jade, WithoutArchiveKeepsNone) {
  PlannerOptions o = PlannerOptions::paper("jade");
  o.jade.archive_factor = 0;
  o.iterations = 5;
  const Problem p(paper(1), o.problem);
  Search search(p, p, o);
  Jade jade(p, o.jade, o.context());
  const Result r = search.run(jade, 1);
  EXPECT_EQ(jade.archive_size(), 0);
  EXPECT_TRUE(std::isfinite(r.fitness()));
}

TEST(Jade, BadOptionsNameTheField) {
  PlannerOptions o;
  o.jade.c = 1.5;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("jade.c must be"), std::string::npos) << e.what();
  }
  o = PlannerOptions{};
  o.jade.mu_f = 0;
  EXPECT_THROW(o.validate(), InvalidInput);
  o = PlannerOptions{};
  o.jade.p = 0;
  EXPECT_THROW(o.validate(), InvalidInput);
}
