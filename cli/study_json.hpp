// pipewalker/cli/study_json.hpp — JSON pieces the sampled studies' commands share
// (sensitivity, uncertainty): a number (NaN, inf as null), a number as an object key in its
// shortest round-trip form ("0.05"), and a parameter with its distribution.
#pragma once

#include <charconv>
#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "job/sweep_spec.hpp"

namespace pw::cli {

inline nlohmann::ordered_json json_number(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

inline std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// {"distribution", its fields ("mean", "sd", "truncate", ...), "lower", "upper"} (an uncut end null).
inline nlohmann::ordered_json distribution_json(const BoundedParameter& p) {
  nlohmann::ordered_json j;
  const Distribution& d = p.distribution;
  j["distribution"] = std::string(word(d.kind));
  for (const auto& [name, v] : {std::pair{"mean", d.mean}, std::pair{"sd", d.sd}, std::pair{"median", d.median},
                                std::pair{"log_sd", d.log_sd}, std::pair{"mode", d.mode}, std::pair{"truncate", d.truncate}})
    if (std::isfinite(v)) j[name] = v;
  j["lower"] = json_number(p.lower);
  j["upper"] = json_number(p.upper);
  return j;
}

}  // namespace pw::cli
