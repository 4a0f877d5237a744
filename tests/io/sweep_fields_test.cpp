// io/HDF5_LAYOUT.md against the field table of io/sweep_fields.hpp: the document's lists of the
// per-design fields and of the step arrays are exactly the table's rows (names, types, units,
// long_name, flags, dimensions). On a mismatch the expected rows are printed, ready to paste.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/hdf5.hpp"
#include "io/sweep_fields.hpp"

namespace pw {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The table rows between "<!-- table:NAME -->" and "<!-- /table -->" (lines starting with '|',
// without the header and separator lines).
std::vector<std::string> doc_rows(const std::string& doc, const std::string& name) {
  const std::string open = "<!-- table:" + name + " -->";
  const auto b = doc.find(open);
  if (b == std::string::npos) return {"<no " + open + ">"};
  const auto e = doc.find("<!-- /table -->", b);
  std::istringstream in(doc.substr(b + open.size(), e - b - open.size()));
  std::vector<std::string> rows;
  std::string line;
  int n = 0;
  while (std::getline(in, line))
    if (!line.empty() && line[0] == '|' && n++ >= 2) rows.push_back(line);
  return rows;
}

std::string h5_type(std::string_view cxx) {
  if (cxx == "double") return "float64";
  if (cxx == "std::uint8_t") return "uint8";
  if (cxx == "std::int8_t") return "int8";
  if (cxx == "std::int32_t") return "int32";
  return std::string(cxx);
}

std::string flags_text(const FlagTable& t) {
  if (t.values.empty()) return "";
  std::string s;
  for (std::size_t i = 0; i < t.values.size(); ++i)
    s += (i ? ", " : "") + std::to_string(t.values[i]) + " " + t.meanings[i];
  return s;
}

std::string dims_text(std::string_view dims) {
  std::string s = "(design";
  for (const auto& d : split_words(dims)) s += ", " + d;
  return s + ")";
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}

TEST(SweepLayout, DocumentListsTheFieldTable) {
  const std::string doc = slurp(PIPEWALKER_SOURCE_DIR "/io/HDF5_LAYOUT.md");
  ASSERT_FALSE(doc.empty());
  std::vector<std::string> want;
  for (const DesignFieldInfo& f : design_fields())
    want.push_back("| `" + std::string(f.name) + "` | " + h5_type(f.type) + " | " + std::string(f.units) + " | " +
                   std::string(f.long_name) + " | " + flags_text(f.flags()) + " |");
  EXPECT_EQ(join(doc_rows(doc, "design_fields")), join(want)) << "expected rows:\n" << join(want);

  std::vector<std::string> steps;
  for (const StepArrayInfo& a : step_arrays())
    steps.push_back("| `" + std::string(a.name) + "` | " + h5_type(a.type) + " | " + dims_text(a.dims) + " | " +
                    std::string(a.units) + " | " + std::string(a.long_name) + " |");
  EXPECT_EQ(join(doc_rows(doc, "step_arrays")), join(steps)) << "expected rows:\n" << join(steps);
}

TEST(SweepLayout, FlagsComeFromTheEnumNames) {
  // Every code of the enums, in order, with core's words: a value added there appears here.
  const FlagTable s = status_flags();
  ASSERT_GE(s.values.size(), 4u);
  for (std::size_t i = 0; i < s.values.size(); ++i) EXPECT_EQ(s.values[i], int(i));
  EXPECT_EQ(s.meanings[0], "feasible");
  EXPECT_EQ(s.meanings[3], "capped");
  const FlagTable c = condition_flags();
  EXPECT_EQ(c.meanings_text().substr(0, 40), "none speed_limit current_limit motor_lin");
  EXPECT_EQ(c.values.back(), int(c.values.size()) - 1);
  EXPECT_EQ(joint_flags().meanings_text(), "none hip knee");
  EXPECT_EQ(leg_flags().values.size(), 9u);
}

TEST(SweepLayout, DomainChecksCatchBadValues) {
  SweepColumns c;
  c.resize(3);
  for (std::size_t i = 0; i < 3; ++i) {
    c.V[i] = 0.05;
    c.V_exact[i] = 0.051;
    c.feasible[i] = 1;
    c.status[i] = 0;
    c.binding_leg[i] = 2;
    c.binding_joint[i] = 0;
    c.binding_condition[i] = 3;
    c.binding_phase[i] = 0.9;
  }
  EXPECT_FALSE(check_columns(c, 10.0).has_value());
  auto bad = [&](auto edit) {
    SweepColumns d = c;
    edit(d);
    return check_columns(d, 10.0).has_value();
  };
  EXPECT_TRUE(bad([](SweepColumns& d) { d.status[1] = 7; }));
  EXPECT_TRUE(bad([](SweepColumns& d) { d.binding_condition[2] = 7; }));
  EXPECT_TRUE(bad([](SweepColumns& d) { d.binding_leg[0] = 9; }));
  EXPECT_TRUE(bad([](SweepColumns& d) { d.V[0] = -0.1; }));
  EXPECT_TRUE(bad([](SweepColumns& d) { d.V[0] = 10.5; }));
  EXPECT_TRUE(bad([](SweepColumns& d) { d.V[0] = std::nan(""); }));  // feasible but no V
  EXPECT_TRUE(bad([](SweepColumns& d) { d.binding_phase[0] = 1.5; }));
  EXPECT_TRUE(bad([](SweepColumns& d) { d.feasible[0] = 2; }));
  EXPECT_FALSE(bad([](SweepColumns& d) {
    d.V[0] = std::nan("");
    d.feasible[0] = 0;
    d.status[0] = 1;
  }));
}

// HDF5 errors: no diagnostic printed; the error stack walked into the message, with the OS's
// reason when there is one.
TEST(Hdf5Layer, ErrorsCarryTheStackAndTheOsReason) {
  ::testing::internal::CaptureStderr();
  try {
    h5::create_file("/nonexistent-dir-pw/x.h5");
    ADD_FAILURE() << "no error";
  } catch (const h5::H5Error& e) {
    EXPECT_EQ(e.os_reason(), "No such file or directory");
    EXPECT_EQ(std::string(e.what()), "cannot create '/nonexistent-dir-pw/x.h5': No such file or directory");
  }
  const std::string bad = ::testing::TempDir() + "/pw_not_hdf5.txt";
  { std::ofstream(bad) << "not hdf5\n"; }
  try {
    h5::open_file(bad);
    ADD_FAILURE() << "no error";
  } catch (const h5::H5Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("cannot open '" + bad + "' as an HDF5 file (HDF5: ", 0), 0u) << m;
    EXPECT_NE(m.find("signature"), std::string::npos) << m;  // the innermost cause
  }
  EXPECT_FALSE(h5::try_open_file(bad).has_value());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.find("HDF5-DIAG"), std::string::npos) << err;
  EXPECT_TRUE(err.empty()) << err;
}

}  // namespace
}  // namespace pw
