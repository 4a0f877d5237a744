// pipewalker/io/file_attributes.cpp — the attribute lists of io/file_attributes.hpp.
#include "io/file_attributes.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>
#include <mutex>
#include <stdexcept>

#include "core/build_info.hpp"
#include "core/parameters.hpp"
#include "io/fingerprint.hpp"

namespace pw {

std::string join_lines(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? "\n" : "") + items[i];
  return s;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  for (std::size_t p = 0; !text.empty() && p <= text.size();) {
    const std::size_t q = std::min(text.find('\n', p), text.size());
    out.push_back(text.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

void write_attributes(hid_t object, const Attributes& attributes) {
  for (const Attribute& a : attributes)
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, std::string>) h5::set_attr(object, a.name, v);
          else if constexpr (std::is_arithmetic_v<V>) h5::set_attr<V>(object, a.name, v);
          else h5::set_attr_array<typename V::value_type>(object, a.name, v);
        },
        a.value);
}

// ---- history ---------------------------------------------------------------------------------

namespace {
std::mutex g_invocation_mutex;
std::string g_invocation;
}  // namespace

void set_invocation(std::string command) {
  const std::lock_guard lock(g_invocation_mutex);
  g_invocation = std::move(command);
}

std::string invocation() {
  const std::lock_guard lock(g_invocation_mutex);
  return g_invocation.empty() ? "pipewalker" : g_invocation;
}

std::string command_line(int argc, const char* const* argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) {
    const std::string w = argv[i] ? argv[i] : "";
    const bool plain = !w.empty() && w.find_first_of(" \t\n'\"\\$`*?[]{}()<>|&;#~!") == std::string::npos;
    std::string quoted = "'";
    for (char c : w) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += (i ? " " : "") + (plain ? w : quoted + "'");
  }
  return line;
}

// ---- root attributes -------------------------------------------------------------------------

std::string_view paper_reference() {
  return "N. N. Bolotnik, G. V. Kostin, F. L. Chernousko, Modelling and optimization of the motion of a walking "
         "robot in a pipe (Моделирование и оптимизация движения шагающего робота в трубе), 1996, in Russian";
}

std::string source_attribute() { return std::string("pipewalker ") + PIPEWALKER_VERSION; }

namespace {
std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char iso[32];
  std::strftime(iso, sizeof iso, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return iso;
}

std::string default_title(std::string_view kind, const Job& job) {
  std::string what = "pipewalker " + std::string(kind);
  if (job.path.empty() || job.path.front() == '<') return what;
  const auto slash = job.path.find_last_of('/');
  return what + " of " + job.path.substr(slash == std::string::npos ? 0 : slash + 1);
}
}  // namespace

Attributes common_attributes(std::string_view kind, const Job& job, std::string_view instruction_set,
                             const JobFingerprint* fingerprint) {
  const std::string now = utc_now();
  std::string overrides;
  for (std::size_t i = 0; i < job.overrides.size(); ++i) overrides += (i ? "\n" : "") + job.overrides[i];
  const JobFingerprint fp = fingerprint ? *fingerprint : resolved_fingerprint(job);  // what the results were computed from
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fp.hash));
  return {
      {"Conventions", std::string("CF-1.10")},
      {"title", job.title.empty() ? default_title(kind, job) : job.title},  // the file's or --set's (job/job_keys.hpp)
      {"history", now + ": " + invocation()},
      {"source", source_attribute()},
      {"references", std::string(paper_reference())},
      {"pipewalker_version", std::string(PIPEWALKER_VERSION)},
      // Shards of other builds can be told apart; a merge of them lists every build.
      {"instruction_set", std::string(instruction_set.empty() ? build_instruction_set() : instruction_set)},
      {"kind", std::string(kind)},
      {"job_text", job.text},
      {"job_path", job.path},
      {"job_overrides", overrides},
      {"job_fingerprint", std::string(hex)},
      {"job_resolved", fp.text},
      {"format_version", std::int32_t{kFileFormatVersion}},
      {"created_utc", now},
  };
}

// ---- a step ----------------------------------------------------------------------------------

