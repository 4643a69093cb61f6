// `dfmdem describe [SECTION] [--markdown]`: every scenario key the parsers
// know, with type, unit, default, allowed range and meaning. The list is what
// the section readers record while they read the embedded default and the
// reference scenarios, so it cannot drift from the parsers.
#include <filesystem>
#include <map>
#include <regex>

#include <fmt/format.h>

#include "commands.hpp"
#include "sim/dem_run.hpp"
#include "scenario/run_scenario.hpp"
#include "scenario/seepage_scenario.hpp"
#include "scenario/specimen_scenario.hpp"
#include "scenario/suffusion_scenario.hpp"

namespace dfmdem::cli {

namespace {

std::vector<KeyDoc> collect_key_docs() {
  std::vector<KeyDoc> all;
  auto take = [&](ScenarioReader& r) {
    for (auto d : r.documented_keys()) {
      d.section = std::regex_replace(d.section, std::regex(R"(\[\d+\])"), "[]");  // [[materials]] entries
      bool seen = false;
      for (const auto& a : all) seen |= a.section == d.section && a.key == d.key;
      if (!seen) all.push_back(d);
    }
  };
  {
    ScenarioReader r = ScenarioReader::from_string(dem_example_scenario_toml(), "<dem example>");
    read_dem_run(r);
    take(r);
  }
  {
    ScenarioReader r = ScenarioReader::from_string(default_scenario_toml(), "<embedded default>");
    read_suffusion_scenario(r);
    take(r);
  }
  // Keys only read for some values of others: the other schedules and a region.
  for (const std::vector<std::string>& o :
       {std::vector<std::string>{"flow.schedule=\"ramp\"", "flow.ramp_to=2.0", "flow.ramp_duration=\"0.1 s\""},
        std::vector<std::string>{"flow.schedule=\"cyclic\"", "flow.period=\"0.02 s\""},
        std::vector<std::string>{"flow.schedule=\"steps\"", "flow.step_times=[\"0.05 s\"]", "flow.step_values=[2.0]"}}) {
    const std::string text = apply_overrides(default_scenario_toml(), "<embedded default>", o) +
                             "\n[[run.region]]\nname = \"middle\"\nlo = [\"0 mm\", \"0 mm\", \"4 mm\"]\n"
                             "hi = [\"6 mm\", \"6 mm\", \"8 mm\"]\n";
    ScenarioReader r = ScenarioReader::from_string(text, "<embedded default, variants>");
    read_suffusion_scenario(r);
    take(r);
  }
  const std::string dir = std::string(DFMDEM_SOURCE_DIR) + "/scenarios/";
  for (const char* f : {"s1-seepage-1d.toml", "s1-seepage-3d.toml"})
    if (std::filesystem::exists(dir + f)) {
      ScenarioReader r = ScenarioReader::from_file(dir + f);
      read_seepage_scenario(r);
      take(r);
    }
  for (const char* f : {"s2-box-fc05.toml", "s3-n035-i2.0.toml", "s4-C100-FC25-1.toml", "s5-triaxial-100.toml"})
    if (std::filesystem::exists(dir + f)) {
      ScenarioReader r = ScenarioReader::from_file(dir + f);
      try {
        read_suffusion_scenario(r);
      } catch (const std::exception&) {
        // keys read before a failure are still recorded
      }
      take(r);
    }
  return all;
}

int describe(const std::string& only, bool markdown) {
  const auto docs = collect_key_docs();
  std::map<std::string, std::vector<KeyDoc>> by_section;
  std::vector<std::string> order;
  for (const auto& d : docs) {
    const std::string sec = d.section.empty() ? "(top level)" : d.section;
    if (!by_section.count(sec)) order.push_back(sec);
    by_section[sec].push_back(d);
  }
  bool any = false;
  for (const auto& sec : order) {
    if (!only.empty() && sec.rfind(only, 0) != 0) continue;
    any = true;
    if (markdown) {
      fmt::print("\n## [{}]\n\n| key | type | unit | default | allowed | meaning |\n|---|---|---|---|---|---|\n", sec);
      for (const auto& d : by_section[sec])
        fmt::print("| `{}` | {} | {} | {} | {} | {} |\n", d.key, d.type, d.unit, d.default_text, d.range, d.help);
    } else {
      fmt::print("[{}]\n", sec);
      for (const auto& d : by_section[sec])
        fmt::print("  {:<22} {:<8} {:<8} default {:<14} {:<28} {}\n", d.key, d.type, d.unit, d.default_text, d.range,
                   d.help);
      fmt::print("\n");
    }
  }
  if (!any) {
    fmt::print(stderr, "dfmdem describe: no section '{}' (run without an argument for the list)\n", only);
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void register_describe(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("describe", "list the scenario keys: unit, default, allowed range, meaning");
  static std::string section;
  static bool markdown = false;
  sub->add_option("section", section, "only this section (prefix match, e.g. dem, fluid, materials)");
  sub->add_flag("--markdown", markdown, "print Markdown tables (docs/scenario-reference.md)");
  sub->callback([exit_code] {
    try {
      *exit_code = describe(section, markdown);
    } catch (const std::exception& e) {
      fmt::print(stderr, "dfmdem describe: {}\n", e.what());
      *exit_code = kExitRuntime;
    }
  });
}

}  // namespace dfmdem::cli
