// ScenarioReader: unit strings, ranges, unknown keys, messages naming file and key.
#include <gtest/gtest.h>

#include "scenario/scenario_reader.hpp"

namespace dfmdem {
namespace {

TEST(Quantity, ConvertsUnitsToSI) {
  EXPECT_DOUBLE_EQ(parse_quantity("1.6 mm", "m"), 1.6e-3);
  EXPECT_DOUBLE_EQ(parse_quantity("100 kPa", "Pa"), 1e5);
  EXPECT_DOUBLE_EQ(parse_quantity("2e-7 s", "s"), 2e-7);
  EXPECT_DOUBLE_EQ(parse_quantity("15 %", "-"), 0.15);
  EXPECT_DOUBLE_EQ(parse_quantity("2.65 g/cm^3", "kg/m^3"), 2650);
  EXPECT_DOUBLE_EQ(parse_quantity("0.5", "m"), 0.5);
  EXPECT_THROW(parse_quantity("1.6 kPa", "m"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("1.6 furlong", "m"), std::invalid_argument);
  EXPECT_THROW(parse_quantity("mm", "m"), std::invalid_argument);
}

TEST(ScenarioReader, ReadsTypedValues) {
  auto r = ScenarioReader::from_string(R"(
    [dem]
    dt = "2e-7 s"
    threads = 2
    scheme = "implicit"
    sizes = [1, "2 mm"]
  )",
                                       "case.toml");
  Section root = r.root();
  Section dem = root.sub("dem");
  EXPECT_DOUBLE_EQ(dem.number("dt", 0, "s", 0, 1), 2e-7);
  EXPECT_EQ(dem.integer("threads", 1, 1, 64), 2);
  EXPECT_EQ(dem.choice("scheme", "implicit", {"implicit", "explicit"}), "implicit");
  EXPECT_EQ(dem.numbers("sizes", "m"), (std::vector<double>{1, 2e-3}));
  EXPECT_DOUBLE_EQ(dem.number("skin", 6.5e-5, "m", 0, 1), 6.5e-5);  // default
  EXPECT_NO_THROW(dem.finish());
  EXPECT_NO_THROW(root.finish());
  EXPECT_GE(r.documented_keys().size(), 5u);
}

std::string error_of(const std::string& text, const std::function<void(Section&)>& read) {
  auto r = ScenarioReader::from_string(text, "bad.toml");
  Section root = r.root();
  try {
    read(root);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioReader, ErrorsNameFileKeyAndRange) {
  std::string m = error_of("[fluid]\nporosity = 1.5\n",
                           [](Section& s) { s.sub("fluid").number("porosity", 0.3, "-", 0, 1); });
  EXPECT_NE(m.find("bad.toml: key 'fluid.porosity': value 1.5 is outside the allowed range [0, 1]"),
            std::string::npos)
      << m;
  m = error_of("[fluid]\nviscosity = \"1 kPa\"\n",
               [](Section& s) { s.sub("fluid").number("viscosity", 1e-3, "Pa s", 0); });
  EXPECT_NE(m.find("key 'fluid.viscosity'"), std::string::npos) << m;
  EXPECT_NE(m.find("not a unit of Pa s"), std::string::npos) << m;
  m = error_of("[fluid]\nviscositty = 1e-3\n", [](Section& s) {
    Section f = s.sub("fluid");
    f.number("viscosity", 1e-3, "Pa s", 0);
    f.finish();
  });
  EXPECT_NE(m.find("key 'fluid.viscositty': unknown key"), std::string::npos) << m;
  m = error_of("scheme = \"rk4\"\n", [](Section& s) {
    s.choice("scheme", "implicit", {"implicit", "explicit"});
  });
  EXPECT_NE(m.find("must be one of \"implicit\", \"explicit\""), std::string::npos) << m;
  m = error_of("n = 1.5\n", [](Section& s) { s.integer("n", 1, 1, 10); });
  EXPECT_NE(m.find("expected an integer in [1, 10]"), std::string::npos) << m;
  m = error_of("", [](Section& s) { s.number_required("height", "m", 0); });
  EXPECT_NE(m.find("key 'height': missing"), std::string::npos) << m;
  try {
    ScenarioReader::from_string("a = [1,\n", "broken.toml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.toml:"), std::string::npos);
  }
}

}  // namespace
}  // namespace dfmdem
