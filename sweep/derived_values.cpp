// pipewalker/sweep/derived_values.cpp — every design of a set checked against [define] before a
// run (sweep/design_set.hpp: check_derived_values).
#include <algorithm>
#include <atomic>

#include "sweep/design_set.hpp"

namespace pw {

void check_derived_values(const DesignSet& set, const DefineSpec& define, const std::atomic<bool>* stop) {
  if (define.derived.empty()) return;
  constexpr std::uint64_t kBlock = 65536;  // designs generated a block at a time (a sampled set: one seek)
  for (std::uint64_t b = 0; b < set.count(); b += kBlock) {
    if (stop && stop->load(std::memory_order_relaxed)) throw PreparationStopped();
    const std::uint64_t e = std::min(set.count(), b + kBlock);
    const DesignSet::DesignsIn design = set.designs_in(b, e);
    for (std::uint64_t i = b; i < e; ++i) {
      // designs_in applies the definitions; applying them again to its result gives the same
      // values and says what the first pass did not.
      Design d = design(i);
      if (auto why = apply_definitions(define, d)) throw InputError("design " + std::to_string(i) + ": " + *why);
    }
  }
}

}  // namespace pw
