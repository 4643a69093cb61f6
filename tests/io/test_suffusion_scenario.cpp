// The suffusion scenario sections ([fluid], [flow], [run]) on the embedded
// default: values as read, SI conversions, and the error of each bad input
// naming the file and the key.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/engine.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/suffusion_scenario.hpp"

namespace dfmdem {
namespace {

SuffusionScenario read_with(const std::vector<std::string>& overrides, const std::string& extra = "") {
  const std::string text = apply_overrides(default_scenario_toml(), "default.toml", overrides) + extra;
  ScenarioReader r = ScenarioReader::from_string(text, "default.toml");
  return read_suffusion_scenario(r);
}

void expect_error(const std::vector<std::string>& overrides, const std::string& fragment,
                  const std::string& extra = "") {
  try {
    read_with(overrides, extra);
    ADD_FAILURE() << "no error; expected one containing \"" << fragment << "\"";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
    EXPECT_NE(what.find("default.toml"), std::string::npos) << what;
  }
}

TEST(SuffusionScenario, TheDefaultReadsAsDocumented) {
  const SuffusionScenario s = read_with({});
  EXPECT_EQ(s.fluid.steps_per_update, 200);
  EXPECT_EQ(s.fluid.remesh_every, 1);
  EXPECT_EQ(s.fluid.drag, "resistance");  // the dfmdem model: one momentum exchange
  EXPECT_TRUE(s.fluid.fines_pressure_force);
  EXPECT_EQ(s.fluid.options.flow_law, fluid::FlowLaw::Forchheimer);
  EXPECT_DOUBLE_EQ(s.flow.schedule.gradient, 5.0);
  EXPECT_DOUBLE_EQ(s.flow.start, 2e-3);
  EXPECT_DOUBLE_EQ(s.flow.length, 0.012);  // the container height
  EXPECT_TRUE(s.specimen.plate.enabled);
  EXPECT_TRUE(s.run.layers_top_down);
  EXPECT_DOUBLE_EQ(s.run.run.checkpoint_wall, 60.0);  // at least one checkpoint per minute
  // Number-weighted mean of the fines class 0.26-0.34 mm: its mean 0.30 mm.
  EXPECT_NEAR(s.fluid.options.fines_diameter, 0.30e-3, 1e-12);
}

TEST(SuffusionScenario, FluidStepAndPressureDropConvert) {
  // The fluid step as a time instead of a step count (the DEM step is 5e-8 s).
  std::string text = default_scenario_toml();
  text.replace(text.find("steps_per_update = 200"), 22, "dt = \"2e-5 s\"");
  ScenarioReader r1 = ScenarioReader::from_string(text, "default.toml");
  SuffusionScenario s = read_suffusion_scenario(r1);
  EXPECT_EQ(s.fluid.steps_per_update, 400);
  // dp instead of the gradient: i = dp / (rho_f g L).
  text = default_scenario_toml();
  text.replace(text.find("gradient = 5.0"), 14, "dp = \"1 kPa\"");
  ScenarioReader r = ScenarioReader::from_string(text, "default.toml");
  s = read_suffusion_scenario(r);
  EXPECT_NEAR(s.flow.schedule.gradient, 1e3 / (999.75 * 9.81 * 0.012), 1e-9);
  s = read_with({"flow.schedule=\"steps\"", "flow.step_times=[\"1 ms\", \"2 ms\"]", "flow.step_values=[1.0, 2.0]"});
  EXPECT_DOUBLE_EQ(s.flow.schedule.at(1.5e-3), 1.0);
  EXPECT_DOUBLE_EQ(s.flow.schedule.at(2.5e-3), 2.0);
  s = read_with({"fluid.model=\"thesis\""});
  EXPECT_EQ(s.fluid.options.face_area, fluid::FaceArea::Open);
  EXPECT_EQ(s.fluid.options.force, fluid::ForceModel::Plain);
  s = read_with({"fluid.model=\"thesis\"", "fluid.pressure_force=\"linear\""});  // one option back
  EXPECT_EQ(s.fluid.options.force, fluid::ForceModel::Linear);
}

// Issue 13: in water, `[dem] damping` is a contact dashpot by default (global
// damping on the absolute velocity would add a second drag); "velocity"
// keeps the thesis' global form. The dashpot replaces the global damping.
TEST(SuffusionScenario, CoupledRunsDampAtTheContactsByDefault) {
  EXPECT_TRUE(read_with({}).specimen.dem.damping_on_contacts);
  EXPECT_FALSE(read_with({"dem.damping_form=\"velocity\""}).specimen.dem.damping_on_contacts);
  expect_error({"dem.damping_form=\"viscous\""}, "dem.damping_form");

  DemEngine e;
  e.materials.resize(2);
  e.materials[0].restitution = 1.0;
  e.materials[1].restitution = 0.1;  // damps more than the dashpot: kept
  e.settings.damping_fraction = 0.45;
  EXPECT_DOUBLE_EQ(use_contact_damping(e), 0.45);
  EXPECT_EQ(e.settings.damping_fraction, 0.0);
  const double e045 = std::exp(-std::numbers::pi * 0.45 / std::sqrt(1 - 0.45 * 0.45));  // 0.205
  EXPECT_NEAR(e.materials[0].restitution, e045, 1e-12);
  EXPECT_NEAR(e045, 0.205, 5e-4);
  EXPECT_DOUBLE_EQ(e.materials[1].restitution, 0.1);
}

TEST(SuffusionScenario, BadInputNamesTheKey) {
  expect_error({"plate.pitch=\"1.0\""}, "has no unit");
  expect_error({"dem.dt=\"0 s\""}, "dem.dt");  // 0 is not a time step; "auto" is its own value (issue 18)  // a quoted number without its unit (issue 18): not 1 m
  expect_error({"fluid.dt=\"1e-5 s\""}, "not both");  // the default gives steps_per_update
  {
    std::string text = default_scenario_toml();
    text.replace(text.find("steps_per_update = 200"), 22, "dt = \"7.5e-8 s\"");
    ScenarioReader r = ScenarioReader::from_string(text, "default.toml");
    try {
      read_suffusion_scenario(r);
      ADD_FAILURE() << "dt_f = 1.5 dt accepted";
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("not a whole multiple"), std::string::npos) << e.what();
    }
  }
  expect_error({"fluid.scheme=\"euler\""}, "fluid.scheme");
  expect_error({"fluid.drag=\"stokes\""}, "fluid.drag");
  expect_error({"fluid.viscosity=0"}, "fluid.viscosity");
  expect_error({"flow.dp=\"1 kPa\""}, "not both");                          // with the default's gradient
  expect_error({"flow.schedule=\"steps\"", "flow.step_times=[\"1 ms\"]", "flow.step_values=[1.0, 2.0]"},
               "flow.step_values");
  expect_error({"flow.schedule=\"steps\"", "flow.step_times=[\"2 ms\", \"1 ms\"]", "flow.step_values=[1.0, 2.0]"},
               "flow.step_times");
  expect_error({"flow.schedule=\"ramp\""}, "flow.ramp_to");
  expect_error({"flow.schedule=\"cyclic\""}, "flow.period");
  expect_error({"flow.direction=\"sideways\""}, "flow.direction");
  expect_error({"run.layer_numbering=\"random\""}, "run.layer_numbering");
  expect_error({"run.checkpoint_keep=0"}, "run.checkpoint_keep");
  expect_error({"run.colour=\"red\""}, "run.colour");                       // unknown key
  expect_error({}, "run.region[0].hi", "\n[[run.region]]\nlo = [0, 0, 0.004]\nhi = [0.006, 0.006, 0.002]\n");
  // A region outside the container (it would write NaN columns; issue 18).
  expect_error({}, "lies outside the container", "\n[[run.region]]\nname = \"far\"\nlo = [1, 1, 1]\nhi = [2, 2, 2]\n");
}

}  // namespace
}  // namespace dfmdem
