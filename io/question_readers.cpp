// pipewalker/io/question_readers.cpp — [define], objectives, constraints, [pareto]; see
// io/question_readers.hpp.
#include "io/question_readers.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameters.hpp"
#include "job/study_output.hpp"
#include "core/user_keys.hpp"
#include "expr/definitions.hpp"
#include "expr/expression.hpp"
#include "io/sweep_fields.hpp"

namespace pw {
namespace {

using namespace toml_read;

// The syntax of an expression checked: its names, or a failure at the node.
std::vector<std::string> expression_names(const key_read::Context& c, const toml::node& n, std::string_view key,
                                          const std::string& text) {
  if (text.find_first_not_of(" \t") == std::string::npos) c.fail(n, key, "expected an expression, got an empty string");
  try {
    return expr::names_in(text);
  } catch (const expr::ExprError& e) {
    c.fail(n, key, std::string("syntax error: ") + e.what());
  }
}

// [define] entries, nested tables flattened: `robot.a1 = "..."` (a dotted TOML key) is "robot.a1".
void flatten(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : in_file_order(t)) {
    std::string key = prefix.empty() ? std::string(k->str()) : prefix + "." + std::string(k->str());
    if (v->is_table()) flatten(*v->as_table(), key, out);
    else out.emplace_back(key, v);
  }
}

// Whether an expression may name `name`: a numeric parameter, a declared define.* key, or (with
// outputs) a per-design output of a sweep (io/sweep_fields.hpp's table, so new outputs count).
bool is_output(std::string_view name) {
  for (const auto& f : design_fields())
    if (f.name == name) return true;
  return false;
}

std::string nearest_name(std::string_view name, const Job& job, bool outputs) {
  std::vector<std::string> names;
  for (const auto& p : parameter_table()) names.emplace_back(p.key);
  names.insert(names.end(), job.define.variables.begin(), job.define.variables.end());
  for (const auto& d : job.define.derived) names.push_back(d.key);
  if (outputs)
    for (const auto& f : design_fields()) names.emplace_back(f.name);
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 3) + 1;
  for (const auto& k : names) {
    // edit distance, small strings
    std::vector<std::size_t> row(k.size() + 1);
    for (std::size_t j = 0; j <= k.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= name.size(); ++i) {
      std::size_t diag = row[0];
      row[0] = i;
      for (std::size_t j = 1; j <= k.size(); ++j) {
        const std::size_t up = row[j];
        row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (name[i - 1] == k[j - 1] ? 0 : 1)});
        diag = up;
      }
    }
    if (row[k.size()] < best_d) best_d = row[k.size()], best = k;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

// Why `name` may not appear in an expression, or "".
std::string unknown_name(std::string_view name, const Job& job, bool outputs) {
  if (is_user_key(name)) {
    if (job.define.declares(name)) return "";
  } else if (find_parameter(name)) {
    return "";
  } else if (outputs && is_output(name)) {
    return "";
  }
  std::string what;
  if (outputs) {
    what = "an output (";
    std::string list;
    for (const auto& f : design_fields()) list += (list.empty() ? "" : ", ") + std::string(f.name);
    what += list + "), ";
  }
  return "unknown name '" + std::string(name) + "'" + nearest_name(name, job, outputs) + " (expected " + what +
         "a numeric key, or a define.* key of [define])";
}

void check_names(const Job& job, const std::string& where, const std::string& text, bool outputs) {
  for (const auto& n : expr::names_in(text))
    if (const std::string why = unknown_name(n, job, outputs); !why.empty())
      throw InputError(where + ": \"" + text + "\": " + why);
}

// The definitions in dependency order (each after every definition of a key it uses), file order
// otherwise; a cycle is refused, naming it.
std::vector<Definition> in_dependency_order(const std::vector<Definition>& defs) {
  const std::size_t n = defs.size();
  std::vector<std::vector<std::size_t>> needs(n);  // needs[i]: definitions i uses
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (const auto& u : defs[i].uses)
        if (keys_overlap(u, defs[j].key)) {
          needs[i].push_back(j);
          break;
        }
  std::vector<bool> placed(n, false);
  std::vector<Definition> out;
  while (out.size() < n) {
    bool progress = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (placed[i]) continue;
      if (std::all_of(needs[i].begin(), needs[i].end(), [&](std::size_t j) { return placed[j]; })) {
        placed[i] = true;
        out.push_back(defs[i]);
        progress = true;
        break;
      }
    }
    if (progress) continue;
    // A cycle: follow unplaced dependencies from the first unplaced definition until one repeats.
    std::size_t at = 0;
    while (placed[at]) ++at;
    std::vector<std::size_t> path;
    while (std::find(path.begin(), path.end(), at) == path.end()) {
      path.push_back(at);
      for (std::size_t j : needs[at])
        if (!placed[j]) {
          at = j;
          break;
        }
    }
    const auto start = std::find(path.begin(), path.end(), at);
    std::string cycle;
    for (auto it = start; it != path.end(); ++it) cycle += defs[*it].key + " -> ";
    cycle += defs[at].key;
    throw InputError(defs[at].where + ": [define] has a cycle: " + cycle + " (a key cannot follow from itself)");
  }
  return out;
}

}  // namespace

