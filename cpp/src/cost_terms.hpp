#pragma once
// How the cost model combines its terms (docs/model.md, eq. 7 and 18; private to the
// library): one home for CV, F and the paper's success, used by the hot path
// (cost_kernels.cpp) and by the lead-in's turn (cost.cpp) alike.

#include "hhpso/evaluation.hpp"
#include "hhpso/isa.hpp"
#include "hhpso/scenario.hpp"

namespace hhpso::detail {

/// CV (the squared positive parts of g1..g4 plus h1), F (the weighted objectives) and the
/// paper's success of `e` from its terms. Inlined into the kernels: the same operations in
/// the same order wherever it is used.
HHPSO_ALWAYS_INLINE inline void combine_terms(const Scenario& scenario, Evaluation& e) {
  const auto sq = [](double g) { return g > 0.0 ? g * g : 0.0; };
  e.constraint_value = sq(e.g1_climb) + sq(e.g2_glide) + sq(e.g3_turn) + sq(e.g4_altitude) + e.h1_nfz;
  const auto& wt = scenario.weights;
  e.objective =
      wt[0] * e.f1_length + wt[1] * e.f2_altitude + wt[2] * e.f3_radar + wt[3] * e.f4_missile + wt[4] * e.f5_smoothness;
  e.success = e.constraint_value <= kSuccessMaxConstraintValue && e.conditions_met() >= kSuccessMinConditions;
}

}  // namespace hhpso::detail
