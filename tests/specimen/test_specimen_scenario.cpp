// Specimen scenario sections: values, and every error message names the file,
// the key and the rule (issue 3).
#include <gtest/gtest.h>

#include <filesystem>

#include "scenario/specimen_scenario.hpp"

namespace dfmdem {
namespace {

const char* kBase = R"(
[container]
shape = "cylinder"
diameter = "25 mm"
height = "50 mm"
[[materials]]
name = "hard"
young = "5 GPa"
poisson = 0.1
friction = 0.9
[grading]
[[grading.class]]
kind = "coarse"
d_min = "4 mm"
d_max = "5 mm"
fraction = 0.75
[[grading.class]]
kind = "fine"
d_min = "0.8 mm"
fraction = 0.25
[specimen]
porosity = 0.4
[plate]
hole = "2.5 mm"
pitch = "3.5 mm"
)";

SpecimenScenario parse(const std::string& text) {
  auto r = ScenarioReader::from_string(text, "case.toml");
  return read_specimen_scenario(r);
}

std::string error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

TEST(SpecimenScenario, ReadsClassesSpecimenAndPlate) {
  const SpecimenScenario sc = parse(kBase);
  ASSERT_EQ(sc.grading.classes.size(), 2u);
  EXPECT_DOUBLE_EQ(sc.grading.classes[0].d_min, 4e-3);
  EXPECT_DOUBLE_EQ(sc.grading.classes[1].d_max, 0.8e-3);  // d_max defaults to d_min
  EXPECT_EQ(sc.grading.classes[1].kind, Kind::Fine);
  EXPECT_DOUBLE_EQ(grading_fines_content(sc.grading), 0.25);
  EXPECT_DOUBLE_EQ(sc.specimen.porosity, 0.4);
  EXPECT_EQ(sc.specimen.method, SpecimenSpec::Method::Grow);
  EXPECT_TRUE(sc.plate.enabled);
  EXPECT_DOUBLE_EQ(sc.plate.hole, 2.5e-3);
  EXPECT_DOUBLE_EQ(sc.plate.pitch, 3.5e-3);
}

TEST(SpecimenScenario, FractionsMustSumToOne) {
  const std::string m = error_of(replaced(kBase, "fraction = 0.25", "fraction = 0.20"));
  EXPECT_NE(m.find("case.toml"), std::string::npos) << m;
  EXPECT_NE(m.find("grading.class[*].fraction"), std::string::npos) << m;
  EXPECT_NE(m.find("sum to 0.95"), std::string::npos) << m;
}

TEST(SpecimenScenario, DminAboveDmaxNamesTheKey) {
  const std::string m = error_of(replaced(kBase, "d_max = \"5 mm\"", "d_max = \"3 mm\""));
  EXPECT_NE(m.find("'grading.class[0].d_min'"), std::string::npos) << m;
  EXPECT_NE(m.find("larger than d_max"), std::string::npos) << m;
}

TEST(SpecimenScenario, FinesMustPassThePlateHoles) {
  const std::string m = error_of(replaced(kBase, "hole = \"2.5 mm\"", "hole = \"0.7 mm\""));
  EXPECT_NE(m.find("'plate.hole'"), std::string::npos) << m;
  EXPECT_NE(m.find("grading.class[1].d_max"), std::string::npos) << m;
  // Without a plate the same fines are fine.
  const std::string no_plate = replaced(replaced(kBase, "[plate]\nhole = \"2.5 mm\"\npitch = \"3.5 mm\"\n", ""), "", "");
  EXPECT_NO_THROW(parse(no_plate));
}

TEST(SpecimenScenario, RangesAndUnknownKeysNameTheKey) {
  std::string m = error_of(replaced(kBase, "porosity = 0.4", "porosity = 0.99"));
  EXPECT_NE(m.find("'specimen.porosity'"), std::string::npos) << m;
  EXPECT_NE(m.find("[0.05, 0.95]"), std::string::npos) << m;
  m = error_of(replaced(kBase, "porosity = 0.4", "porosity = 0.4\nporosity_tolerance = 0.1"));
  EXPECT_NE(m.find("'specimen.porosity_tolerance'"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 0.05]"), std::string::npos) << m;
  m = error_of(replaced(kBase, "porosity = 0.4", "porosity = 0.4\ngrow_order = \"force-biased\"\nforce_biased_step = 0.01"));
  EXPECT_NE(m.find("'specimen.force_biased_step'"), std::string::npos) << m;
  EXPECT_NE(m.find("[1e-08, 0.001]"), std::string::npos) << m;
  m = error_of(replaced(kBase, "porosity = 0.4", "porosity = 0.4\nporosty = 0.3"));
  EXPECT_NE(m.find("'specimen.porosty'"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
  m = error_of(replaced(kBase, "kind = \"fine\"", "kind = \"fine\"\nmaterial = \"granite\""));
  EXPECT_NE(m.find("'grading.class[1].material'"), std::string::npos) << m;
  EXPECT_NE(m.find("granite"), std::string::npos) << m;
  m = error_of(replaced(kBase, "pitch = \"3.5 mm\"", "pitch = \"2 mm\""));
  EXPECT_NE(m.find("'plate.pitch'"), std::string::npos) << m;
  m = error_of(replaced(kBase, "[grading]", "[grading]\ntable = \"g.csv\"\ncut = \"1 mm\""));
  EXPECT_NE(m.find("'grading.table'"), std::string::npos) << m;
  EXPECT_NE(m.find("not both"), std::string::npos) << m;
}

TEST(SpecimenScenario, DensestAndMethods) {
  SpecimenScenario sc = parse(replaced(kBase, "porosity = 0.4", "porosity = \"densest\"\nmethod = \"grow\""));
  EXPECT_TRUE(sc.specimen.densest);
  sc = parse(replaced(kBase, "porosity = 0.4", "porosity = \"40 %\"\nmethod = \"deposit\""));
  EXPECT_DOUBLE_EQ(sc.specimen.porosity, 0.4);
  EXPECT_EQ(sc.specimen.method, SpecimenSpec::Method::Deposit);
}

// Every committed reference scenario of S2-S5 reads without error.
TEST(SpecimenScenario, ReferenceScenarioFilesRead) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(DFMDEM_SOURCE_DIR) + "/scenarios")) {
    const std::string name = f.path().filename().string();
    if (name.rfind("s2-", 0) && name.rfind("s3-", 0) && name.rfind("s4-", 0) && name.rfind("s5-", 0)) continue;
    EXPECT_NO_THROW(read_specimen_scenario(f.path().string())) << name;
    ++n;
  }
  EXPECT_EQ(n, 2 + 15 + 6 + 7 + 3);
}

}  // namespace
}  // namespace dfmdem
