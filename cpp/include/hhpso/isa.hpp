#pragma once

#include <string>

/// Forces a function inline (GCC, Clang): a helper of the batch kernels is then built inside
/// each instruction set's copy of a kernel, not called as baseline code from the AVX2 one.
#if defined(__GNUC__)
#define HHPSO_ALWAYS_INLINE __attribute__((always_inline))
#else
#define HHPSO_ALWAYS_INLINE
#endif

namespace hhpso {

/// The vector instruction sets the batch kernels (CostModel::evaluate_batch and
/// BSpline::evaluate_batch) are built for.
///
/// The library is compiled for the baseline of its target (SSE2 on x86-64) and carries the
/// batch kernel once more, built for AVX2, chosen at run time when the CPU supports it
/// (AVX-512 was measured no faster than AVX2 for these loops). Every level gives the same
/// numbers to the last bit: the kernels use only operations IEEE 754 rounds exactly (+, −,
/// ×, ÷, √, min, max, compare), in the same order, and never a fused multiply-add (the build
/// has -ffp-contract=off). Only the speed differs.
enum class Isa { Baseline, Avx2 };

/// "baseline" or "avx2".
const char* isa_name(Isa isa);
/// The widest level this CPU (and this build) supports; Baseline off x86-64.
Isa best_isa();
/// The level the batch kernels use: best_isa() unless lowered by set_active_isa() or, at the
/// first call, by the environment variable HHPSO_ISA (baseline or avx2; a level the CPU lacks
/// falls back to the best it has). Throws InvalidInput naming the variable when it holds any
/// other value (and again at every call until it is mended: nothing is evaluated with it).
Isa active_isa();
/// Choose the level (for benchmarks and for tests that compare the levels). Throws
/// InvalidInput when the CPU or the build lacks it. Process-wide; safe from any thread.
void set_active_isa(Isa isa);
/// Parses "baseline" or "avx2"; throws InvalidInput naming the value otherwise.
Isa parse_isa(const std::string& name);

}  // namespace hhpso
