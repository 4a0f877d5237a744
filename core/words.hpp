// pipewalker/core/words.hpp — each enum's words, spelt in one place.
//
// An enum whose values have names in job files, outputs, messages or Python declares them once,
// in enum order, next to the enum:
//     enum class KappaRule { Quarter, MinMax };
//     PW_ENUM_WORDS(KappaRule, "quarter", "minmax");
// and every reader and writer goes through word(e), words<E>() and from_word<E>(s). The words are
// string literals: word(e).data() is a C string.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace pw {

// Specialised by PW_ENUM_WORDS for every enum with words.
template <class E>
struct EnumWords;

#define PW_ENUM_WORDS(E, ...)                                                                   \
  template <>                                                                                   \
  struct EnumWords<E> {                                                                         \
    static constexpr auto list = std::to_array<std::string_view>({__VA_ARGS__});                \
  }

// The word of `e`.
template <class E>
constexpr std::string_view word(E e) {
  return EnumWords<E>::list[static_cast<std::size_t>(e)];
}
// Every word of E, in enum order (for "expected one of ..." messages and flag tables).
template <class E>
constexpr std::span<const std::string_view> words() {
  return EnumWords<E>::list;
}
// The value whose word is `s`, or nullopt.
template <class E>
constexpr std::optional<E> from_word(std::string_view s) {
  const auto& w = EnumWords<E>::list;
  for (std::size_t i = 0; i < w.size(); ++i)
    if (w[i] == s) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace pw
