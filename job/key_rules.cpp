// pipewalker/job/key_rules.cpp — the rules in words; see job/key_rules.hpp.
#include "job/key_rules.hpp"

#include <cmath>
#include <cstdio>
#include <span>

#include "job/sweep_spec.hpp"

namespace pw::rule {
namespace {

std::string integer_text(std::int64_t v) {
  if (v == std::numeric_limits<std::int64_t>::max()) return "2^63 - 1";
  // Powers of ten and two as people write them.
  for (int e = 6; e <= 18; ++e) {
    std::int64_t p = 1;
    for (int k = 0; k < e; ++k) p *= 10;
    if (v == p) return "10^" + std::to_string(e);
  }
  for (int e = 20; e <= 62; ++e)
    if (v == (std::int64_t(1) << e)) return "2^" + std::to_string(e);
  return std::to_string(v);
}

std::string one_of(std::span<const std::string_view> w) {
  std::string s = "one of ";
  for (std::size_t i = 0; i < w.size(); ++i) s += (i ? ", \"" : "\"") + std::string(w[i]) + "\"";
  return s;
}

std::string real_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string describe(Text) { return "a string"; }
std::string describe(NonEmptyText) { return "a non-empty string"; }
std::string describe(Word) { return "a word"; }
std::string describe(const Integer& r) {
  if (r.hi == std::numeric_limits<std::int64_t>::max()) return "an integer >= " + integer_text(r.lo);
  return "an integer in [" + integer_text(r.lo) + ", " + integer_text(r.hi) + "]";
}
std::string describe(const EvenInteger& r) {
  return "an even integer in [" + integer_text(r.lo) + ", " + integer_text(r.hi) + "]";
}
std::string describe(const ZeroOrInteger& r) {
  return "0 or an integer in [" + integer_text(r.lo) + ", " + integer_text(r.hi) + "]";
}
std::string describe(const Real& r) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (!lo && !hi) return "a finite number";
  if (!hi) return std::string("a number ") + (r.lo_open ? "> " : ">= ") + real_text(r.lo);
  if (!lo) return std::string("a number ") + (r.hi_open ? "< " : "<= ") + real_text(r.hi);
  return std::string("a number in ") + (r.lo_open ? "(" : "[") + real_text(r.lo) + ", " + real_text(r.hi) +
         (r.hi_open ? ")" : "]");
}
std::string describe(Lift) { return "a positive number [m], or \"min\" or \"max\""; }
std::string describe(SweepAxes) { return "an array of axes"; }
std::string describe(Sampling) {
  const SamplingSpec d{};
  return "{ method = M, n = N, seed = S, scramble = W }: method " + one_of(words<SamplingMethod>()) +
         "; n points, an integer in [2, " + integer_text(kMaxSampledPoints) + "]; seed an integer >= 0 (default " +
         std::to_string(d.seed) + "); scramble (sobol only) " + one_of(words<SobolScramble>()) + " (default \"" +
         std::string(word(d.scramble)) + "\")";
}
std::string describe(Points) {
  return "a CSV file (relative to the job file; a header naming numeric keys, one design per row) or an inline array "
         "[ { KEY = VALUE, ... }, ... ]";
}
std::string describe(Zip) { return "an array of { key = K, values = [...] }, at least two, all of one length"; }
std::string describe(BoundedKeys) {
  return "an array of { key = K, lower = A, upper = B } over numeric keys, lower < upper";
}
std::string describe(Starts) { return "an array of points, each an array of one number per variable"; }

}  // namespace pw::rule
