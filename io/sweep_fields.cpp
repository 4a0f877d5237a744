// pipewalker/io/sweep_fields.cpp — the field tables of io/sweep_fields.hpp as data.
#include "io/sweep_fields.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "core/drive_limits.hpp"
#include "core/parameters.hpp"
#include "core/speed_limit.hpp"

namespace pw {

bool FlagTable::contains(int v) const { return std::find(values.begin(), values.end(), v) != values.end(); }

std::string FlagTable::meanings_text() const {
  std::string s;
  for (std::size_t i = 0; i < meanings.size(); ++i) s += (i ? " " : "") + meanings[i];
  return s;
}

namespace {
// Every value of an enum numbered 0, 1, 2, ... with its word (core/words.hpp): a value added to
// the enum and its words appears here without an edit.
template <class E>
FlagTable enumerate() {
  FlagTable t;
  for (std::size_t k = 0; k < words<E>().size(); ++k) {
    t.values.push_back(static_cast<int>(k));
    t.meanings.emplace_back(words<E>()[k]);
  }
  return t;
}
}  // namespace

FlagTable no_flags() { return {}; }
FlagTable feasible_flags() { return {{0, 1}, {"infeasible", "feasible"}}; }
FlagTable status_flags() { return enumerate<SpeedStatus>(); }
FlagTable leg_flags() {
  FlagTable t{{0}, {"none"}};
  for (int i = 1; i <= kLegs; ++i) {
    t.values.push_back(i);
    t.meanings.push_back("leg_" + std::to_string(i));
  }
  return t;
}
FlagTable joint_flags() {
  FlagTable t{{-1}, {"none"}};
  for (int j = 0; j < 2; ++j) {
    t.values.push_back(j);
    t.meanings.emplace_back(kJointLabels[j]);
  }
  return t;
}
FlagTable condition_flags() { return enumerate<LimitCondition>(); }

std::span<const DesignFieldInfo> design_fields() {
  static const DesignFieldInfo table[] = {
#define PW_X(name, type, units, long_name, flags, domain) {#name, #type, units, long_name, flags, domain},
      PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  };
  return table;
}

std::span<const StepArrayInfo> step_arrays() {
  static const StepArrayInfo table[] = {
#define PW_X(name, type, dims, units, long_name) {#name, #type, dims, units, long_name},
      PW_STEP_ARRAYS(PW_X)
#undef PW_X
  };
  return table;
}

bool is_step_array(std::string_view name) {
  for (const StepArrayInfo& a : step_arrays())
    if (a.name == name) return true;
  return false;
}

std::vector<std::string> split_words(std::string_view s) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p < s.size()) {
    while (p < s.size() && s[p] == ' ') ++p;
    std::size_t q = p;
    while (q < s.size() && s[q] != ' ') ++q;
    if (q > p) out.emplace_back(s.substr(p, q - p));
    p = q;
  }
  return out;
}

std::vector<std::uint64_t> step_array_shape(const StepArrayInfo& a, int n_samples) {
  std::vector<std::uint64_t> shape;
  for (const auto& d : split_words(a.dims)) {
    if (d == "sample") shape.push_back(std::uint64_t(n_samples));
    else if (d == "leg") shape.push_back(kLegs);
    else if (d == "joint") shape.push_back(std::size(kJointLabels));
    else if (d == "axis") shape.push_back(std::size(kAxisLabels));
    else if (d == "component") shape.push_back(std::size(kComponentLabels));
    else throw std::logic_error("unknown step dimension " + d);
  }
  return shape;
}

std::size_t parameter_count() { return parameter_table().size(); }

void SweepColumns::resize(std::size_t n) {
#define PW_X(name, ...) name.resize(n);
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  V_exact_scenario.resize(n * scenarios);
}

