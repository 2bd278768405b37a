#include "hhpso/optimizers/registry.hpp"

#include "hhpso/detail/format.hpp"
#include "hhpso/error.hpp"
#include "hhpso/optimizers/algorithms.hpp"
#include "hhpso/planner_options.hpp"

namespace hhpso {

namespace {

/// An algorithm whose optimizer T takes the options family `member` of PlannerOptions.
template <class T, auto member>
OptimizerInfo family(std::string name, std::string family_name, std::string description) {
  OptimizerInfo info;
  info.name = std::move(name);
  info.description = std::move(description);
  info.family = std::move(family_name);
  info.make = [](const Problem& problem, const PlannerOptions& options, const OptimizerContext& context) {
    return std::make_unique<T>(problem, options.*member, context);
  };
  info.validate = [](const PlannerOptions& options) { (options.*member).validate(); };
  return info;
}

/// A variant of the PSO loop: the pieces it has where pso.* leaves them unset. With the
/// heuristic initialization it starts partly from route seeds where the world needs them
/// (pso.route_seed); a variant without it never does, even with heuristic_init switched on.
OptimizerInfo pso_variant(std::string name, PsoOptions::Pieces pieces, bool route_seeds, std::string description) {
  OptimizerInfo info = family<Pso, &PlannerOptions::pso>(std::move(name), "pso", std::move(description));
  info.decide = [pieces](PlannerOptions& o) { o.pso = o.pso.with_pieces(pieces); };
  if (route_seeds)
    info.route_seeds = [](const PlannerOptions& o) { return o.pso.route_seed && o.pieces().heuristic_init; };
  return info;
}

}  // namespace

const std::vector<OptimizerInfo>& optimizers() {
  static const std::vector<OptimizerInfo> registry = {
      pso_variant("hhpso", PsoOptions::kHhpso, true,
                  "HHPSO: heuristic initialization, penalty schedule, mutation, injection"),
      pso_variant("heuristic-pso", PsoOptions::kHeuristicPso, true,
                  "heuristic initialization only, r = 10 throughout (ablation)"),
      pso_variant("hybrid-pso", PsoOptions::kHybridPso, false,
                  "uniform initialization, the hybrid operators (ablation)"),
  // The paper's baselines and any algorithm added since: one line each in algorithms.hpp.
#define HHPSO_REGISTRY_LINE(Class, name, description) family<Class, &PlannerOptions::name>(#name, #name, description),
      HHPSO_OPTIMIZERS(HHPSO_REGISTRY_LINE)
#undef HHPSO_REGISTRY_LINE
  };
  return registry;
}

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const OptimizerInfo& info : optimizers()) v.push_back(info.name);
    return v;
  }();
  return names;
}

const OptimizerInfo& find_optimizer(const std::string& name) {
  for (const OptimizerInfo& info : optimizers())
    if (info.name == name) return info;
  std::string list;
  for (const auto& n : algorithm_names()) list += (list.empty() ? "" : ", ") + n;
  throw InvalidInput("algorithm must be one of " + list + ", got '" + detail::printable(name) + "'" +
                     detail::did_you_mean(name, algorithm_names()));
}

std::unique_ptr<Optimizer> make_optimizer(const Problem& problem, const PlannerOptions& options,
                                          const OptimizerContext& context) {
  const OptimizerInfo& info = find_optimizer(options.algorithm);
  return info.make(problem, info.decide ? options.decided() : options, context);
}

}  // namespace hhpso
