// pipewalker/io/scenario_readers.hpp — io/-internal: the [scenarios] keys read into the job
// (ScenarioSpec, job/scenario_spec.hpp) with the [sweep] table's readers (io/key_readers.hpp), and
// the check, once the whole job is read, that the scenarios fit together and with the study.
#pragma once

#include "io/key_readers.hpp"
#include "job/scenario_keys.hpp"

namespace pw::key_read {

void read(const Context& c, const toml::node& n, ScenarioSpec& field, rule::ScenarioAxes);
void read(const Context& c, const toml::node& n, ScenarioSpec& field, rule::ScenarioZip);
void read(const Context& c, const toml::node& n, ScenarioSpec& field, rule::ScenarioPoints);

}  // namespace pw::key_read

namespace pw {

// The [scenarios] of a job read whole (the file, then every --set): axes with zip, or points
// alone; at most kMaxScenarios; no solver.* key; no key that the study varies (a [sweep] axis,
// zipped key or points column, an [optimize] variable, a [sensitivity] parameter); no --set of a
// scenario key (every scenario sets its own value); solver settings honest in every scenario.
// Throws InputError naming the key and the place it was given.
void check_scenarios(const Job& job);

}  // namespace pw
