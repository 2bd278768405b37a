// The optimizer registry: every algorithm's line builds a working optimizer through the one
// constructor shape, names are unique and found, unknown names are named with a guess.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "helpers.hpp"
#include "hhpso/error.hpp"
#include "hhpso/hhpso.hpp"

using namespace hhpso;
using hhpso_test::paper;

TEST(Registry, NamesAreUniqueAndInTheRegistryOrder) {
  std::set<std::string> names;
  ASSERT_EQ(algorithm_names().size(), optimizers().size());
  for (std::size_t k = 0; k < optimizers().size(); ++k) {
    const OptimizerInfo& info = optimizers()[k];
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(algorithm_names()[k], info.name);
    EXPECT_EQ(&find_optimizer(info.name), &info);
    EXPECT_FALSE(info.description.empty()) << info.name;
    EXPECT_FALSE(info.family.empty()) << info.name;
    EXPECT_TRUE(info.make && info.validate) << info.name;
  }
  EXPECT_EQ(algorithm_names().front(), "hhpso");
}

TEST(Registry, EveryLineBuildsAnOptimizerThatRuns) {
  for (const OptimizerInfo& info : optimizers()) {
    PlannerOptions o = PlannerOptions::paper(info.name);
    o.iterations = 3;
    o.particles = 8;
    const Problem p(paper(1), o.problem);
    Search search(p, p, o);
    const std::unique_ptr<Optimizer> optimizer = make_optimizer(p, o, o.context());
    const Result r = search.run(*optimizer, 1);
    EXPECT_EQ(r.iterations, 3) << info.name;
    EXPECT_GT(r.evaluations, 0) << info.name;
    // The planner builds the same optimizer: the same run.
    const Result planned = plan(paper(1), [&] {
      PlannerOptions q = o;
      q.seed = 0;
      return q;
    }());
    EXPECT_EQ(planned.algorithm, info.name);
  }
}

TEST(Registry, ThePsoVariantsDecideTheirPiecesOnly) {
  PlannerOptions o;
  o.algorithm = "heuristic-pso";
  const PlannerOptions d = o.decided();
  EXPECT_EQ(d.pso.penalty_schedule, std::optional<bool>(false));
  EXPECT_EQ(d.pso.heuristic_init, std::optional<bool>(true));
  o.pso.mutation = true;  // a switch given is kept
  EXPECT_EQ(o.decided().pso.mutation, std::optional<bool>(true));
  o.algorithm = "ga";  // a baseline decides nothing
  EXPECT_FALSE(o.decided().pso.heuristic_init.has_value());
  EXPECT_TRUE(find_optimizer("hhpso").route_seeds);
  EXPECT_FALSE(find_optimizer("hybrid-pso").route_seeds);
  EXPECT_FALSE(find_optimizer("jade").route_seeds);
}

TEST(Registry, UnknownNamesAreNamedWithAGuess) {
  try {
    find_optimizer("jada");
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("algorithm must be one of hhpso, heuristic-pso"), std::string::npos) << msg;
    EXPECT_NE(msg.find("got 'jada' (did you mean \"jade\"?)"), std::string::npos) << msg;
  }
  PlannerOptions o;
  o.algorithm = "pso";
  EXPECT_THROW(o.validate(), InvalidInput);
  EXPECT_THROW(plan(paper(1), o), InvalidInput);
}
