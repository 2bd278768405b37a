#include "hhpso/isa.hpp"

#include <atomic>
#include <cstdlib>
#include <string>

#include "hhpso/error.hpp"

namespace hhpso {
namespace {

Isa detect() {
#if defined(HHPSO_X86_DISPATCH)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2")) return Isa::Avx2;
#endif
  return Isa::Baseline;
}

Isa from_environment(Isa best) {
  const char* name = std::getenv("HHPSO_ISA");
  if (name == nullptr) return best;
  const std::string value(name);
  if (value != "baseline" && value != "avx2")
    throw InvalidInput("HHPSO_ISA must be baseline or avx2, got '" + value + "'");
  const Isa wanted = parse_isa(value);
  return static_cast<int>(wanted) <= static_cast<int>(best) ? wanted : best;
}

std::atomic<int>& active() {
  static std::atomic<int> level{static_cast<int>(from_environment(best_isa()))};
  return level;
}

}  // namespace

const char* isa_name(Isa isa) {
  switch (isa) {
    case Isa::Avx2: return "avx2";
    case Isa::Baseline: break;
  }
  return "baseline";
}

Isa parse_isa(const std::string& name) {
  if (name == "baseline") return Isa::Baseline;
  if (name == "avx2") return Isa::Avx2;
  throw InvalidInput("isa must be baseline or avx2, got '" + name + "'");
}

Isa best_isa() {
  static const Isa best = detect();
  return best;
}

Isa active_isa() { return static_cast<Isa>(active().load(std::memory_order_relaxed)); }

void set_active_isa(Isa isa) {
  if (static_cast<int>(isa) > static_cast<int>(best_isa()))
    throw InvalidInput(std::string("isa ") + isa_name(isa) + " is not supported here (best: " + isa_name(best_isa()) +
                       ")");
  active().store(static_cast<int>(isa), std::memory_order_relaxed);
}

}  // namespace hhpso
