#pragma once

#include <string>
#include <vector>

namespace hhpso {

/// The optimizers hhpso::plan knows. The first three are HHPSO and its two ablations (one
/// PSO loop with pieces switched off); the others are the paper's baselines (section 4.1).
enum class Algorithm {
  Hhpso,         ///< "hhpso": heuristic initialization, penalty schedule, mutation, injection
  HeuristicPso,  ///< "heuristic-pso": heuristic initialization only, r = 10 throughout
  HybridPso,     ///< "hybrid-pso": uniform initialization, the hybrid operators
  Ga,            ///< "ga": genetic algorithm [10]
  Cipso,         ///< "cipso": comprehensively improved PSO [18]
  Jade,          ///< "jade": adaptive DE with optional external archive [12]
  Cipde,         ///< "cipde": DE powered by collective information [13]
  Mwps,          ///< "mwps": modified wolf pack search [17]
};

/// The algorithm's name as the CLI and Python take it ("hhpso", "heuristic-pso", …).
std::string to_string(Algorithm algorithm);
/// The algorithm of a name; InvalidInput naming the field "algorithm" otherwise.
Algorithm algorithm_from_string(const std::string& name);
/// Every algorithm's name, in the enum's order.
const std::vector<std::string>& algorithm_names();
/// True for HHPSO and its ablations (the algorithms built on the PSO loop).
bool is_pso(Algorithm algorithm);

}  // namespace hhpso
