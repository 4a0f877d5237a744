// Test helper: a speed scratch with every column of every sample flagged, as if no screen had
// cleared any (the solves then bound and solve all of them).
#pragma once

#include <cstddef>

#include "core/speed_tables.hpp"

namespace pw_test {

// fail_mask all ones and every sample in flagged, for the scratch's samples.
inline void flag_everything(pw::detail::SpeedScratch& sc) {
  const int S = sc.samples + 1;
  sc.fail_mask.setConstant(S, double((1 << (2 * pw::kPairs)) - 1));
  sc.flagged.resize(std::size_t(S));
  for (int n = 0; n < S; ++n) sc.flagged[std::size_t(n)] = n;
}

}  // namespace pw_test