namespace key_read {

void read(const Context& c, const toml::node& n, DefineSpec& d, rule::Define) {
  const auto& t = table(c.fail, n, c.key, "a table { NAME = number, KEY = \"expression\", ... }");
  std::vector<std::pair<std::string, const toml::node*>> entries;
  flatten(t, "", entries);
  for (const auto& [name, v] : entries) {
    const bool dotted = name.find('.') != std::string::npos;
    const std::string key = dotted ? name : std::string(kUserKeyPrefix) + name;
    const std::string label = dotted ? name : "define." + name;
    if (v->is_string()) {
      const std::string text = string(c.fail, *v, label);
      if (dotted && !is_user_key(key) && !find_parameter(key))
        c.fail(*v, label, "'" + name + "' is not a numeric key " + nearest_parameter(name) +
                              " (a [define] entry derives a numeric key, KEY = \"expression\", or defines NAME)");
      if (key == "gait.lift")
        c.fail(*v, label, "gait.lift cannot be derived (give a number, \"min\" or \"max\")");
      if (is_user_key(key) || !dotted) {
        std::string why;
        if (!register_user_key(key, &why)) c.fail(*v, label, why);
      }
      Definition def;
      def.key = key;
      def.expression = text;
      def.uses = expression_names(c, *v, label, text);
      def.where = c.where(v->source(), key);
      const bool from_set = def.where.starts_with("--set");  // --set define={...} after the file: replaces
      for (auto it = d.derived.begin(); it != d.derived.end(); ++it)
        if (keys_overlap(it->key, key)) {
          if (!from_set) c.fail(*v, label, "'" + key + "' is derived twice (also " + it->where + ")");
          d.derived.erase(it);
          break;
        }
      for (std::size_t i = 0; from_set && i < d.variables.size(); ++i)
        if (d.variables[i] == key) {
          d.variables.erase(d.variables.begin() + std::ptrdiff_t(i));
          d.values.erase(d.values.begin() + std::ptrdiff_t(i));
          d.variable_where.erase(d.variable_where.begin() + std::ptrdiff_t(i));
          break;
        }
      d.derived.push_back(std::move(def));
      continue;
    }
    if (!v->is_number()) c.fail(*v, label, "expected a number (a variable) or a string (an expression), " + got(*v));
    if (dotted && !is_user_key(key))
      c.fail(*v, label, "a number in [define] makes a variable NAME (the key define.NAME; no dots): set '" + name +
                            "' in its own table, or derive it with a string \"expression\"");
    std::string why;
    if (!register_user_key(key, &why)) c.fail(*v, label, why);
    const auto known = std::find(d.variables.begin(), d.variables.end(), key);
    if (known != d.variables.end()) {  // --set define={...}: a new value
      d.values[std::size_t(known - d.variables.begin())] = number(c.fail, *v, label);
      continue;
    }
    std::erase_if(d.derived, [&](const Definition& def) { return def.key == key; });  // --set: no longer derived
    d.variables.push_back(key);
    d.values.push_back(number(c.fail, *v, label));
    d.variable_where.push_back(c.where(v->source(), key));
  }
}

void read(const Context& c, const toml::node& n, GoalObjective& o, rule::Expr) {
  o.expr = string(c.fail, n, c.key);
  (void)expression_names(c, n, c.key, o.expr);
  o.where = c.where(n.source(), c.key);
}

void read(const Context& c, const toml::node& n, std::vector<GoalConstraint>& out, rule::Constraints) {
  const auto& arr = array(c.fail, n, c.key, "an array of { expr = ..., min = ..., max = ... }");
  out.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string ck = c.key + "[" + std::to_string(i) + "]";
    const auto& t = table(c.fail, arr[i], ck, "{ expr = ..., min = ..., max = ... }");
    fields(c.fail, t, ck, {"expr", "min", "max"});
    if (!t.contains("expr")) c.fail(arr[i], ck, "missing field 'expr' (an output or an expression)");
    if (!t.contains("min") && !t.contains("max")) c.fail(arr[i], ck, "expected 'min', 'max' or both");
    GoalConstraint g;
    g.expr = string(c.fail, *t.get("expr"), ck + ".expr");
    (void)expression_names(c, *t.get("expr"), ck + ".expr", g.expr);
    if (t.contains("min")) g.min = number(c.fail, *t.get("min"), ck + ".min");
    if (t.contains("max")) g.max = number(c.fail, *t.get("max"), ck + ".max");
    if (!std::isnan(g.min) && !std::isnan(g.max) && !(g.min <= g.max))
      c.fail(arr[i], ck, "expected min <= max, got min = " + number_text(g.min) + ", max = " + number_text(g.max));
    g.where = c.where(arr[i].source(), ck);
    out.push_back(std::move(g));
  }
}

