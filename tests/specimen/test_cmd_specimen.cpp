// `dfmdem specimen SCENARIO.toml --out DIR`: files, summary keys, exit codes
// 0 (done), 2 (bad input, message names file and key), 1 (unreachable n0).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

struct CliRun {
  int code;
  std::string output;
};

CliRun run_cli(const std::string& args) {
  const std::string log = ::testing::TempDir() + "dfmdem_cmd_specimen.log";
  const int rc = std::system((std::string(DFMDEM_CLI) + " " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ss.str()};
}

std::string write_scenario(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

const char* kScenario = R"(
[simulation]
seed = 4
[container]
shape = "cylinder"
diameter = "12 mm"
height = "8 mm"
[[materials]]
name = "hard"
density = 2600
young = "5 GPa"
poisson = 0.1
friction = 0.9
[grading]
[[grading.class]]
kind = "coarse"
d_min = "2 mm"
d_max = "2.5 mm"
fraction = 0.85
[[grading.class]]
kind = "fine"
d_min = "0.5 mm"
fraction = 0.15
[specimen]
porosity = "42 %"
[dem]
dt = "2e-7 s"
)";

TEST(CmdSpecimen, WritesSpecimenAndSummaryWithTheSpecKeys) {
  const std::string dir = ::testing::TempDir() + "dfmdem_cmd_specimen_ok";
  std::filesystem::remove_all(dir);
  const CliRun r = run_cli("specimen " + write_scenario("cmd_ok.toml", kScenario) + " --out " + dir);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("porosity 0.42"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fines share per layer"), std::string::npos) << r.output;
  const std::string j = read(dir + "/summary.json");
  for (const char* key : {"porosity", "porosity_initial", "fines_content", "count_coarse", "count_fine", "seed",
                          "wall_time", "threads", "dfmdem_version", "coordination_number", "overlap_max_rel",
                          "overlap_mean_rel", "unbalanced_force_ratio", "fines_share_layers_bottom_up",
                          "fines_no_contact_share", "mean_stress_mid_Pa", "geostatic_stress_mid_Pa",
                          "stress_profile_z_m", "stress_profile_vertical_Pa", "stress_profile_lateral_Pa",
                          "stress_profile_geostatic_Pa", "consolidated"})
    EXPECT_NE(j.find(std::string("\"") + key + "\":"), std::string::npos) << key << "\n" << j;
  EXPECT_NE(j.find("\"seed\": 4,"), std::string::npos) << j;
  const std::string spec = read(dir + "/specimen.txt");
  EXPECT_NE(spec.find(" fine "), std::string::npos);
  EXPECT_NE(spec.find(" coarse "), std::string::npos);
  // Same seed, same file, bit for bit.
  const std::string dir2 = dir + "_again";
  ASSERT_EQ(run_cli("specimen " + write_scenario("cmd_ok.toml", kScenario) + " --out " + dir2).code, 0);
  EXPECT_EQ(read(dir2 + "/specimen.txt"), spec);
}

TEST(CmdSpecimen, BadInputExitsWithTwoAndNamesTheKey) {
  std::string text = kScenario;
  text.replace(text.find("fraction = 0.15"), 15, "fraction = 0.25");
  const CliRun r = run_cli("specimen " + write_scenario("cmd_bad.toml", text) + " --out " + ::testing::TempDir() + "x");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("cmd_bad.toml"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("grading.class[*].fraction"), std::string::npos) << r.output;
}

// An unreachable porosity is bad input (exit 2, issue 18), with the densest reached.
TEST(CmdSpecimen, UnreachablePorosityIsBadInputAndGivesTheDensest) {
  std::string text = kScenario;
  text.replace(text.find("\"42 %\""), 6, "0.20");
  const std::string dir = ::testing::TempDir() + "dfmdem_cmd_specimen_unreachable";
  const CliRun r = run_cli("specimen " + write_scenario("cmd_dense.toml", text) + " --out " + dir);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("not reachable"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Hint"), std::string::npos) << r.output;
  const std::string j = read(dir + "/summary.json");
  EXPECT_NE(j.find("\"status\": \"unreachable\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"porosity_densest\":"), std::string::npos) << j;
}

}  // namespace