namespace {
template <class T>
std::optional<std::string> check_field(const char* name, const std::vector<T>& v, FlagTable (*flags)(),
                                       FieldDomain domain, double v_max, std::uint64_t row0, std::size_t scenarios) {
  auto bad = [&](std::size_t i, double x) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s = %.17g at row %llu is outside its domain", name, x,
                  static_cast<unsigned long long>(row0 + i));
    return std::optional<std::string>(buf);
  };
  switch (domain) {
    case FieldDomain::Speed:
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double x = double(v[i]);
        if (!std::isnan(x) && !(x >= 0.0 && x <= v_max)) return bad(i, x);
      }
      break;
    case FieldDomain::Phase:
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double x = double(v[i]);
        if (!std::isnan(x) && !(x >= 0.0 && x <= 1.0)) return bad(i, x);
      }
      break;
    case FieldDomain::Scenario:
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double x = double(v[i]);
        if (!(x >= 0.0 && x < double(std::max<std::size_t>(scenarios, 1)))) return bad(i, x);
      }
      break;
    case FieldDomain::Flags: {
      const FlagTable t = flags();
      bool ok[256] = {};
      for (int c : t.values) ok[(c + 256) % 256] = true;
      for (std::size_t i = 0; i < v.size(); ++i)
        if (!ok[(int(v[i]) + 256) % 256]) return bad(i, double(v[i]));
      break;
    }
  }
  return std::nullopt;
}
}  // namespace

