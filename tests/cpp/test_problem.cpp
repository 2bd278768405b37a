// Problem: the decision vector, the bounds, the spline and the fitness.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/scenario_generator.hpp"

using namespace hhpso;
using namespace hhpso_test;

namespace {

Eigen::VectorXd random_xi(const Problem& p, std::mt19937_64& rng) {
  Eigen::VectorXd xi(p.dimension());
  for (int k = 0; k < xi.size(); ++k) xi(k) = std::uniform_real_distribution<double>(p.lower()(k), p.upper()(k))(rng);
  return xi;
}

}  // namespace

TEST(Problem, DimensionsAndBounds) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  ProblemOptions o;
  o.waypoints = 35;
  o.control_points = 6;
  const Problem p(s, o);
  EXPECT_EQ(p.decision_points(), 6);
  EXPECT_EQ(p.dimension(), 18);
  EXPECT_EQ(p.spline().control_points(), 8);  // S, 6 decision points, T
  EXPECT_EQ(p.spline().waypoints(), 35);
  ASSERT_EQ(p.lower().size(), 18);
  ASSERT_EQ(p.upper().size(), 18);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(p.lower()(3 * j), s.bounds.x_min);
    EXPECT_EQ(p.upper()(3 * j), s.bounds.x_max);
    EXPECT_EQ(p.lower()(3 * j + 1), s.bounds.y_min);
    EXPECT_EQ(p.upper()(3 * j + 1), s.bounds.y_max);
    EXPECT_EQ(p.lower()(3 * j + 2), s.terrain.min_height());
    EXPECT_EQ(p.upper()(3 * j + 2), s.bounds.z_max);
  }
  EXPECT_TRUE((p.lower().array() < p.upper().array()).all());
  EXPECT_EQ(p.options().waypoints, 35);
  EXPECT_EQ(&p.scenario(), &p.cost().scenario());
}

TEST(Problem, DefaultOptions) {
  const Problem p(flat_world());
  EXPECT_EQ(p.spline().waypoints(), 35);
  EXPECT_EQ(p.dimension(), 3 * ProblemOptions{}.control_points);
}

