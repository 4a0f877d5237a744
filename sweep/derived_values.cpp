// pipewalker/sweep/derived_values.cpp — every design of a set checked against [define] before a
// run (sweep/design_set.hpp: check_derived_values).
#include <atomic>

#include "sweep/design_set.hpp"

namespace pw {

void check_derived_values(const DesignSet& set, const DefineSpec& define, const std::atomic<bool>* stop) {
  if (define.derived.empty()) return;
  for (std::uint64_t i = 0; i < set.count(); ++i) {
    if ((i & 0xFFFF) == 0 && stop && stop->load(std::memory_order_relaxed)) throw PreparationStopped();
    // design_at applies the definitions; applying them again to its result gives the same values
    // and says what the first pass did not.
    Design d = set.design_at(i);
    if (auto why = apply_definitions(define, d)) throw InputError("design " + std::to_string(i) + ": " + *why);
  }
}

}  // namespace pw
