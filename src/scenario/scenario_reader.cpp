#include "scenario/scenario_reader.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

namespace dfmdem {

struct Section::Shared {
  std::string file;
  toml::table doc;
  std::vector<KeyDoc> docs;
};

namespace {

struct UnitDef {
  const char* si;
  double factor;
};

const std::map<std::string, UnitDef>& unit_table() {
  static const std::map<std::string, UnitDef> t = {
      {"m", {"m", 1}},
      {"mm", {"m", 1e-3}},
      {"cm", {"m", 1e-2}},
      {"um", {"m", 1e-6}},
      {"µm", {"m", 1e-6}},
      {"km", {"m", 1e3}},
      {"Pa", {"Pa", 1}},
      {"kPa", {"Pa", 1e3}},
      {"MPa", {"Pa", 1e6}},
      {"GPa", {"Pa", 1e9}},
      {"s", {"s", 1}},
      {"ms", {"s", 1e-3}},
      {"us", {"s", 1e-6}},
      {"µs", {"s", 1e-6}},
      {"min", {"s", 60}},
      {"h", {"s", 3600}},
      {"kg", {"kg", 1}},
      {"g", {"kg", 1e-3}},
      {"N", {"N", 1}},
      {"kN", {"N", 1e3}},
      {"N/m", {"N/m", 1}},
      {"kN/m", {"N/m", 1e3}},
      {"MN/m", {"N/m", 1e6}},
      {"kg/m^3", {"kg/m^3", 1}},
      {"kg/m3", {"kg/m^3", 1}},
      {"g/cm^3", {"kg/m^3", 1e3}},
      {"g/cm3", {"kg/m^3", 1e3}},
      {"Pa s", {"Pa s", 1}},
      {"Pa.s", {"Pa s", 1}},
      {"mPa s", {"Pa s", 1e-3}},
      {"mPa.s", {"Pa s", 1e-3}},
      {"m/s", {"m/s", 1}},
      {"mm/s", {"m/s", 1e-3}},
      {"m^2", {"m^2", 1}},
      {"m2", {"m^2", 1}},
      {"m/s^2", {"m/s^2", 1}},
      {"1/Pa", {"1/Pa", 1}},
      {"%", {"-", 1e-2}},
      {"-", {"-", 1}},
      {"rad", {"rad", 1}},
      {"deg", {"rad", 3.14159265358979323846 / 180.0}},
  };
  return t;
}

std::string range_text(double lo, double hi, const std::string& unit) {
  const bool l = std::isfinite(lo), h = std::isfinite(hi);
  const std::string u = (unit.empty() || unit == "-") ? "" : " " + unit;
  if (l && h) return fmt::format("[{}, {}]{}", lo, hi, u);
  if (l) return fmt::format(">= {}{}", lo, u);
  if (h) return fmt::format("<= {}{}", hi, u);
  return "any";
}

}  // namespace

double parse_quantity(const std::string& text, const std::string& si_unit) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    throw std::invalid_argument(fmt::format("'{}' does not start with a number", text));
  }
  std::string unit = text.substr(used);
  unit.erase(0, unit.find_first_not_of(" \t"));
  unit.erase(unit.find_last_not_of(" \t") + 1);
  if (unit.empty()) return v;
  const auto& t = unit_table();
  auto it = t.find(unit);
  if (it == t.end())
    throw std::invalid_argument(fmt::format("unknown unit '{}' in '{}'", unit, text));
  if (si_unit != it->second.si)
    throw std::invalid_argument(fmt::format("unit '{}' in '{}' is not a unit of {}", unit, text,
                                            si_unit.empty() ? "-" : si_unit));
  return v * it->second.factor;
}

Section::Section(std::shared_ptr<Shared> sh, const toml::table* t, std::string path)
    : sh_(std::move(sh)),
      t_(t),
      path_(std::move(path)),
      used_(std::make_shared<std::vector<std::string>>()) {}

const std::string& Section::file() const {
  return sh_->file;
}

std::string Section::where(const std::string& key) const {
  return fmt::format("{}: key '{}'", sh_->file, path_.empty() ? key : path_ + "." + key);
}

void Section::note(const std::string& key, const std::string& type, const std::string& unit,
                   const std::string& def, const std::string& range,
                   const std::string& help) const {
  used_->push_back(key);
  for (const auto& d : sh_->docs)
    if (d.section == path_ && d.key == key) return;
  sh_->docs.push_back({path_, key, type, unit, def, range, help});
}