TEST(Problem, WaypointsStartAtSAndEndAtT) {
  const Scenario s = generate_scenario(paper_scenario_options(3));
  const Problem p(s);
  std::mt19937_64 rng(1);
  for (int t = 0; t < 20; ++t) {
    const Eigen::VectorXd xi = random_xi(p, rng);
    const Points c = p.control_polygon(xi);
    ASSERT_EQ(c.rows(), p.decision_points() + 2);
    EXPECT_EQ(c.row(0), s.start.transpose());
    EXPECT_EQ(c.row(c.rows() - 1), s.goal.transpose());
    for (int j = 0; j < p.decision_points(); ++j)
      EXPECT_EQ(c.row(j + 1), xi.segment<3>(3 * j).transpose());  // point-major layout
    const Points w = p.waypoints(xi);
    ASSERT_EQ(w.rows(), 35);
    EXPECT_LT((w.row(0) - s.start.transpose()).norm(), 1e-12);
    EXPECT_LT((w.row(34) - s.goal.transpose()).norm(), 1e-12);
    EXPECT_LT((w - p.spline().basis() * c).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Problem, FitnessEqualsEvaluateFitness) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  for (int cp : {2, 6, 10}) {
    ProblemOptions o;
    o.control_points = cp;
    o.waypoints = 20 + cp;
    const Problem p(s, o);
    Problem::Workspace ws(p);
    std::mt19937_64 rng(cp);
    for (int t = 0; t < 100; ++t) {
      const Eigen::VectorXd xi = random_xi(p, rng);
      for (double r : {0.0, 0.016, 1.0, 10.0}) {
        Evaluation hot;
        p.evaluate(xi.data(), ws, hot);
        const double f = p.fitness(xi.data(), r, ws);
        EXPECT_EQ(f, hot.fitness(r));
        const Evaluation full = p.evaluate(xi);
        EXPECT_NEAR(f, full.fitness(r), 1e-9 * (1 + std::abs(f)));
        EXPECT_EQ(hot.h1_nfz, full.h1_nfz);
        // And the same as evaluating the waypoints directly.
        const Evaluation direct = p.cost().evaluate(p.waypoints(xi));
        EXPECT_NEAR(direct.fitness(r), f, 1e-9 * (1 + std::abs(f)));
        EXPECT_EQ(direct.strict_success, full.strict_success);
      }
    }
  }
}

TEST(Problem, FitnessIsDeterministicAcrossThreads) {
  const Scenario s = generate_scenario(paper_scenario_options(4));
  const Problem p(s);
  std::mt19937_64 rng(3);
  std::vector<Eigen::VectorXd> xs;
  for (int t = 0; t < 500; ++t) xs.push_back(random_xi(p, rng));
  std::vector<double> serial;
  {
    Problem::Workspace ws(p);
    for (const auto& x : xs) serial.push_back(p.fitness(x.data(), 10.0, ws));
  }
  std::vector<std::vector<double>> out(3);
  std::vector<std::thread> threads;
  for (int k = 0; k < 3; ++k)
    threads.emplace_back([&, k] {
      Problem::Workspace ws(p);
      for (const auto& x : xs) out[k].push_back(p.fitness(x.data(), 10.0, ws));
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(out[k], serial);
}

TEST(Problem, StraightControlPolygonGivesAStraightPath) {
  // Decision points evenly spaced on the segment S→T: the waypoints lie on it, f1 = 1.
  const Scenario s = flat_world();
  const Problem p(s);
  Eigen::VectorXd xi(p.dimension());
  const int m = p.decision_points() + 1;
  for (int j = 1; j < m; ++j) xi.segment<3>(3 * (j - 1)) = s.start + (s.goal - s.start) * (double(j) / m);
  const Evaluation e = p.evaluate(xi);
  EXPECT_NEAR(e.f1_length, 1.0, 1e-12);
  EXPECT_NEAR(e.f5_smoothness, 0.0, 1e-9);
  EXPECT_TRUE(e.success);
  EXPECT_TRUE(e.strict_success);
}

TEST(Problem, RejectsBadOptionsAndVectors) {
  const Scenario s = flat_world();
  ProblemOptions few;
  few.waypoints = 3;
  EXPECT_THROW(Problem(s, few), InvalidInput);
  ProblemOptions none;
  none.control_points = 0;
  EXPECT_THROW(Problem(s, none), InvalidInput);
  const Problem p(s);
  EXPECT_THROW(p.evaluate(Eigen::VectorXd::Zero(p.dimension() - 1)), InvalidInput);
  Eigen::VectorXd nan = Eigen::VectorXd::Constant(p.dimension(), 50.0);
  nan(4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(p.evaluate(nan), InvalidInput);
  EXPECT_THROW(p.waypoints(Eigen::VectorXd::Zero(p.dimension() + 3)), InvalidInput);
}

// A hand-built Scenario is not validated by Problem/CostModel today: start == goal gives
// f1 = length (no normalization) instead of an error. Enable when Problem validates.
TEST(Problem, RejectsAnInvalidScenario) {
  Scenario s = flat_world();
  s.goal = s.start;
  EXPECT_THROW(Problem{s}, InvalidInput);
}

namespace {

// Every field of two breakdowns, compared bit for bit (NaN equals NaN).
void expect_same_bits(const Evaluation& a, const Evaluation& b, const std::string& where) {
  const double da[] = {a.f1_length,     a.f2_altitude,      a.f3_radar,  a.f4_missile,
                       a.f5_smoothness, a.g1_climb,         a.g2_glide,  a.g3_turn,
                       a.g4_altitude,   a.constraint_value, a.objective, a.min_polyline_clearance};
  const double db[] = {b.f1_length,     b.f2_altitude,      b.f3_radar,  b.f4_missile,
                       b.f5_smoothness, b.g1_climb,         b.g2_glide,  b.g3_turn,
                       b.g4_altitude,   b.constraint_value, b.objective, b.min_polyline_clearance};
  for (std::size_t k = 0; k < std::size(da); ++k)
    EXPECT_EQ(0, std::memcmp(&da[k], &db[k], sizeof(double)))
        << where << " field " << k << ": " << da[k] << " vs " << db[k];
  EXPECT_EQ(a.h1_nfz, b.h1_nfz) << where;
  EXPECT_EQ(a.success, b.success) << where;
  EXPECT_EQ(a.first_segment_in_nfz, b.first_segment_in_nfz) << where;
}

}  // namespace

TEST(Problem, BatchEvaluationEqualsTheSingleOneToTheLastBit) {
  // Random populations over the whole box and about the start–goal line (where the threats
  // and zones are), of sizes around the kernel's 16 lanes, on every paper scenario and on
  // scenario 4 with ζ1 = 0.7 (k = 5: the kernel's other radar branch), with the batch kernel
  // of every instruction set this CPU has (hhpso/isa.hpp), with paths of one and of several
  // blocks of the kernel's waypoint loop.
  std::vector<Isa> levels{Isa::Baseline};
  if (best_isa() == Isa::Avx2) levels.push_back(Isa::Avx2);
  const Isa before = active_isa();
  for (Isa isa : levels)
    for (int k = 1; k <= 5; ++k) {
      set_active_isa(isa);
      Scenario world = paper(std::min(k, 4));
      if (k == 5) world.radar_model.zeta1 = 0.7;
      for (int cp : {2, 4, 7}) {
        ProblemOptions o;
        o.control_points = cp;
        o.waypoints = k >= 4 ? 35 : k == 3 ? 60 + 30 * cp : 20 + 3 * cp;  // k = 3: more than a block of 64
        const Problem p(world, o);
        Problem::Workspace ws(p);
        Problem::BatchWorkspace batch(p, 40);
        std::mt19937_64 rng(100 * k + cp);
        for (int count : {1, 7, 16, 17, 30, 40}) {
          std::vector<double> xs(static_cast<std::size_t>(count) * p.dimension());
          const Vector3 d = p.scenario().goal - p.scenario().start;
          for (int q = 0; q < count; ++q) {
            const bool near_line = q % 2 == 1;
            for (int j = 0; j < cp; ++j) {
              const Vector3 c = p.scenario().start + d * ((j + 1.0) / (cp + 1.0));
              for (int a = 0; a < 3; ++a) {
                const int i = 3 * j + a;
                std::uniform_real_distribution<double> u(p.lower()(i), p.upper()(i));
                std::uniform_real_distribution<double> jitter(-12, 12);
                double v = near_line ? c(a) + jitter(rng) : u(rng);
                if (near_line && a == 2) v = p.scenario().terrain.height(c.x(), c.y()) + 8 + jitter(rng) / 3;
                xs[static_cast<std::size_t>(q) * p.dimension() + i] = std::clamp(v, p.lower()(i), p.upper()(i));
              }
            }
          }
          p.evaluate_batch(xs.data(), count, batch);
          std::vector<double> fit(count);
          p.fitness_batch(xs.data(), count, 0.37, batch, fit.data());
          for (int q = 0; q < count; ++q) {
            Evaluation single;
            p.evaluate(xs.data() + static_cast<std::size_t>(q) * p.dimension(), ws, single);
            // evaluate_batch's results were overwritten by fitness_batch's identical chunks.
            const std::string where = std::string(isa_name(isa)) + " scenario " + std::to_string(k) + " cp " +
                                      std::to_string(cp) + " count " + std::to_string(count) + " path " +
                                      std::to_string(q);
            if (count <= batch.capacity) expect_same_bits(batch.evaluations[q], single, where);
            EXPECT_EQ(fit[q], p.fitness(xs.data() + static_cast<std::size_t>(q) * p.dimension(), 0.37, ws)) << where;
            // The batch's waypoints are the single evaluation's.
            Points w(p.spline().waypoints(), 3);
            batch.copy_waypoints(q, w.data());
            EXPECT_EQ(0, std::memcmp(w.data(), ws.waypoints.data(), sizeof(double) * w.size())) << where;
          }
        }
      }
    }
  set_active_isa(before);
}

TEST(Problem, BatchFitnessTakesAnyCountInChunks) {
  const Problem p(paper(4));
  Problem::BatchWorkspace batch(p, 16);
  Problem::Workspace ws(p);
  std::mt19937_64 rng(9);
  const int count = 50;  // 16 + 16 + 16 + 2
  std::vector<double> xs;
  for (int q = 0; q < count; ++q) {
    const Eigen::VectorXd xi = random_xi(p, rng);
    xs.insert(xs.end(), xi.data(), xi.data() + xi.size());
  }
  std::vector<double> fit(count);
  p.fitness_batch(xs.data(), count, 10.0, batch, fit.data());
  for (int q = 0; q < count; ++q) EXPECT_EQ(fit[q], p.fitness(xs.data() + q * p.dimension(), 10.0, ws));
  EXPECT_THROW(p.evaluate_batch(xs.data(), 17, batch), InvalidInput);
  EXPECT_THROW(Problem::BatchWorkspace(p, 0), InvalidInput);
  EXPECT_THROW(Problem::BatchWorkspace(p, Limits::kMaxParticles + 1), InvalidInput);
  EXPECT_EQ(Problem::BatchWorkspace(p, 30).stride % CostModel::kBatchBlock, 0);
}

TEST(Problem, LeadInEntersTheTurningTermsOnly) {
  const Scenario& s = paper(3);
  ProblemOptions with;
  // Arriving at the start heading south-east, across the way to the goal (north-east).
  with.lead_in =
      points({{s.start.x() - 6, s.start.y() + 6, s.start.z()}, {s.start.x() - 3, s.start.y() + 3, s.start.z()}});
  const Problem plain(s), led(s, with);
  Problem::Workspace wp(plain), wl(led);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd xi = random_xi(plain, rng);
    Evaluation a, b;
    plain.evaluate(xi.data(), wp, a);
    led.evaluate(xi.data(), wl, b);
    EXPECT_EQ(a.f1_length, b.f1_length);
    EXPECT_EQ(a.f3_radar, b.f3_radar);
    EXPECT_EQ(a.h1_nfz, b.h1_nfz);
    EXPECT_GE(b.g3_turn, a.g3_turn);
    // The hot path and the full evaluation agree, with the lead-in too.
    const Evaluation full = led.evaluate(xi);
    EXPECT_EQ(full.g3_turn, b.g3_turn);
    EXPECT_EQ(full.objective, b.objective);
    EXPECT_EQ(full.constraint_value, b.constraint_value);
    EXPECT_EQ(led.fitness(xi.data(), kFinalPenalty, wl), b.fitness(kFinalPenalty));
  }
  // A path leaving the start towards the goal turns by 90° after this lead-in.
  Eigen::VectorXd straight(plain.dimension());
  for (int j = 0; j < plain.decision_points(); ++j)
    straight.segment<3>(3 * j) = s.start + (j + 1.0) / (plain.decision_points() + 1) * (s.goal - s.start);
  EXPECT_LE(plain.evaluate(straight).g3_turn, 0.0);
  EXPECT_NEAR(led.evaluate(straight).g3_turn, deg(90) - s.limits.theta_max, 1e-9);
}

TEST(Problem, BatchEvaluationSeesTheLeadInLikeTheSingleOne) {
  const Scenario& s = paper(3);
  ProblemOptions with;
  with.lead_in =
      points({{s.start.x() - 6, s.start.y() + 6, s.start.z()}, {s.start.x() - 3, s.start.y() + 3, s.start.z()}});
  const Problem led(s, with);
  Problem::Workspace ws(led);
  Problem::BatchWorkspace batch(led, 24);
  std::mt19937_64 rng(5);
  std::vector<double> xs;
  for (int q = 0; q < 24; ++q) {
    const Eigen::VectorXd xi = random_xi(led, rng);
    xs.insert(xs.end(), xi.data(), xi.data() + xi.size());
  }
  led.evaluate_batch(xs.data(), 24, batch);
  for (int q = 0; q < 24; ++q) {
    Evaluation single;
    led.evaluate(xs.data() + static_cast<std::size_t>(q) * led.dimension(), ws, single);
    EXPECT_EQ(batch.evaluations[q].g3_turn, single.g3_turn) << q;
    EXPECT_EQ(batch.evaluations[q].f5_smoothness, single.f5_smoothness) << q;
    EXPECT_EQ(batch.evaluations[q].objective, single.objective) << q;
    EXPECT_EQ(batch.evaluations[q].constraint_value, single.constraint_value) << q;
  }
}

TEST(Problem, EmptyLeadInIsBitIdentical) {
  ProblemOptions empty;
  empty.lead_in = Points(0, 3);
  const Problem a(paper(4)), b(paper(4), empty);
  Problem::Workspace wa(a), wb(b);
  std::mt19937_64 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd xi = random_xi(a, rng);
    EXPECT_EQ(a.fitness(xi.data(), 3.7, wa), b.fitness(xi.data(), 3.7, wb));
  }
}

TEST(Problem, RejectsBadLeadIns) {
  const Scenario s = flat_world();
  ProblemOptions nan;
  nan.lead_in = points({{1, 2, std::nan("")}});
  EXPECT_THROW(nan.validate(), InvalidInput);
  EXPECT_THROW(Problem(s, nan), InvalidInput);
  ProblemOptions many;
  many.lead_in = Points::Constant(Limits::kMaxLeadIn + 1, 3, 5.0);
  EXPECT_THROW(many.validate(), InvalidInput);
  ProblemOptions far;
  far.lead_in = points({{1e5, 2, 3}});
  far.validate();  // the world box needs the scenario
  EXPECT_THROW(Problem(s, far), InvalidInput);
}
