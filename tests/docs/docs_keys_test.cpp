// docs/MODEL.md's table of symbols, job keys and code names follows the parameter table:
// every job key is documented, every documented key exists, every default the table states is
// the code's default, and every word it lists for a string key is accepted by the job reader.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/model.hpp"
#include "core/parameters.hpp"
#include "io/job.hpp"

namespace pw {
namespace {

// Keys whose values are words, read by io/ rather than through the parameter table.
const std::set<std::string> kWordKeys = {"solver.kappa", "solver.mode"};

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The job-key column (third) of every row of the table under "## Symbols, job keys and code names".
std::vector<std::string> key_cells() {
  const std::string text = read_file(std::string(PIPEWALKER_SOURCE_DIR) + "/docs/MODEL.md");
  const std::string heading = "## Symbols, job keys and code names";
  std::vector<std::string> cells;
  const auto at = text.find(heading);
  if (at == std::string::npos) return cells;
  std::istringstream in(text.substr(at + heading.size()));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) break;
    if (line.rfind("|", 0) != 0 || line.rfind("|---", 0) == 0) continue;
    std::vector<std::string> cols;
    std::string col;
    bool code = false;
    for (char c : line.substr(1)) {  // split on | outside code spans
      if (c == '`') code = !code;
      if (c == '|' && !code) {
        cols.push_back(col);
        col.clear();
      } else {
        col += c;
      }
    }
    if (cols.size() >= 3) cells.push_back(cols[2]);
  }
  return cells;
}

// "drives.{hip,knee}.current_torque" -> both keys; no braces -> the key itself.
std::vector<std::string> expand(const std::string& key) {
  const auto open = key.find('{'), close = key.find('}');
  if (open == std::string::npos || close == std::string::npos) return {key};
  std::vector<std::string> out;
  std::stringstream alts(key.substr(open + 1, close - open - 1));
  std::string alt;
  while (std::getline(alts, alt, ','))
    for (const auto& rest : expand(key.substr(close + 1))) out.push_back(key.substr(0, open) + alt + rest);
  return out;
}

bool parse_number(const std::string& s, double& v) {
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  while (end && *end == ' ') ++end;
  return end != s.c_str() && end && *end == '\0';
}

struct Documented {
  std::set<std::string> keys;                       // every documented key, expanded
  std::map<std::string, double> defaults;           // key -> the default the table states
  std::map<std::string, std::vector<std::string>> words;  // key -> the words it lists
};

Documented documented() {
  Documented d;
  const std::regex key_rx(R"(`((?:robot|mass|pipe|gait|env|drives|solver)\.[\w.{},\[\]]+)`(?: \(([^)]*)\))?)");
  const std::regex word_rx(R"rx("(\w+)")rx");
  for (const auto& cell : key_cells()) {
    for (std::sregex_iterator it(cell.begin(), cell.end(), key_rx), end; it != end; ++it) {
      const auto keys = expand((*it)[1]);
      for (const auto& k : keys) d.keys.insert(k);
      if (!(*it)[2].matched) continue;
      const std::string paren = (*it)[2];
      // Numbers, one per expanded key: "(43, 22)".
      std::vector<double> values;
      std::stringstream parts(paren);
      std::string part;
      bool numeric = true;
      while (std::getline(parts, part, ',')) {
        double v;
        if (!parse_number(part, v)) numeric = false;
        values.push_back(v);
      }
      if (numeric && values.size() == keys.size()) {
        for (std::size_t i = 0; i < keys.size(); ++i) d.defaults[keys[i]] = values[i];
        continue;
      }
      for (std::sregex_iterator w(paren.begin(), paren.end(), word_rx), wend; w != wend; ++w)
        for (const auto& k : keys) d.words[k].push_back((*w)[1]);
    }
  }
  return d;
}

TEST(DocsKeys, TheTableExists) {
  const Documented d = documented();
  EXPECT_GE(d.keys.size(), 30u) << "docs/MODEL.md: the symbols table is missing or unreadable";
  EXPECT_GE(d.defaults.size(), 25u);
}

TEST(DocsKeys, EveryJobKeyIsDocumented) {
  const Documented d = documented();
  for (const auto& p : parameter_table()) {
    std::string key(p.key);
    const auto bracket = key.find('[');
    if (bracket != std::string::npos) key = key.substr(0, bracket) + "[k]";  // one row for the family
    EXPECT_TRUE(d.keys.count(key)) << key << " is not in docs/MODEL.md's symbols table";
  }
  for (const auto& k : kWordKeys) EXPECT_TRUE(d.keys.count(k)) << k << " is not in docs/MODEL.md";
}

TEST(DocsKeys, EveryDocumentedKeyExists) {
  for (const auto& k : documented().keys) {
    const bool family = k.size() > 3 && k.compare(k.size() - 3, 3, "[k]") == 0;
    const std::string key = family ? k.substr(0, k.size() - 3) + "[0]" : k;
    EXPECT_TRUE(find_parameter(key) != nullptr || kWordKeys.count(k)) << "docs/MODEL.md names " << k
                                                                      << ", which is not a job key";
  }
}

TEST(DocsKeys, DocumentedDefaultsAreTheCodesDefaults) {
  const Design design;  // the defaults
  const Model model = make_model(design);
  // Keys unset by default (NaN) are derived per design: the table gives the derived value.
  const std::map<std::string, double> derived = {
      {"robot.a2", model.a2}, {"robot.b2", model.b2}, {"mass.I2", model.I2}, {"gait.lift", model.lift}};
  for (const auto& [key, value] : documented().defaults) {
    const ParameterSpec* p = find_parameter(key);
    ASSERT_NE(p, nullptr) << key;
    double code = p->get(design);
    if (std::isnan(code) && derived.count(key)) code = derived.at(key);
    EXPECT_NEAR(code, value, 1e-12 * std::max(1.0, std::abs(value)))
        << "docs/MODEL.md gives " << key << " the default " << value;
  }
}

TEST(DocsKeys, DocumentedWordsAreAccepted) {
  const Documented d = documented();
  EXPECT_TRUE(d.words.count("gait.lift") && d.words.count("solver.kappa") && d.words.count("solver.mode"));
  for (const auto& [key, words] : d.words)
    for (const auto& w : words) {
      const auto dot = key.find('.');
      std::string text = "[";  // (appended piecewise: GCC 12 warns falsely on a chain of +)
      text.append(key, 0, dot).append("]\n").append(key, dot + 1).append(" = \"").append(w).append("\"\n");
      EXPECT_NO_THROW(parse_job(text, "docs-words.toml")) << key << " = \"" << w << "\"";
    }
  // The check itself rejects a word the reader does not know.
  EXPECT_ANY_THROW(parse_job("[solver]\nkappa = \"half\"\n", "docs-words.toml"));
}

}  // namespace
}  // namespace pw
