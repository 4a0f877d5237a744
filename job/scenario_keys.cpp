// pipewalker/job/scenario_keys.cpp — the [scenarios] rules in words and as TOML text; see
// job/scenario_keys.hpp. The text is the sweep's (job/key_text.hpp) for the same forms.
#include "job/scenario_keys.hpp"

namespace pw {

namespace rule {
std::string describe(ScenarioAxes) {
  return "an array of { key, values } or { key, from, to, step } over numeric keys (at most 10^6 scenarios)";
}
std::string describe(ScenarioZip) { return "an array of at least two { key, values } of equal length"; }
std::string describe(ScenarioPoints) {
  return "a CSV file name (next to the job) or an array of { KEY = VALUE, ... } tables with the same keys";
}
}  // namespace rule

OptText value_text(const ScenarioSpec& s, rule::ScenarioAxes, TextMode mode) {
  return value_text(s.set, rule::SweepAxes{}, mode);
}
OptText value_text(const ScenarioSpec& s, rule::ScenarioZip, TextMode mode) { return value_text(s.set, rule::Zip{}, mode); }
OptText value_text(const ScenarioSpec& s, rule::ScenarioPoints, TextMode mode) {
  return value_text(s.set, rule::Points{}, mode);
}

}  // namespace pw
