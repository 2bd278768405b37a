#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hhpso/optimizers/optimizer.hpp"

namespace hhpso {

class Problem;
struct PlannerOptions;

/// Builds an algorithm's optimizer for one run on the searched problem: it takes the
/// algorithm's options family out of the PlannerOptions and calls the family's one
/// constructor shape, (problem, its options, context).
using OptimizerFactory = std::function<std::unique_ptr<Optimizer>(const Problem& problem, const PlannerOptions& options,
                                                                  const OptimizerContext& context)>;

/// One algorithm hhpso::plan knows: a line of the registry (optimizers(), registry.cpp).
/// Adding an algorithm is its header (options struct with its field table, and the class),
/// its source and one such line (docs/layout-and-development.md).
struct OptimizerInfo {
  std::string name;         ///< as PlannerOptions::algorithm, the CLI and Python take it
  std::string description;  ///< one line, for --help and the docs
  /// Its options family: the PlannerOptions member it reads ("pso", "ga", …), also the
  /// Python keyword and the prefix of the family's fields in messages ("ga.mutation").
  std::string family;
  OptimizerFactory make;
  /// Checks its options family (the family's own validate()); PlannerOptions::validate
  /// calls it once per family.
  std::function<void(const PlannerOptions&)> validate;
  /// Fills in what the algorithm decides where the caller left it unset (the PSO variants'
  /// pieces); empty when it decides nothing.
  std::function<void(PlannerOptions&)> decide;
  /// Whether its runs start partly from route seeds (RouteSeed) where the world needs them,
  /// under these options; empty: never.
  std::function<bool(const PlannerOptions&)> route_seeds;
};

/// Every algorithm, in the order the CLI, the bench and the docs list them: HHPSO and its
/// two ablations (one PSO loop with pieces switched off), then the paper's baselines
/// (section 4.1).
const std::vector<OptimizerInfo>& optimizers();
/// The algorithm named `name`; InvalidInput naming the field "algorithm", the known names
/// and the closest one otherwise.
const OptimizerInfo& find_optimizer(const std::string& name);
/// Every algorithm's name, in the registry's order.
const std::vector<std::string>& algorithm_names();

/// The optimizer of options.algorithm on the searched problem `problem` (which must outlive
/// it), with what the algorithm decides filled in (OptimizerInfo::decide).
std::unique_ptr<Optimizer> make_optimizer(const Problem& problem, const PlannerOptions& options,
                                          const OptimizerContext& context);

}  // namespace hhpso
