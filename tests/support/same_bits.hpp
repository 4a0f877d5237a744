// Test helper: whether two arrays hold the same bits (not only equal values: -0.0, NaN payloads),
// for results that must not depend on threads, scenarios or the order of evaluation.
#pragma once

#include <cstring>
#include <vector>

namespace pw_test {

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace pw_test