void read(const Context& c, const toml::node& n, ParetoSpec& p, rule::Objectives) {
  const auto& arr = array(c.fail, n, c.key, "an array of { expr = ..., sense = \"maximize\" | \"minimize\" }");
  if (arr.size() < 2 || arr.size() > 3)
    c.fail(n, c.key, "expected 2 or 3 objectives, got " + std::to_string(arr.size()) +
                         (arr.size() == 1 ? " (one objective: use pipewalker optimize)" : ""));
  p.objectives.clear();
  p.objectives_where = c.where(n.source(), c.key);
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string ok = c.key + "[" + std::to_string(i) + "]";
    const auto& t = table(c.fail, arr[i], ok, "{ expr = ..., sense = \"maximize\" | \"minimize\" }");
    fields(c.fail, t, ok, {"expr", "sense"});
    if (!t.contains("expr")) c.fail(arr[i], ok, "missing field 'expr' (an output or an expression)");
    GoalObjective o;
    o.expr = string(c.fail, *t.get("expr"), ok + ".expr");
    (void)expression_names(c, *t.get("expr"), ok + ".expr", o.expr);
    if (t.contains("sense")) o.sense = word<Sense>(c.fail, *t.get("sense"), ok + ".sense", words<Sense>());
    o.where = c.where(arr[i].source(), ok);
    for (const auto& other : p.objectives)
      if (other.expr == o.expr) c.fail(arr[i], ok, "objective '" + o.expr + "' is given twice");
    p.objectives.push_back(std::move(o));
  }
}

void read(const Context& c, const toml::node& n, ParetoSpec& p, rule::Reals) {
  const auto& arr = array(c.fail, n, c.key, "an array of numbers, one per objective");
  p.reference.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) p.reference.push_back(number(c.fail, arr[i], c.key + "[" + std::to_string(i) + "]"));
  p.reference_where = c.where(n.source(), c.key);
}

}  // namespace key_read

void add_definition(Job& job, const std::string& key, const std::string& expression, const std::string& where) {
  if (key == "gait.lift") throw InputError(where + ": gait.lift cannot be derived (give a number, \"min\" or \"max\")");
  // A string at a numeric key's own place: an expression if it is one, else the number it is not.
  const std::string as_text = "expected a number, got a string " + toml_read::quoted(expression) + " (a string is an expression ";
  std::vector<std::string> uses;
  try {
    uses = expr::names_in(expression);
  } catch (const expr::ExprError& e) {
    throw InputError(where + ": " + as_text + "of other keys: syntax error: " + e.what() + ")");
  }
  for (const auto& u : uses)
    if (const std::string why = unknown_name(u, job, false); !why.empty())
      throw InputError(where + ": " + as_text + "of other keys: " + why + ")");
  auto& d = job.define;
  const bool from_set = where.starts_with("--set");
  for (auto it = d.derived.begin(); it != d.derived.end(); ++it)
    if (keys_overlap(it->key, key)) {
      if (!from_set) throw InputError(where + ": '" + key + "' is derived twice (also " + it->where + ")");
      d.derived.erase(it);  // --set replaces the file's definition
      break;
    }
  for (std::size_t i = 0; i < d.variables.size(); ++i)
    if (d.variables[i] == key) {
      if (!from_set) throw InputError(where + ": '" + key + "' is a variable of [define] (" + d.variable_where[i] + ")");
      d.variables.erase(d.variables.begin() + std::ptrdiff_t(i));
      d.values.erase(d.values.begin() + std::ptrdiff_t(i));
      d.variable_where.erase(d.variable_where.begin() + std::ptrdiff_t(i));
      break;
    }
  d.derived.push_back({key, expression, std::move(uses), where});
}

void set_user_variable(Job& job, const std::string& key, double value, const std::string& where) {
  auto& d = job.define;
  for (std::size_t i = 0; i < d.variables.size(); ++i)
    if (d.variables[i] == key) {
      d.values[i] = value;
      return;
    }
  refuse_value_of_derived(job, key, where);
  throw InputError(where + ": unknown key '" + key + "' (a define.* key is declared in [define]: NAME = number" +
                   nearest_name(key, job, false) + ")");
}

