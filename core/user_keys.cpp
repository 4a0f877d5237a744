// pipewalker/core/user_keys.cpp — see core/user_keys.hpp.
#include "core/user_keys.hpp"

#include <array>
#include <atomic>
#include <cctype>
#include <mutex>
#include <utility>

namespace pw {
namespace {

template <std::size_t K>
double get_slot(const Design& d) { return d.user[K]; }
template <std::size_t K>
void set_slot(Design& d, double v) { d.user[K] = v; }

struct Registry;
template <std::size_t... K>
void fill_accessors(Registry& r, std::index_sequence<K...>);

struct Registry {
  Registry() { fill_accessors(*this, std::make_index_sequence<kUserKeys>{}); }
  std::mutex mutex;
  std::array<std::string, kUserKeys> names;
  std::array<ParameterSpec, kUserKeys> specs;
  std::atomic<std::size_t> used{0};  // slots [0, used) are filled and never change again
};

template <std::size_t... K>
void fill_accessors(Registry& r, std::index_sequence<K...>) {
  ((r.specs[K].get = &get_slot<K>, r.specs[K].set = &set_slot<K>), ...);
}

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

bool is_user_key(std::string_view key) {
  if (!key.starts_with(kUserKeyPrefix)) return false;
  const std::string_view name = key.substr(kUserKeyPrefix.size());
  if (name.empty() || std::isdigit(static_cast<unsigned char>(name[0]))) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

const ParameterSpec* find_user_key(std::string_view key) {
  if (!key.starts_with(kUserKeyPrefix)) return nullptr;
  Registry& r = registry();
  const std::size_t n = r.used.load(std::memory_order_acquire);
  for (std::size_t i = 0; i < n; ++i)
    if (r.names[i] == key) return &r.specs[i];
  return nullptr;
}

const ParameterSpec* register_user_key(std::string_view key, std::string* why) {
  if (!is_user_key(key)) {
    if (why) *why = "a user variable is named define.NAME, NAME letters, digits and '_' (not starting with a digit)";
    return nullptr;
  }
  if (const ParameterSpec* s = find_user_key(key)) return s;
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  const std::size_t n = r.used.load(std::memory_order_relaxed);
  for (std::size_t i = 0; i < n; ++i)
    if (r.names[i] == key) return &r.specs[i];
  if (n == kUserKeys) {
    if (why) *why = "more than " + std::to_string(kUserKeys) + " distinct [define] variables in one process";
    return nullptr;
  }
  r.names[n] = std::string(key);
  ParameterSpec& s = r.specs[n];
  s.key = r.names[n];
  s.unit = "1";
  s.description = "a user variable of [define]";
  s.rule = ValueRule::Finite;
  r.used.store(n + 1, std::memory_order_release);
  return &s;
}

}  // namespace pw
