// pipewalker/job/key_rules.hpp — what values a job key takes: the RULE column of the key table
// (job/job_keys.hpp).
//
// A rule is a small value type. The same rule object is used by three readers of the table:
// io/ reads a TOML value into the key's field under it (io/key_readers.hpp), the job layer writes
// the field back as TOML text under it (job/key_text.hpp: defaults, the resolved job, the
// fingerprint), and describe() says it in words for `pipewalker keys`, the docs and messages.
// Structured rules (axes, points, variables, ...) name a value of several fields; their readers
// and writers are overloads on the rule type.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

namespace pw::rule {

// Any string / a non-empty string.
struct Text {};
struct NonEmptyText {};
// One of the words of the field's enum (core/words.hpp).
struct Word {};
// An integer in [lo, hi].
struct Integer {
  std::int64_t lo = 0, hi = std::numeric_limits<std::int64_t>::max();
};
// An even integer in [lo, hi].
struct EvenInteger {
  std::int64_t lo = 0, hi = 0;
};
// 0 (none) or an integer in [lo, hi].
struct ZeroOrInteger {
  std::int64_t lo = 0, hi = 0;
};
// A finite number in [lo, hi], either end open.
struct Real {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
};

// gait.lift: a number [m] (the swing height fixed) or a rule word ("min", "max").
struct Lift {};
// [sweep] axes: grid axes { key, values } / { key, from, to, step }, or sampled axes { key, lower, upper }.
struct SweepAxes {};
// [sweep] sampling = { method, n, seed, scramble }.
struct Sampling {};
// [sweep] points: a CSV file next to the job, or an inline list of designs.
struct Points {};
// [sweep] zip: axes { key, values } of one length that vary together.
struct Zip {};
// [optimize] variables, [sensitivity] parameters: { key, lower, upper } over numeric parameters.
struct BoundedKeys {};
// [optimize] starts: points, one value per variable.
struct Starts {};

// Words for messages and the key listing: "an integer in [1, 1073741824]", ...
std::string describe(Text);
std::string describe(NonEmptyText);
std::string describe(Word);  // the words themselves are listed by the key's text
std::string describe(const Integer& r);
std::string describe(const EvenInteger& r);
std::string describe(const ZeroOrInteger& r);
std::string describe(const Real& r);
std::string describe(Lift);
std::string describe(SweepAxes);
std::string describe(Sampling);
std::string describe(Points);
std::string describe(Zip);
std::string describe(BoundedKeys);
std::string describe(Starts);

}  // namespace pw::rule

#include "job/question_rules.hpp"  // [define], objectives, constraints, [pareto]