const void* Section::node(const std::string& key) const {
  return t_ ? t_->get(key) : nullptr;
}

bool Section::has(const std::string& key) const {
  return node(key) != nullptr;
}
bool Section::is_text(const std::string& key) const {
  auto* n = static_cast<const toml::node*>(node(key));
  return n && n->is_string();
}

static double node_number(const toml::node* n, const std::string& unit, const std::string& where) {
  if (auto i = n->as_integer()) return static_cast<double>(i->get());
  if (auto f = n->as_floating_point()) return f->get();
  if (auto s = n->as_string()) {
    try {
      return parse_quantity(s->get(), unit);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(fmt::format("{}: {}", where, e.what()));
    }
  }
  throw ScenarioError(fmt::format(
      "{}: expected a number{}", where,
      unit.empty() || unit == "-" ? ""
                                  : " (SI " + unit + ") or a string like \"1.5 " + unit + "\""));
}

static void check_range(double v, double lo, double hi, const std::string& unit,
                        const std::string& where) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw ScenarioError(fmt::format("{}: value {} is outside the allowed range {}", where, v,
                                    range_text(lo, hi, unit)));
}

double Section::number(const std::string& key, double def, const std::string& unit, double min,
                       double max, const std::string& help) {
  note(key, "number", unit, fmt::format("{}", def), range_text(min, max, unit), help);
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return def;
  const double v = node_number(n, unit, where(key));
  check_range(v, min, max, unit, where(key));
  return v;
}

double Section::number_required(const std::string& key, const std::string& unit, double min,
                                double max, const std::string& help) {
  note(key, "number", unit, "(required)", range_text(min, max, unit), help);
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n)
    throw ScenarioError(
        fmt::format("{}: missing (required, {})", where(key), range_text(min, max, unit)));
  const double v = node_number(n, unit, where(key));
  check_range(v, min, max, unit, where(key));
  return v;
}

std::int64_t Section::integer(const std::string& key, std::int64_t def, std::int64_t min,
                              std::int64_t max, const std::string& help) {
  note(key, "integer", "-", fmt::format("{}", def), fmt::format("[{}, {}]", min, max), help);
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return def;
  auto i = n->as_integer();
  if (!i)
    throw ScenarioError(fmt::format("{}: expected an integer in [{}, {}]", where(key), min, max));
  const std::int64_t v = i->get();
  if (v < min || v > max)
    throw ScenarioError(
        fmt::format("{}: value {} is outside the allowed range [{}, {}]", where(key), v, min, max));
  return v;
}

std::string Section::choice(const std::string& key, const std::string& def,
                            const std::vector<std::string>& allowed, const std::string& help) {
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + ("\"" + a + "\"");
  note(key, "string", "-", "\"" + def + "\"", "one of " + list, help);
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return def;
  auto s = n->as_string();
  if (!s || std::find(allowed.begin(), allowed.end(), s->get()) == allowed.end())
    throw ScenarioError(fmt::format("{}: must be one of {}", where(key), list));
  return s->get();
}

std::string Section::text(const std::string& key, const std::string& def, const std::string& help) {
  note(key, "string", "-", "\"" + def + "\"", "any", help);
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return def;
  auto s = n->as_string();
  if (!s) throw ScenarioError(fmt::format("{}: expected a string", where(key)));
  return s->get();
}

bool Section::boolean(const std::string& key, bool def, const std::string& help) {
  note(key, "boolean", "-", def ? "true" : "false", "true or false", help);
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return def;
  auto b = n->as_boolean();
  if (!b) throw ScenarioError(fmt::format("{}: expected true or false", where(key)));
  return b->get();
}

std::vector<double> Section::numbers(const std::string& key, const std::string& unit, double min,
                                     double max, const std::string& help, bool required) {
  note(key, "array", unit, required ? "(required)" : "[]", range_text(min, max, unit), help);
  auto* n = static_cast<const toml::node*>(node(key));
  std::vector<double> out;
  if (!n) {
    if (required) throw ScenarioError(fmt::format("{}: missing (required array)", where(key)));
    return out;
  }
  auto a = n->as_array();
  if (!a) throw ScenarioError(fmt::format("{}: expected an array of numbers", where(key)));
  for (std::size_t k = 0; k < a->size(); ++k) {
    const std::string w = fmt::format("{}[{}]", where(key), k);
    const double v = node_number(a->get(k), unit, w);
    check_range(v, min, max, unit, w);
    out.push_back(v);
  }
  return out;
}

