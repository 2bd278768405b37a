// Bindings of hhpso/isa.hpp: which vector instruction set the batch kernels use.

#include "hhpso/isa.hpp"
#include "common.hpp"

namespace hhpso_py {

void bind_isa(py::module_& m) {
  m.def(
      "best_isa", [] { return std::string(hhpso::isa_name(hhpso::best_isa())); },
      "The widest instruction set of the batch kernels this CPU supports: 'avx2' or 'baseline'.");
  m.def(
      "active_isa", [] { return std::string(hhpso::isa_name(hhpso::active_isa())); },
      "The instruction set the batch kernels use now (best_isa() unless lowered by "
      "set_active_isa or the HHPSO_ISA environment variable). Every level gives the same "
      "numbers to the last bit; only the speed differs.");
  m.def(
      "set_active_isa", [](const std::string& name) { hhpso::set_active_isa(hhpso::parse_isa(name)); }, py::arg("name"),
      "Choose the batch kernels' instruction set, 'baseline' or 'avx2' (process-wide). "
      "Raises ValueError for an unknown name or one this CPU lacks.");
}

}  // namespace hhpso_py
