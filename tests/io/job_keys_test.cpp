// io/job_keys: the table `pipewalker keys` and pw.keys() print lists every key the job parser
// accepts — the study tables' too ([sweep] sampling/points/zip, [sensitivity]) — and each listed
// default is the parser's default.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "io/job.hpp"
#include "job/keys.hpp"

namespace pw {
namespace {

// The keys the job parser names for an unknown key of [table]: "... expected one of A, B, C)".
std::set<std::string> parser_keys_of(const std::string& table) {
  std::string message;
  try {
    parse_job("[" + table + "]\nno_such_key_here = 1\n", "job.toml");
  } catch (const InputError& e) {
    message = e.what();
  }
  const std::string lead = "expected one of ";
  const auto at = message.find(lead);
  EXPECT_NE(at, std::string::npos) << message;
  std::set<std::string> keys;
  if (at == std::string::npos) return keys;
  std::stringstream list(message.substr(at + lead.size(), message.rfind(')') - at - lead.size()));
  std::string k;
  while (std::getline(list, k, ',')) keys.insert(k.substr(k.find_first_not_of(' ')));
  return keys;
}

std::set<std::string> listed_keys_of(const std::string& table) {
  std::set<std::string> keys;
  for (const auto& k : job_keys())
    if (k.table == table) keys.insert(k.key);
  return keys;
}

TEST(JobKeys, ListEveryKeyOfTheStudyTables) {
  for (const std::string table : {"sweep", "sensitivity", "output", "optimize", "solver"}) {
    SCOPED_TRACE(table);
    const auto parsed = parser_keys_of(table);
    EXPECT_GE(parsed.size(), 3u);
    EXPECT_EQ(listed_keys_of(table), parsed);
  }
  for (const auto& k : job_keys()) {
    EXPECT_FALSE(k.description.empty()) << k.key;
    if (k.table == "sweep" || k.table == "sensitivity") {
      EXPECT_FALSE(k.numeric) << k.key;
    }
  }
  // In job-file order: the other ways of a [sweep] right after sweep.axes.
  const auto keys = job_keys();
  const auto axes = std::find_if(keys.begin(), keys.end(), [](const JobKey& k) { return k.key == "sweep.axes"; });
  ASSERT_NE(axes, keys.end());
  ASSERT_LT(axes + 3, keys.end());
  EXPECT_EQ(axes[1].key, "sweep.sampling");
  EXPECT_EQ(axes[3].key, "sweep.zip");
}

// Every default the table states, given explicitly (--set KEY=DEFAULT), is the same job as
// leaving it out: the same resolved fingerprint.
TEST(JobKeys, ListedDefaultsAreTheParsersDefaults) {
  const std::string base =
      "[sensitivity]\nparameters = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n"
      "[optimize]\nvariables = [ { key = \"robot.l2\", lower = 0.13, upper = 0.25 } ]\n"
      "[uncertainty]\nparameters = [ { key = \"env.mu\", distribution = \"normal\", mean = 1.0, sd = 0.05, truncate = 3 } ]\n"
      "[pareto]\nobjectives = [ { expr = \"V_exact\" }, { expr = \"robot.l2\", sense = \"minimize\" } ]\n"
      "variables = [ { key = \"robot.l2\", lower = 0.13, upper = 0.25 } ]\n";
  const auto fp = job_fingerprint(parse_job(base, "job.toml"));
  int checked = 0, study = 0, uncertainty = 0;
  for (const auto& k : job_keys()) {
    if (k.numeric || k.default_value.empty()) continue;
    SCOPED_TRACE(k.key + " = " + k.default_value);
    EXPECT_EQ(job_fingerprint(parse_job(base, "job.toml", {k.key + "=" + k.default_value})), fp);
    ++checked;
    study += k.table == "sensitivity";
    uncertainty += k.table == "uncertainty";
  }
  EXPECT_GE(checked, 15);
  EXPECT_EQ(study, 8);  // method, n, seed, bootstrap, confidence, levels, scramble, output
  EXPECT_EQ(uncertainty, 8);  // method, n, seed, scramble, output, quantiles, thresholds, confidence
  // The check itself notices a wrong default.
  EXPECT_NE(job_fingerprint(parse_job(base, "job.toml", {"sensitivity.n=1025"})), fp);
  // And the study keys' defaults are the ones the parser starts from.
  const Job dflt = parse_job(base, "job.toml");
  for (const auto& k : job_keys()) {
    if (k.key == "sensitivity.n") {
      EXPECT_EQ(k.default_value, std::to_string(dflt.sensitivity.n));
    }
    if (k.key == "sensitivity.bootstrap") {
      EXPECT_EQ(k.default_value, std::to_string(dflt.sensitivity.bootstrap));
    }
    if (k.key == "sensitivity.levels") {
      EXPECT_EQ(k.default_value, std::to_string(dflt.sensitivity.levels));
    }
    if (k.key == "sensitivity.output") {
      EXPECT_EQ(k.default_value, "\"" + dflt.sensitivity.output + "\"");
    }
  }
}

}  // namespace
}  // namespace pw
