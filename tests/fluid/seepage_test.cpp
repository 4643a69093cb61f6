// S1 scenario files: they parse, and running them reproduces V1's tolerances
// (the CLI `dfmdem run scenarios/s1-seepage-*.toml` does the same plus files).
#include <gtest/gtest.h>

#include <fstream>

#include "scenario/scenario_reader.hpp"
#include "scenario/seepage_scenario.hpp"

using namespace dfmdem;

TEST(FluidSeepage, S1OneDimensionalScenarioWithin1Percent) {
  const SeepageScenario s = read_seepage_scenario(std::string(DFMDEM_SOURCE_DIR) + "/scenarios/s1-seepage-1d.toml");
  EXPECT_FALSE(s.spec.mesh_3d);
  EXPECT_EQ(s.spec.output_times.size(), 3u);
  const fluid::SeepageResult r = fluid::run_seepage(s.spec);
  EXPECT_EQ(r.cells, 100);
  ASSERT_EQ(r.blocks.size(), 3u);
  EXPECT_LE(r.blocks[1].max_error, 0.01);  // 5e-7 s
  EXPECT_LE(r.blocks[2].max_error, 0.01);  // 1e-6 s
  EXPECT_LT(r.worst_balance, 1e-10);
  EXPECT_EQ(r.blocks[2].z.size(), 100u);
}

TEST(FluidSeepage, S1ThreeDimensionalScenarioWithin5Percent) {
  const SeepageScenario s = read_seepage_scenario(std::string(DFMDEM_SOURCE_DIR) + "/scenarios/s1-seepage-3d.toml");
  EXPECT_TRUE(s.spec.mesh_3d);
  const fluid::SeepageResult r = fluid::run_seepage(s.spec);
  ASSERT_EQ(r.blocks.size(), 3u);
  EXPECT_LE(r.blocks[2].max_error, 0.05);
  EXPECT_EQ(r.blocks[2].z.size(), 100u);  // layer means
}

TEST(FluidSeepage, BadScenarioNamesFileAndKey) {
  const std::string path = ::testing::TempDir() + "/bad-seepage.toml";
  {
    std::ofstream f(path);
    f << "[simulation]\nkind = \"seepage\"\n[column]\nporosity = 1.5\n";
  }
  try {
    read_seepage_scenario(path);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad-seepage.toml"), std::string::npos) << m;
    EXPECT_NE(m.find("porosity"), std::string::npos) << m;
  }
  {
    std::ofstream f(path);
    f << "[simulation]\nkind = \"seepage\"\n[column]\nporosty = 0.3\n";
  }
  EXPECT_THROW(read_seepage_scenario(path), ScenarioError);  // unknown key
}
