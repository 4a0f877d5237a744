// pipewalker/io/question_readers.hpp — io/-internal: the question tables' readers ([define],
// [optimize] objective and constraints, [pareto]; job/question_keys.hpp) and the checks that
// need the whole job (io/job_parse.cpp calls finish_questions last).
#pragma once

#include <string>

#include <toml++/toml.h>

#include "io/key_readers.hpp"
#include "job/question_keys.hpp"

namespace pw::key_read {

void read(const Context& c, const toml::node& n, DefineSpec& field, rule::Define);
void read(const Context& c, const toml::node& n, GoalObjective& field, rule::Expr);
void read(const Context& c, const toml::node& n, std::vector<GoalConstraint>& field, rule::Constraints);
void read(const Context& c, const toml::node& n, ParetoSpec& field, rule::Objectives);
void read(const Context& c, const toml::node& n, ParetoSpec& field, rule::Reals);

}  // namespace pw::key_read

namespace pw {

// A string at a numeric key's own place ([drives.hip] current_torque = "43 * define.motor"): the
// key derived from the expression. `where` names the place.
void add_definition(Job& job, const std::string& key, const std::string& expression, const std::string& where);

// A number for a define.NAME key (the file's [define] or --set); refuses an undeclared one.
void set_user_variable(Job& job, const std::string& key, double value, const std::string& where);

// Refuses a number for a key [define] derives (in the file or with --set), naming both places.
void refuse_value_of_derived(const Job& job, const std::string& key, const std::string& where);

// The checks needing the whole job, then [define] evaluated on the job's design: definitions put
// in dependency order (cycles, unknown names and undeclared define.* keys refused), no derived key
// varied (sweep axes, zip, sampled axes, points, optimize variables, sensitivity parameters,
// pareto variables) or set by --set, every define.* key the job names declared, objectives and
// constraints naming only outputs and keys, [pareto] complete. Throws InputError.
void finish_questions(Job& job);

}  // namespace pw