Section Section::sub(const std::string& key) {
  used_->push_back(key);
  auto* n = static_cast<const toml::node*>(node(key));
  const toml::table* t = nullptr;
  if (n) {
    t = n->as_table();
    if (!t) throw ScenarioError(fmt::format("{}: expected a table [{}]", where(key), key));
  }
  return Section(sh_, t, path_.empty() ? key : path_ + "." + key);
}

std::vector<Section> Section::subs(const std::string& key, const std::string& help) {
  note(key, "array of tables", "-", "[]", "any", help);
  std::vector<Section> out;
  auto* n = static_cast<const toml::node*>(node(key));
  if (!n) return out;
  auto a = n->as_array();
  if (!a)
    throw ScenarioError(fmt::format("{}: expected an array of tables [[{}]]", where(key), key));
  for (std::size_t k = 0; k < a->size(); ++k) {
    auto t = a->get(k)->as_table();
    if (!t) throw ScenarioError(fmt::format("{}[{}]: expected a table", where(key), k));
    out.push_back(
        Section(sh_, t, fmt::format("{}{}[{}]", path_.empty() ? "" : path_ + ".", key, k)));
  }
  return out;
}

void Section::finish() const {
  if (!t_) return;
  for (auto&& [k, v] : *t_) {
    const std::string key(k.str());
    if (std::find(used_->begin(), used_->end(), key) == used_->end())
      throw ScenarioError(fmt::format(
          "{}: unknown key (check the spelling; `dfmdem describe` lists the keys)", where(key)));
  }
}

ScenarioReader ScenarioReader::from_file(const std::string& path) {
  ScenarioReader r;
  r.sh_ = std::make_shared<Section::Shared>();
  r.sh_->file = path;
  try {
    r.sh_->doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw ScenarioError(os.str());
  }
  return r;
}

std::string apply_overrides(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides) {
  if (overrides.empty()) return text;
  toml::table doc;
  try {
    doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": " << e.description();
    throw ScenarioError(os.str());
  }
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ScenarioError("override '" + o + "': expected KEY=VALUE, e.g. run.duration=\"5 ms\"");
    const std::string path = o.substr(0, eq), value = o.substr(eq + 1);
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error& e) {
      // A bare word (5ms, downward) is taken as a string.
      parsed = toml::table{{"v", value}};
    }
    // Walk the dotted path, creating tables as needed.
    toml::table* t = &doc;
    std::size_t start = 0;
    while (true) {
      const auto dot = path.find('.', start);
      std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (part.empty()) throw ScenarioError("override '" + o + "': empty key in '" + path + "'");
      std::optional<std::size_t> index;
      if (const auto br = part.find('['); br != std::string::npos && part.back() == ']') {
        index = std::stoul(part.substr(br + 1, part.size() - br - 2));
        part = part.substr(0, br);
      }
      if (dot == std::string::npos) {
        if (index) throw ScenarioError("override '" + o + "': the last key cannot be indexed");
        t->insert_or_assign(part, *parsed.get("v"));
        break;
      }
      toml::node* n = t->get(part);
      if (index) {
        toml::array* arr = n ? n->as_array() : nullptr;
        if (!arr || *index >= arr->size() || !(*arr)[*index].as_table())
          throw ScenarioError("override '" + o + "': '" + part + "' has no table entry " + std::to_string(*index));
        t = (*arr)[*index].as_table();
      } else {
        if (!n) n = &t->insert_or_assign(part, toml::table{}).first->second;
        if (!n->as_table()) throw ScenarioError("override '" + o + "': '" + part + "' is not a table");
        t = n->as_table();
      }
      start = dot + 1;
    }
  }
  std::ostringstream os;
  os << "# " << name << " with overrides:";
  for (const auto& o : overrides) os << " " << o;
  os << "\n" << doc << "\n";
  return os.str();
}

ScenarioReader ScenarioReader::from_string(const std::string& text, const std::string& name) {
  ScenarioReader r;
  r.sh_ = std::make_shared<Section::Shared>();
  r.sh_->file = name;
  try {
    r.sh_->doc = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << name << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
       << e.description();
    throw ScenarioError(os.str());
  }
  return r;
}

Section ScenarioReader::root() {
  return Section(sh_, &sh_->doc, "");
}
std::vector<KeyDoc> ScenarioReader::documented_keys() const {
  return sh_->docs;
}
const std::string& ScenarioReader::file() const {
  return sh_->file;
}

}  // namespace dfmdem