Attributes design_attributes(const Model& model) {
  const Design& d = model.design;
  Attributes out;
  for (const ParameterSpec& p : parameter_table()) {
    std::string key(p.key);
    std::vector<double> elements;
    for (int k = 0;; ++k) {  // a whole-array key ("gait.x2") has rows "gait.x2[k]"
      const ParameterSpec* e = find_parameter(key + "[" + std::to_string(k) + "]");
      if (!e) break;
      elements.push_back(e->get(d));
    }
    if (elements.empty()) out.push_back({"design." + key, p.get(d)});
    else out.push_back({"design." + key, elements});
  }
  // Derived values (model.hpp): h = rho - d (3.1), the link-2 rod defaults, Delta (3.11).
  const double derived[kDerivedCount] = {model.h, model.lift, model.a2, model.b2, model.I2};
  for (std::size_t i = 0; i < kDerivedCount; ++i) out.push_back({"design." + std::string(kDerivedNames[i]), derived[i]});
  out.push_back({"design.solver.kappa", std::string(word(d.solver.kappa))});
  out.push_back({"design.solver.mode", std::string(word(d.solver.mode))});
  out.push_back({"design.gait.lift_rule", std::string(word(d.lift_rule))});
  return out;
}

Attributes step_attributes(const Model& model, const StepTrajectory& step) {
  Attributes out = {{"speed", step.speed}, {"period", step.period}, {"step_length", model.design.s}};
  for (Attribute& a : design_attributes(model)) out.push_back(std::move(a));
  return out;
}

// ---- datasets --------------------------------------------------------------------------------

namespace {
// The flag values as the field's own type (CF: flag_values has the variable's type).
AttributeValue typed_flags(std::string_view type, const std::vector<int>& values) {
  if (type == "std::uint8_t") return std::vector<std::uint8_t>(values.begin(), values.end());
  if (type == "std::int8_t") return std::vector<std::int8_t>(values.begin(), values.end());
  throw std::logic_error("flags of a field of type " + std::string(type));
}
bool nan_means_none(const DesignFieldInfo& f) { return f.domain == FieldDomain::Speed || f.domain == FieldDomain::Phase; }
}  // namespace

Attributes field_attributes(const DesignFieldInfo& f) {
  Attributes out = {{"units", std::string(f.units)}, {"long_name", std::string(f.long_name)}};
  const FlagTable t = f.flags();
  if (!t.values.empty()) {
    out.push_back({"flag_values", typed_flags(f.type, t.values)});
    out.push_back({"flag_meanings", t.meanings_text()});
  }
  if (nan_means_none(f)) out.push_back({"_FillValue", std::nan("")});
  return out;
}

const DesignFieldInfo& design_field(std::string_view name) {
  for (const DesignFieldInfo& f : design_fields())
    if (f.name == name) return f;
  throw std::logic_error("no design field " + std::string(name));
}

Attributes step_array_attributes(const StepArrayInfo& a) {
  Attributes out = {{"units", std::string(a.units)}, {"long_name", std::string(a.long_name)}};
  if (a.name != "t") out.push_back({"coordinates", std::string("t")});
  if (a.name == "supporting") {
    out.push_back({"flag_values", std::vector<std::uint8_t>{0, 1}});
    out.push_back({"flag_meanings", std::string("swing support")});
  }
  return out;
}

Attributes key_attributes(std::string_view key) {
  const ParameterSpec* p = find_parameter(std::string(key));
  return {{"units", std::string(p ? p->unit : "1")}, {"long_name", std::string(p ? p->description : key)}};
}

template <class T>
h5::Handle create_field(hid_t loc, std::string_view name, const std::vector<hsize_t>& dims, bool compress,
                        std::vector<hsize_t> chunk) {
  const DesignFieldInfo& f = design_field(name);
  std::uint64_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::optional<T> fill;
  if constexpr (std::is_floating_point_v<T>)
    if (nan_means_none(f)) fill = std::numeric_limits<T>::quiet_NaN();
  h5::Handle d = h5::create_dataset<T>(loc, std::string(name), dims, std::move(chunk), compress && n >= kCompressFieldsFrom, fill);
  write_attributes(d, field_attributes(f));
  return d;
}

template h5::Handle create_field<double>(hid_t, std::string_view, const std::vector<hsize_t>&, bool,
                                                std::vector<hsize_t>);
template h5::Handle create_field<std::int8_t>(hid_t, std::string_view, const std::vector<hsize_t>&, bool,
                                                std::vector<hsize_t>);
template h5::Handle create_field<std::uint8_t>(hid_t, std::string_view, const std::vector<hsize_t>&, bool,
                                                std::vector<hsize_t>);
template h5::Handle create_field<std::int32_t>(hid_t, std::string_view, const std::vector<hsize_t>&, bool,
                                                std::vector<hsize_t>);

}  // namespace pw
