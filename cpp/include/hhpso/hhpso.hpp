#pragma once

// The planner at a glance: include this header to plan with any algorithm.
//   hhpso::PlannerOptions options;            // the paper's settings plus hhpso's defaults
//   options.algorithm = "hhpso";              // one of hhpso::algorithm_names()
//   const hhpso::Result result = hhpso::plan(scenario, options);

#include "hhpso/auto_size.hpp"
#include "hhpso/optimizers/algorithms.hpp"
#include "hhpso/optimizers/registry.hpp"
#include "hhpso/planner.hpp"
#include "hhpso/planner_options.hpp"
#include "hhpso/problem.hpp"
#include "hhpso/result.hpp"
#include "hhpso/scenario.hpp"
#include "hhpso/search.hpp"
#include "hhpso/version.hpp"
