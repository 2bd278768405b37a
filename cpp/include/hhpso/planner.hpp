#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "hhpso/optimizers/registry.hpp"
#include "hhpso/planner_options.hpp"
#include "hhpso/result.hpp"
#include "hhpso/scenario.hpp"

namespace hhpso {

/// Plan a path on `scenario`: validates the options, fits the problem sizes to the world
/// (options.sized_problem; options.auto_size), builds the problems once, runs
/// `restarts` independent runs of the algorithm on `threads` threads and returns the best
/// (strict success, then success, then fitness), each run ending with its refinement
/// (options.refine). The result for a seed does not depend on the thread count (without a
/// time budget). Under a budget (time_budget_ms, evaluation_budget) with refinement on, the
/// budget goes to the portfolio instead: runs of `iterations` iterations with new seeds,
/// each refined until it converges, one after the other while the budget lasts (restarts
/// and threads are then not used), and a larger budget never gives a less strict plan nor a
/// higher F. With refinement off (the paper configuration) a time budget stretches the
/// schedules of each restart over its share. Either way the plan ends within the budget
/// plus about one run's last iteration and final choice. Throws Cancelled when
/// options.cancel is raised.
Result plan(const Scenario& scenario, const PlannerOptions& options = {});

/// Seed of restart k of a plan seeded `seed` (splitmix64 of both), so that a restart's run
/// does not depend on which thread runs it.
std::uint64_t restart_seed(std::uint64_t seed, int restart);

/// Run restarts 0..K−1 of `run` (called as run(restart_index)) on `threads` threads and
/// return the best by better_result. A run may decline (return nothing: its share of a time
/// budget is gone before it starts); at least one must not. Exceptions in a run are
/// rethrown.
Result run_restarts(int restarts, int threads, const std::function<std::optional<Result>(int)>& run);

}  // namespace hhpso
