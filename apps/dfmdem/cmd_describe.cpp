// `dfmdem describe [SECTION] [--markdown]`: every scenario key, with type,
// unit, default, allowed range and meaning: the key table the section readers
// read through (src/scenario/keys.cpp), so it cannot drift from them.
#include <fmt/format.h>

#include "commands.hpp"
#include "scenario/keys.hpp"

namespace dfmdem::cli {

namespace {

// Consecutive keys of one section (the seepage reader's [fluid] is a group of its own).
struct Group {
  std::string section;
  std::vector<const keys::Key*> keys;
  unsigned readers = 0;
};

std::vector<Group> groups() {
  std::vector<Group> out;
  for (const keys::Key* k : keys::all()) {
    if (out.empty() || out.back().section != k->section) out.push_back({k->section, {}, 0});
    out.back().keys.push_back(k);
    out.back().readers |= k->readers;
  }
  return out;
}

std::string title(const std::string& section) {
  if (section.empty()) return "(top level)";
  if (section.size() > 2 && section.ends_with("[]"))
    return "[[" + section.substr(0, section.size() - 2) + "]]";
  return "[" + section + "]";
}

// The help text, led by the readers where they are fewer than the section's.
std::string meaning(const keys::Key& k, const Group& g) {
  if (k.readers == g.readers) return k.help;
  return "(" + keys::reader_names(k.readers) + " only) " + k.help;
}

int describe(const std::string& only, bool markdown) {
  bool any = false;
  for (const Group& g : groups()) {
    if (!only.empty() && g.section.rfind(only, 0) != 0) continue;
    any = true;
    if (markdown) {
      fmt::print(
          "\n## {}\n\nRead by: {}.\n\n| key | type | unit | default | allowed | meaning |\n"
          "|---|---|---|---|---|---|\n",
          title(g.section), keys::reader_names(g.readers));
      for (const keys::Key* k : g.keys)
        fmt::print("| `{}` | {} | {} | {} | {} | {} |\n", k->name, keys::type_name(k->type),
                   k->unit, k->default_text, k->range_text(), meaning(*k, g));
    } else {
      fmt::print("{}  (read by: {})\n", title(g.section), keys::reader_names(g.readers));
      for (const keys::Key* k : g.keys)
        fmt::print("  {:<26} {:<8} {:<8} default {:<16} {:<28} {}\n", k->name,
                   keys::type_name(k->type), k->unit, k->default_text, k->range_text(),
                   meaning(*k, g));
      fmt::print("\n");
    }
  }
  if (!any) {
    fmt::print(stderr, "dfmdem describe: no section '{}' (run without an argument for the list)\n",
               only);
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void register_describe(CLI::App& app, int* exit_code) {
  auto* sub = app.add_subcommand("describe",
                                 "list the scenario keys: unit, default, allowed range, meaning");
  static std::string section;
  static bool markdown = false;
  sub->add_option("section", section,
                  "only this section (prefix match, e.g. dem, fluid, materials)");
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
