// PlannerOptions: the paper's defaults, the paper-exact configuration, the algorithms as
// sets of PSO pieces, and validation that names the option.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/planner_options.hpp"

using namespace hhpso;

namespace {

// The message of the InvalidInput that validate() throws, or "" if it does not throw.
std::string error_of(const PlannerOptions& o) {
  try {
    o.validate();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PlannerOptions, DefaultsAreThePapersSettings) {
  const PlannerOptions o;
  EXPECT_EQ(o.algorithm, "hhpso");
  EXPECT_EQ(o.particles, 30);
  EXPECT_EQ(o.iterations, 25);
  EXPECT_EQ(o.problem.waypoints, 35);
  EXPECT_EQ(o.pso.w, 1.0);
  EXPECT_EQ(o.pso.c1, 1.5);
  EXPECT_EQ(o.pso.c2, 1.5);
  EXPECT_EQ(o.pso.cauchy_scale, 2.0);
  EXPECT_EQ(o.pso.injection_decay, 0.9);
  EXPECT_NO_THROW(o.validate());
  const PlannerOptions p = PlannerOptions::paper();
  EXPECT_FALSE(p.margins.any());
  EXPECT_FALSE(p.feasibility_first);
  EXPECT_FALSE(p.segment_checks);
  EXPECT_FALSE(p.strict_archive);
  EXPECT_FALSE(p.feasible_archive);
  EXPECT_FALSE(p.repair);
  EXPECT_FALSE(p.pso.init_clearance_floor);
  EXPECT_EQ(p.pso.velocity_clamp, 0.0);  // the paper has no velocity clamp
  EXPECT_GT(o.pso.velocity_clamp, 0.0);  // the defaults do
  EXPECT_NO_THROW(p.validate());
}

TEST(PlannerOptions, AlgorithmsAreSetsOfPieces) {
  PlannerOptions o;
  auto p = o.pieces();
  EXPECT_TRUE(p.heuristic_init && p.penalty_schedule && p.mutation && p.injection);
  o.algorithm = "heuristic-pso";
  p = o.pieces();
  EXPECT_TRUE(p.heuristic_init);
  EXPECT_FALSE(p.penalty_schedule || p.mutation || p.injection);
  o.algorithm = "hybrid-pso";
  p = o.pieces();
  EXPECT_FALSE(p.heuristic_init);
  EXPECT_TRUE(p.penalty_schedule && p.mutation && p.injection);
  // An explicit switch wins over the algorithm's default.
  o.pso.heuristic_init = true;
  o.pso.injection = false;
  p = o.pieces();
  EXPECT_TRUE(p.heuristic_init);
  EXPECT_FALSE(p.injection);
}

TEST(PlannerOptions, BadOptionsNameTheOptionAndTheValue) {
  struct Case {
    void (*set)(PlannerOptions&);
    const char* expect;
  };
  const Case cases[] = {
      {[](PlannerOptions& o) { o.particles = 0; }, "particles must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.iterations = -3; }, "iterations must be >= 1, got -3"},
      {[](PlannerOptions& o) { o.iterations = 0; }, "iterations must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.problem.waypoints = 3; }, "waypoints must be >= 4, got 3"},
      {[](PlannerOptions& o) { o.problem.control_points = 1; }, "control_points must be >= 2, got 1"},
      {[](PlannerOptions& o) { o.time_budget_ms = -5; }, "time_budget_ms must be >= 0, got -5"},
      {[](PlannerOptions& o) { o.time_budget_ms = std::nan(""); }, "time_budget_ms must be finite"},
      {[](PlannerOptions& o) { o.restarts = 0; }, "restarts must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.threads = 0; }, "threads must be >= 1, got 0"},
      {[](PlannerOptions& o) { o.pso.cauchy_scale = 0; }, "cauchy_scale must be > 0, got 0"},
      {[](PlannerOptions& o) { o.pso.injection_decay = 1.5; }, "injection_decay must be <= 1, got 1.5"},
      {[](PlannerOptions& o) { o.pso.first_injection = 31; }, "first_injection must be <= particles"},
      {[](PlannerOptions& o) { o.pso.velocity_clamp = -1; }, "velocity_clamp must be >= 0, got -1"},
      {[](PlannerOptions& o) { o.margins.nfz = -1; }, "margins.nfz must be >= 0, got -1"},
  };
  for (const Case& c : cases) {
    PlannerOptions o;
    c.set(o);
    const std::string msg = error_of(o);
    EXPECT_NE(msg.find(c.expect), std::string::npos) << "got: '" << msg << "'";
  }
}