std::optional<std::string> check_columns(const SweepColumns& c, double v_max, std::uint64_t row0) {
  const std::size_t n = c.size();
#define PW_X(name, type, units, long_name, flags, domain)                                              \
  if (c.name.size() != n) return std::string(#name " has ") + std::to_string(c.name.size()) + " rows"; \
  if (auto e = check_field(#name, c.name, flags, domain, v_max, row0, c.scenarios)) return e;
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  for (std::size_t i = 0; i < n; ++i)
    if (std::isnan(c.V[i]) != (c.feasible[i] == 0))
      return "V and feasible disagree at row " + std::to_string(row0 + i);
  // Every scenario's V_exact: in its domain, and the worst scenario's is the design's.
  const std::size_t k = c.scenarios;
  if (c.V_exact_scenario.size() != n * k)
    return std::string(kScenarioFieldName) + " has " + std::to_string(c.V_exact_scenario.size()) + " values, expected " +
           std::to_string(n * k);
  if (k > 0) {
    if (auto e = check_field(kScenarioFieldName.data(), c.V_exact_scenario, no_flags, FieldDomain::Speed, v_max, row0 * k, k))
      return e;
    for (std::size_t i = 0; i < n; ++i) {
      const double worst = c.V_exact_scenario[i * k + std::size_t(c.worst_scenario[i])];
      if (!(worst == c.V_exact[i] || (std::isnan(worst) && std::isnan(c.V_exact[i]))))
        return "V_exact is not the worst scenario's at row " + std::to_string(row0 + i);
    }
  }
  return std::nullopt;
}

void StackedSteps::append(std::uint64_t index, const Model& model, const StepTrajectory& step) {
  if (design.empty()) n_samples = step.n_samples;
  if (step.n_samples != n_samples) throw std::logic_error("steps of different sample counts cannot be stacked");
#define PW_X(name, ...) name.insert(name.end(), step.name.begin(), step.name.end());
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  design.emplace_back();
  speed.emplace_back();
  design_values.resize(design_values.size() + parameter_count());
  derived_values.resize(derived_values.size() + kDerivedCount);
  set_row(count() - 1, index, model, step.speed);
}

void StackedSteps::resize(std::size_t k, int samples) {
  n_samples = samples;
  design.resize(k);
  speed.resize(k);
#define PW_X(name, type, dims, units, long_name)                                                     \
  {                                                                                                 \
    std::size_t per = 1;                                                                            \
    for (auto d : step_array_shape(StepArrayInfo{#name, #type, dims, units, long_name}, samples)) per *= d; \
    name.resize(k * per);                                                                           \
  }
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  design_values.resize(k * parameter_count());
  derived_values.resize(k * kDerivedCount);
}

void StackedSteps::set_row(std::size_t r, std::uint64_t index, const Model& model, double v) {
  design[r] = index;
  speed[r] = v;
  double* values = design_values.data() + r * parameter_count();
  for (const ParameterSpec& p : parameter_table()) *values++ = p.get(model.design);
  const double dv[kDerivedCount] = {model.h, model.lift, model.a2, model.b2, model.I2};
  std::copy(dv, dv + kDerivedCount, derived_values.begin() + std::ptrdiff_t(r * kDerivedCount));
}

StepSpans StackedSteps::row(std::size_t r) {
  StepSpans out;
  out.n_samples = n_samples;
  const std::size_t k = count();
#define PW_X(name, ...) out.name = std::span(name.data() + r * (name.size() / k), name.size() / k);
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  return out;
}

void StackedSteps::append(const StackedSteps& o, std::size_t i) {
  if (design.empty()) n_samples = o.n_samples;
  if (o.n_samples != n_samples) throw std::logic_error("steps of different sample counts cannot be stacked");
  auto copy = [&](auto& to, const auto& from, std::size_t per) {
    to.insert(to.end(), from.begin() + std::ptrdiff_t(i * per), from.begin() + std::ptrdiff_t((i + 1) * per));
  };
  copy(design, o.design, 1);
  copy(speed, o.speed, 1);
#define PW_X(name, ...) copy(name, o.name, o.name.size() / std::max<std::size_t>(o.count(), 1));
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  copy(design_values, o.design_values, parameter_count());
  copy(derived_values, o.derived_values, kDerivedCount);
}

void StackedSteps::clear() {
  design.clear();
  speed.clear();
#define PW_X(name, ...) name.clear();
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  design_values.clear();
  derived_values.clear();
}

void StackedSteps::select(const std::vector<std::size_t>& keep) {
  StackedSteps out;
  out.n_samples = n_samples;
  for (std::size_t i : keep) out.append(*this, i);
  *this = std::move(out);
}

std::optional<std::string> check_step_rows(const StackedSteps& s, std::uint64_t n_designs, double v_max, bool ascending) {
  const std::size_t k = s.count();
  if (s.speed.size() != k || s.design_values.size() != k * parameter_count() ||
      s.derived_values.size() != k * kDerivedCount)
    return std::string("trajectory sizes are inconsistent");
  for (std::size_t i = 0; i < k; ++i) {
    if (s.design[i] >= n_designs) return "trajectory design index " + std::to_string(s.design[i]) + " out of range";
    if (ascending && i > 0 && s.design[i] <= s.design[i - 1]) return std::string("trajectory design indices not ascending");
    if (!(s.speed[i] >= 0.0 && s.speed[i] <= v_max)) return "trajectory speed out of range at step " + std::to_string(i);
  }
  return std::nullopt;
}

std::optional<std::string> check_steps(const StackedSteps& s, std::uint64_t n_designs, double v_max, bool ascending) {
  const std::size_t k = s.count();
  if (auto why = check_step_rows(s, n_designs, v_max, ascending)) return why;
  for (const StepArrayInfo& a : step_arrays()) {
    std::uint64_t per = 1;
    for (auto d : step_array_shape(a, s.n_samples)) per *= d;
    std::size_t have = 0;
#define PW_X(nm, ...) \
  if (a.name == std::string_view(#nm)) have = s.nm.size();
    PW_STEP_ARRAYS(PW_X)
#undef PW_X
    if (have != k * per) return "trajectory array " + std::string(a.name) + " has the wrong size";
  }
  for (auto b : s.supporting)
    if (b > 1) return std::string("trajectory supporting is not 0/1");
  return std::nullopt;
}

const std::vector<std::string>& design_output_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : design_fields()) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

void output_row(const SweepColumns& c, std::size_t i, std::span<double> out) {
  std::size_t k = 0;
  const auto fields = design_fields();
#define PW_X(name, ...)                                                                      \
  {                                                                                          \
    double v = static_cast<double>(c.name[i]);                                              \
    if (fields[k].domain == FieldDomain::Speed && std::isnan(v)) v = 0.0; /* cannot walk */ \
    out[k++] = v;                                                                            \
  }
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
}

}  // namespace pw
