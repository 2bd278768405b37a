#include "hhpso/optimizers/registry.hpp"

#include "hhpso/error.hpp"

namespace hhpso {

namespace {
constexpr Algorithm kAll[] = {Algorithm::Hhpso, Algorithm::HeuristicPso, Algorithm::HybridPso,
                              Algorithm::Ga,    Algorithm::Cipso,        Algorithm::Jade,
                              Algorithm::Cipde, Algorithm::Mwps};
}  // namespace

std::string to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::Hhpso: return "hhpso";
    case Algorithm::HeuristicPso: return "heuristic-pso";
    case Algorithm::HybridPso: return "hybrid-pso";
    case Algorithm::Ga: return "ga";
    case Algorithm::Cipso: return "cipso";
    case Algorithm::Jade: return "jade";
    case Algorithm::Cipde: return "cipde";
    case Algorithm::Mwps: return "mwps";
  }
  return "hhpso";
}

const std::vector<std::string>& algorithm_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (Algorithm a : kAll) v.push_back(to_string(a));
    return v;
  }();
  return names;
}

Algorithm algorithm_from_string(const std::string& name) {
  for (Algorithm a : kAll)
    if (to_string(a) == name) return a;
  std::string list;
  for (const auto& n : algorithm_names()) list += (list.empty() ? "" : ", ") + n;
  throw InvalidInput("algorithm must be one of " + list + ", got '" + name + "'");
}

bool is_pso(Algorithm algorithm) {
  return algorithm == Algorithm::Hhpso || algorithm == Algorithm::HeuristicPso ||
         algorithm == Algorithm::HybridPso;
}

}  // namespace hhpso