void refuse_value_of_derived(const Job& job, const std::string& key, const std::string& where) {
  if (const Definition* def = job.define.definition_of(key))
    throw InputError(where + ": '" + key + "' is derived by [define] (" + def->where + ": \"" + def->expression +
                     "\"); a key is either derived or given a value, not both");
}

void finish_questions(Job& job) {
  DefineSpec& d = job.define;
  // The variables' values into the design's slots, then the derived keys in order.
  for (std::size_t i = 0; i < d.variables.size(); ++i) find_parameter(d.variables[i])->set(job.design, d.values[i]);
  for (const auto& def : d.derived) {
    if (is_user_key(def.key) && !find_parameter(def.key)) {
      std::string why;
      if (!register_user_key(def.key, &why)) throw InputError(def.where + ": " + why);
    }
    for (const auto& u : def.uses)
      if (const std::string why = unknown_name(u, job, false); !why.empty())
        throw InputError(def.where + ": \"" + def.expression + "\": " + why);
  }
  d.derived = in_dependency_order(d.derived);

  // Every key the job varies: declared if a define.* key, and not derived.
  std::vector<std::pair<std::string, std::string>> varied;  // (key, where)
  for (const auto& a : job.sweep.axes) varied.emplace_back(a.key, job.path + ": sweep.axes");
  for (const auto& a : job.sweep.zip) varied.emplace_back(a.key, job.sweep.zip_where);
  for (const auto& b : job.sweep.bounded) varied.emplace_back(b.key, job.sweep.bounded_where);
  if (job.sweep.points)
    for (const auto& k : job.sweep.points->keys) varied.emplace_back(k, job.sweep.points_where);
  if (job.optimize.present)
    for (const auto& v : job.optimize.variables) varied.emplace_back(v.key, job.path + ": optimize.variables");
  if (job.sensitivity.present)
    for (const auto& v : job.sensitivity.parameters) varied.emplace_back(v.key, job.path + ": sensitivity.parameters");
  if (job.pareto.present)
    for (const auto& v : job.pareto.variables) varied.emplace_back(v.key, job.path + ": pareto.variables");
  if (job.uncertainty.present)
    for (const auto& v : job.uncertainty.parameters) varied.emplace_back(v.key, job.path + ": uncertainty.parameters");
  for (const auto& [key, where] : varied) {
    if (is_user_key(key) && !d.declares(key))
      throw InputError(where + ": unknown key '" + key + "' (declare it in [define]: " +
                       key.substr(kUserKeyPrefix.size()) + " = ...)" + nearest_name(key, job, false));
    if (const Definition* def = d.definition_of(key))
      throw InputError(def->where + ": '" + def->key + "' is derived by [define] and also varied (" + where + ": " + key +
                       "); a key is either derived or varied, not both");
  }

  // Objectives, constraints and a study's output expression name outputs and keys.
  if (job.sensitivity.present && !is_study_output(job.sensitivity.output))
    check_names(job, job.path + ": sensitivity.output", job.sensitivity.output, true);
  if (job.uncertainty.present && !is_study_output(job.uncertainty.output))
    check_names(job, job.path + ": uncertainty.output", job.uncertainty.output, true);
  if (job.optimize.present) {
    const auto& o = job.optimize.objective;
    check_names(job, o.where.empty() ? job.path + ": optimize.objective" : o.where, o.expr, true);
    for (const auto& c : job.optimize.constraints) check_names(job, c.where, c.expr, true);
  }
  if (job.pareto.present) {
    const ParetoSpec& p = job.pareto;
    if (p.objectives.empty())
      throw InputError(job.path + ": [pareto]: expected 'objectives' = [ { expr = ..., sense = ... }, ... ] (2 or 3)");
    if (p.variables.empty())
      throw InputError(job.path + ": [pareto]: expected a non-empty 'variables' array of { key = ..., lower = ..., upper = ... }");
    for (const auto& o : p.objectives) check_names(job, o.where, o.expr, true);
    for (const auto& c : p.constraints) check_names(job, c.where, c.expr, true);
    if (p.method == ParetoMethod::Nsga2 && p.population % 4 != 0)
      throw InputError(job.path + ": pareto.population: nsga2 needs a multiple of 4, got " + std::to_string(p.population));
    if (!p.reference.empty() && p.reference.size() != p.objectives.size())
      throw InputError(p.reference_where + ": expected " + std::to_string(p.objectives.size()) +
                       " values (one per objective), got " + std::to_string(p.reference.size()));
  }

  apply_definitions_or_throw(d, job.design);
}

}  // namespace pw
