// The flat JSON writer of summary.json.
#include <gtest/gtest.h>

#include <filesystem>

#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "io/json_writer.hpp"
#include "common/no_temporaries.hpp"

namespace dfmdem {
namespace {

using test::no_temporaries;

TEST(JsonWriter, WritesOrderedKeysAndRoundTripsNumbers) {
  const double x = 0.1 + 0.2;
  const JsonObject o = {{"porosity", x}, {"count", std::int64_t{42}}, {"name", std::string("a \"b\"\n")},
                        {"ok", true}, {"layers", std::vector<double>{0.5, 0.25}},
                        {"bad", std::numeric_limits<double>::infinity()}};
  const std::string j = to_json(o);
  EXPECT_EQ(j.find("\"porosity\""), 4u);
  EXPECT_LT(j.find("\"porosity\""), j.find("\"count\""));
  EXPECT_NE(j.find("\"count\": 42,"), std::string::npos) << j;
  EXPECT_NE(j.find("\"name\": \"a \\\"b\\\"\\n\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"layers\": [0.5, 0.25]"), std::string::npos) << j;
  EXPECT_NE(j.find("\"bad\": null"), std::string::npos) << j;
  const auto p = j.find("\"porosity\": ") + 12;
  EXPECT_EQ(std::strtod(j.c_str() + p, nullptr), x);  // shortest form reads back exactly
}

TEST(JsonWriter, WritesArraysOfRecords) {
  const JsonObject o = {{"profile_errors", std::vector<JsonRecord>{{{"time_s", 1e-7}, {"max_error_rel", 0.25}},
                                                                   {{"time_s", 5e-7}, {"max_error_rel", 0.125}}}},
                        {"none", std::vector<JsonRecord>{}}};
  const std::string j = to_json(o);
  EXPECT_NE(j.find("\"profile_errors\": [{\"time_s\": 1e-07, \"max_error_rel\": 0.25}, "
                   "{\"time_s\": 5e-07, \"max_error_rel\": 0.125}],"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"none\": []"), std::string::npos) << j;
}

TEST(JsonWriter, WritesAtomically) {
  const std::string path = ::testing::TempDir() + "dfmdem_summary.json";
  write_json_atomically(path, {{"a", 1.5}});
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "{\n  \"a\": 1.5\n}\n");
  EXPECT_TRUE(no_temporaries(path));
}

}  // namespace
}  // namespace dfmdem
