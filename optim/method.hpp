// pipewalker/optim/method.hpp — the optimizer's methods and their words: the one place they are
// spelt (the job parser, the adapter and the files all use these). No NLopt here.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace pw::optim {

enum class Method { Cobyla, NelderMead, Bobyqa, Sbplx };

// The words of Method, in enum order.
inline constexpr std::array<std::string_view, 4> kMethodWords{"cobyla", "neldermead", "bobyqa", "sbplx"};

constexpr std::string_view method_name(Method m) { return kMethodWords[static_cast<std::size_t>(m)]; }  // ToString
constexpr std::optional<Method> parse_method(std::string_view name) {                                  // StringTo
  for (std::size_t i = 0; i < kMethodWords.size(); ++i)
    if (kMethodWords[i] == name) return static_cast<Method>(i);
  return std::nullopt;
}

}  // namespace pw::optim
