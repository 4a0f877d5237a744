// pipewalker/job/question_rules.hpp — the rules of the question tables' keys (job/question_keys.hpp),
// part of job/key_rules.hpp (which includes this file at its end).
#pragma once

#include <string>

namespace pw::rule {
// [define]: { NAME = number (the variable define.NAME), KEY = "expression" (a derived key) }.
struct Define {};
// One objective: an output or expression of outputs and keys.
struct Expr {};
// [ { expr = E, min = A, max = B }, ... ].
struct Constraints {};
// [ { expr = E, sense = "maximize" | "minimize" }, ... ], 2 or 3.
struct Objectives {};
// An array of numbers, one per objective.
struct Reals {};
std::string describe(Define);
std::string describe(Expr);
std::string describe(Constraints);
std::string describe(Objectives);
std::string describe(Reals);
}  // namespace pw::rule
