// pipewalker/job/key_text.cpp — job keys' values as TOML text; see job/key_text.hpp.
#include "job/key_text.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/parameters.hpp"
#include "job/study_rules.hpp"

namespace pw {

namespace toml_text {

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";  // TOML: a float stays a float
  return s;
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string key(std::string_view k) {
  const bool bare = !k.empty() && k.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") ==
                                      std::string_view::npos;
  return bare ? std::string(k) : quoted(k);
}

}  // namespace toml_text

namespace {

using toml_text::number;
using toml_text::quoted;

std::string number_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + number(v[i]);
  return s + "]";
}

// A value of a numeric parameter as a job writes it: whole-number keys as integers.
std::string parameter_text(const std::string& key, double v) {
  const ParameterSpec* p = find_parameter(key);
  if (p && (p->rule == ValueRule::Sign || p->rule == ValueRule::PositiveInteger) && v == std::floor(v))
    return std::to_string(static_cast<long long>(v));
  return number(v);
}

std::string axis_list(const std::vector<SweepAxis>& axes) {
  std::string s = "[";
  for (std::size_t i = 0; i < axes.size(); ++i) {
    s += i ? ", " : " ";
    s += "{ key = " + quoted(axes[i].key) + ", values = [";
    for (std::size_t k = 0; k < axes[i].values.size(); ++k)
      s += (k ? ", " : "") + parameter_text(axes[i].key, axes[i].values[k]);
    s += "] }";
  }
  return s + " ]";
}

template <class B>
std::string bounded_list(const std::vector<B>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i)
    s += std::string(i ? ", " : " ") + "{ key = " + quoted(v[i].key) + ", lower = " + number(v[i].lower) +
         ", upper = " + number(v[i].upper) + " }";
  return s + " ]";
}

std::uint64_t fnv1a(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace

OptText value_text(const std::string& s, rule::Text, TextMode) { return quoted(s); }
OptText value_text(const std::string& s, rule::NonEmptyText, TextMode) {
  if (s.empty()) return std::nullopt;
  return quoted(s);
}

OptText value_text(double v, const rule::Real&, TextMode) { return number(v); }

OptText value_text(const Design& d, rule::Lift, TextMode) {
  if (d.lift_rule == LiftRule::Fixed) return number(d.lift_value);
  return quoted(word(d.lift_rule));
}

OptText value_text(const SweepSpec& s, rule::SweepAxes, TextMode m) {
  if (!s.bounded.empty()) return value_text(s.bounded, rule::BoundedKeys{}, m);
  if (s.axes.empty()) return std::nullopt;
  return axis_list(s.axes);
}

OptText value_text(const SweepSpec& s, rule::Sampling, TextMode) {
  if (!s.sampling) return std::nullopt;
  const SamplingSpec& p = *s.sampling;
  std::string t = "{ method = " + quoted(word(p.method)) + ", n = " + std::to_string(p.n) + ", seed = " + std::to_string(p.seed);
  if (p.method == SamplingMethod::Sobol) t += ", scramble = " + quoted(word(p.scramble));  // sobol only
  return t + " }";
}

// Full: the designs inline, [ { "robot.l2" = 0.2, ... }, ... ] (a CSV's designs too: the resolved
// job does not need the file). Digest: the keys, the count and a hash of the values.
OptText value_text(const SweepSpec& s, rule::Points, TextMode mode) {
  if (!s.points) return std::nullopt;
  const PointList& p = *s.points;
  const std::size_t k = p.keys.size();
  if (mode == TextMode::Digest) {
    std::string keys = "[";
    for (std::size_t j = 0; j < k; ++j) keys += (j ? ", " : "") + quoted(p.keys[j]);
    std::string values;
    values.reserve(p.values.size() * 20);
    for (double v : p.values) values.append(number(v)).push_back(',');
    char hex[20];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(values)));
    return "{ keys = " + keys + "], n = " + std::to_string(p.size()) + ", values_fnv1a = " + quoted(hex) + " }";
  }
  std::string out = "[";
  out.reserve(p.values.size() * 24 + 16);
  std::vector<std::string> keys;
  for (const auto& key : p.keys) keys.push_back(quoted(key) + " = ");
  for (std::size_t i = 0; i < p.size(); ++i) {
    out += i ? ",\n  { " : "\n  { ";
    for (std::size_t j = 0; j < k; ++j) {
      if (j) out += ", ";
      out += keys[j];
      out += parameter_text(p.keys[j], p.values[i * k + j]);
    }
    out += " }";
  }
  return out + "\n]";
}

OptText value_text(const SweepSpec& s, rule::Zip, TextMode) {
  if (s.zip.empty()) return std::nullopt;
  return axis_list(s.zip);
}

OptText value_text(const std::vector<OptimizeVariable>& v, rule::BoundedKeys, TextMode) {
  if (v.empty()) return std::nullopt;
  return bounded_list(v);
}
OptText value_text(const std::vector<BoundedParameter>& v, rule::BoundedKeys, TextMode) {
  if (v.empty()) return std::nullopt;
  std::string s = "[";  // with their distributions (job/study_rules.hpp)
  for (std::size_t i = 0; i < v.size(); ++i)
    s += std::string(i ? ", " : " ") + "{ key = " + quoted(v[i].key) + ", " + distribution_fields(v[i]) + " }";
  return s + " ]";
}

OptText value_text(const OptimizeSpec& o, rule::Starts, TextMode) {
  const auto& starts = o.starts;
  if (starts.empty()) return std::nullopt;
  std::string s = "[";
  for (std::size_t i = 0; i < starts.size(); ++i) s += (i ? ", " : "") + number_array(starts[i]);
  return s + "]";
}

}  // namespace pw
