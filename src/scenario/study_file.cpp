#include "scenario/study_file.hpp"
#include "core/hash.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "dfmdem/version.hpp"
#include "scenario/keys.hpp"
#include "scenario/scenario_reader.hpp"

namespace dfmdem {

namespace {

namespace fs = std::filesystem;

// "grading.class[1].fraction" -> "grading.class[].fraction" (the key table's spelling).
std::string without_indices(const std::string& key) {
  std::string out;
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (key[i] == '[') {
      const auto close = key.find(']', i);
      if (close == std::string::npos) return key;
      out += "[]";
      i = close;
    } else {
      out += key[i];
    }
  }
  return out;
}

bool is_scenario_key(const std::string& key) {
  const std::string k = without_indices(key);
  for (const keys::Key* s : keys::all())
    if (s->dotted() == k) return true;
  return false;
}

// A level as TOML text: numbers in their shortest round-trip form (0.1, not
// 0.10000000000000001), everything else as toml++ writes it.
std::string toml_text(const toml::node& n) {
  if (n.is_floating_point()) {
    const double v = *n.value<double>();
    std::string t = fmt::format("{}", v);
    if (std::isfinite(v) && t.find_first_of(".eE") == std::string::npos) t += ".0";  // stays a float
    return t;
  }
  if (n.is_integer()) return fmt::format("{}", *n.value<std::int64_t>());
  std::ostringstream os;
  n.visit([&](const auto& v) { os << v; });
  return os.str();
}

class StudyParser {
 public:
  explicit StudyParser(std::string path) : path_(std::move(path)) {}

  StudyFile read() {
    try {
      check_scenario_file(path_);
    } catch (const ScenarioError& e) {  // its words are a scenario file's: say study file
      std::string m = e.what();
      if (const auto at = m.find("scenario file"); at != std::string::npos) m.replace(at, 13, "study file");
      throw ScenarioError(m);
    }
    toml::table doc;
    try {
      doc = toml::parse_file(path_);
    } catch (const toml::parse_error& e) {
      throw ScenarioError(fmt::format("{}:{}:{}: {}", path_, e.source().begin.line, e.source().begin.column,
                                      e.description()));
    }
    StudyFile s;
    s.path = path_;
    const toml::table* st = doc["study"].as_table();
    if (!st) throw ScenarioError(fmt::format("{}: no [study] table (docs/studies.md)", path_));
    for (const auto& [k, v] : doc)
      if (k.str() != "study") fail(std::string(k.str()), "unknown table; a study file holds [study] and its [[study.factor]]");
    static const std::vector<std::string> kKnown = {"name", "base", "design", "centre_points", "set",
                                                    "responses", "workers", "factor"};
    for (const auto& [k, v] : *st)
      if (std::find(kKnown.begin(), kKnown.end(), std::string(k.str())) == kKnown.end())
        fail("study." + std::string(k.str()), "unknown key; [study] takes name, base, design, centre_points, set, "
                                              "responses, workers and [[study.factor]]");
    s.name = text(*st, "name", fs::path(path_).stem().string());
    const std::string base = text(*st, "base", "");
    if (!base.empty()) {
      fs::path b(base);
      if (b.is_relative()) b = fs::absolute(fs::path(path_)).parent_path() / b;
      s.base = b.lexically_normal().string();
      try {
        check_scenario_file(s.base);
      } catch (const ScenarioError& e) {
        fail("study.base", e.what());
      }
    }
    const std::string design = text(*st, "design", "grid");
    if (design == "grid") s.design = StudyFile::Design::Grid;
    else if (design == "box-behnken") s.design = StudyFile::Design::BoxBehnken;
    else if (design == "cases") s.design = StudyFile::Design::Cases;
    else fail("study.design", fmt::format("'{}' is not a design; allowed: \"grid\", \"box-behnken\", \"cases\"", design));
    s.centre_points = static_cast<int>(integer(*st, "centre_points", 1, 1, 100));
    s.workers = static_cast<int>(integer(*st, "workers", 1, 1, 1024));
    s.set = strings(*st, "set", false);
    for (const std::string& o : s.set)
      if (const auto eq = o.find('='); eq == std::string::npos || !is_scenario_key(o.substr(0, eq)))
        fail("study.set", fmt::format("'{}' is not KEY=VALUE with a scenario key (dfmdem describe lists them)", o));
    s.responses = strings(*st, "responses", true);
    const toml::array* fa = (*st)["factor"].as_array();
    if (!fa || fa->empty()) fail("study.factor", "no factors: give at least one [[study.factor]] with key and values");
    for (std::size_t i = 0; i < fa->size(); ++i) {
      const toml::table* ft = (*fa)[i].as_table();
      if (!ft) fail(fmt::format("study.factor[{}]", i), "must be a table ([[study.factor]])");
      s.factors.push_back(factor(*ft, i, s.design));
    }
    if (s.design == StudyFile::Design::Cases)
      for (std::size_t i = 1; i < s.factors.size(); ++i)
        if (s.factors[i].values_toml.size() != s.factors[0].values_toml.size())
          fail(fmt::format("study.factor[{}].values", i),
               fmt::format("design \"cases\": every factor lists one level per case; this one has {}, factor 0 has {}",
                           s.factors[i].values_toml.size(), s.factors[0].values_toml.size()));
    if (s.design == StudyFile::Design::BoxBehnken && (s.factors.size() < 3 || s.factors.size() > 5))
      fail("study.factor", fmt::format("a box-behnken design takes 3 to 5 factors, this one has {}", s.factors.size()));
    return s;
  }

 private:
  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ScenarioError(fmt::format("{}: key '{}': {}", path_, key, what));
  }

  std::string text(const toml::table& t, const std::string& key, const std::string& def) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (!n->is_string()) fail("study." + key, "must be a string");
    return std::string(*n->value<std::string>());
  }

  std::int64_t integer(const toml::table& t, const std::string& key, std::int64_t def, std::int64_t lo,
                       std::int64_t hi) const {
    const toml::node* n = t.get(key);
    if (!n) return def;
    if (!n->is_integer()) fail("study." + key, fmt::format("must be a whole number in [{}, {}]", lo, hi));
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi) fail("study." + key, fmt::format("{} is outside the allowed range [{}, {}]", v, lo, hi));
    return v;
  }

  std::vector<std::string> strings(const toml::table& t, const std::string& key, bool required) const {
    const toml::node* n = t.get(key);
    if (!n) {
      if (required) fail("study." + key, "missing: a list of strings");
      return {};
    }
    const toml::array* a = n->as_array();
    if (!a) fail("study." + key, "must be a list of strings");
    if (required && a->empty()) fail("study." + key, "empty: give at least one");
    std::vector<std::string> out;
    for (const toml::node& e : *a) {
      if (!e.is_string()) fail("study." + key, "must be a list of strings");
      out.emplace_back(*e.value<std::string>());
    }
    return out;
  }

  // A list of levels: TOML text and display text of each; numeric when all are numbers.
  void levels(const toml::node* n, const std::string& where, std::vector<std::string>& toml_out,
              std::vector<std::string>* text_out, std::vector<double>* numbers, bool* numeric) const {
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a) fail(where, "missing: a list of the factor's levels, e.g. values = [0.2, 1.0, 2.0]");
    if (a->empty()) fail(where, "empty factor list: give at least one level");
    bool all_numbers = true;
    for (const toml::node& e : *a) {
      if (e.is_table() || e.is_array_of_tables()) fail(where, "levels must be numbers, strings, booleans or arrays");
      toml_out.push_back(toml_text(e));
      if (text_out) text_out->push_back(e.is_string() ? std::string(*e.value<std::string>()) : toml_out.back());
      if (e.is_number()) {
        if (numbers) numbers->push_back(*e.value<double>());
      } else {
        all_numbers = false;
      }
    }
    if (numeric) *numeric = all_numbers;
  }

  StudyFactor factor(const toml::table& t, std::size_t i, StudyFile::Design design) const {
    const std::string where = fmt::format("study.factor[{}]", i);
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      if (key != "key" && key != "name" && key != "values" && key != "coded" && key != "linked")
        fail(where + "." + key, "unknown key; a factor takes key, name, values, coded and linked");
    }
    StudyFactor f;
    const toml::node* kn = t.get("key");
    if (!kn || !kn->is_string()) fail(where + ".key", "missing: the scenario key the factor sets, e.g. \"flow.gradient\"");
    f.key = *kn->value<std::string>();
    if (!is_scenario_key(f.key))
      fail(where + ".key", fmt::format("'{}' is not a scenario key (dfmdem describe lists them)", f.key));
    f.name = f.key;
    if (const toml::node* nn = t.get("name")) {
      if (!nn->is_string()) fail(where + ".name", "must be a string");
      f.name = *nn->value<std::string>();
    }
    std::vector<double> numbers;
    levels(t.get("values"), where + ".values", f.values_toml, &f.values_text, &numbers, &f.numeric);
    const std::size_t n = f.values_toml.size();
    if (design == StudyFile::Design::BoxBehnken && n != 3)
      fail(where + ".values", fmt::format("a box-behnken factor has 3 levels (low, centre, high), this one has {}", n));
    if (const toml::node* cn = t.get("coded")) {
      std::vector<std::string> ignored;
      bool numeric = false;
      levels(cn, where + ".coded", ignored, nullptr, &f.coded, &numeric);
      if (!numeric) fail(where + ".coded", "must be numbers");
      if (f.coded.size() != n) fail(where + ".coded", fmt::format("has {} entries, values has {}", f.coded.size(), n));
    } else if (f.numeric) {
      f.coded = numbers;
    } else {
      for (std::size_t k = 0; k < n; ++k)
        f.coded.push_back(n == 1 ? 0.0 : -1.0 + 2.0 * static_cast<double>(k) / static_cast<double>(n - 1));
    }
    if (const toml::node* ln = t.get("linked")) {
      const toml::table* lt = ln->as_table();
      if (!lt) fail(where + ".linked", "must be a table of KEY = [one value per level]");
      for (const auto& [k, v] : *lt) {
        StudyFactor::Linked l;
        l.key = std::string(k.str());
        const std::string lw = where + ".linked." + l.key;
        if (!is_scenario_key(l.key)) fail(lw, fmt::format("'{}' is not a scenario key", l.key));
        levels(&v, lw, l.values_toml, nullptr, nullptr, nullptr);
        if (l.values_toml.size() != n)
          fail(lw, fmt::format("has {} entries, the factor has {} levels", l.values_toml.size(), n));
        f.linked.push_back(std::move(l));
      }
    }
    return f;
  }

  std::string path_;
};

}  // namespace

StudyFile read_study_file(const std::string& path) { return StudyParser(path).read(); }

std::vector<std::vector<int>> box_behnken(int k, int n_centre) {
  if (k < 3 || k > 5) throw std::invalid_argument(fmt::format("box_behnken: {} factors (3 to 5 allowed)", k));
  std::vector<std::vector<int>> rows;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j)
      for (const int a : {-1, 1})
        for (const int b : {-1, 1}) {
          std::vector<int> r(static_cast<std::size_t>(k), 0);
          r[static_cast<std::size_t>(i)] = a;
          r[static_cast<std::size_t>(j)] = b;
          rows.push_back(std::move(r));
        }
  for (int c = 0; c < n_centre; ++c) rows.emplace_back(static_cast<std::size_t>(k), 0);
  return rows;
}

std::vector<StudyCase> study_cases(const StudyFile& s, std::uint64_t base_seed) {
  std::vector<std::vector<std::size_t>> levels;
  std::vector<int> replicate;
  if (s.design == StudyFile::Design::Grid) {
    std::size_t total = 1;
    for (const auto& f : s.factors) total *= f.values_toml.size();
    for (std::size_t c = 0; c < total; ++c) {
      std::vector<std::size_t> l(s.factors.size());
      std::size_t rest = c;
      for (std::size_t f = s.factors.size(); f-- > 0;) {
        l[f] = rest % s.factors[f].values_toml.size();
        rest /= s.factors[f].values_toml.size();
      }
      levels.push_back(std::move(l));
      replicate.push_back(0);
    }
  } else if (s.design == StudyFile::Design::Cases) {
    for (std::size_t c = 0; c < s.factors.front().values_toml.size(); ++c) {
      levels.emplace_back(s.factors.size(), c);
      replicate.push_back(0);
    }
  } else {
    int centre = 0;
    for (const auto& row : box_behnken(static_cast<int>(s.factors.size()), s.centre_points)) {
      std::vector<std::size_t> l;
      bool at_centre = true;
      for (const int v : row) {
        l.push_back(static_cast<std::size_t>(v + 1));
        at_centre = at_centre && v == 0;
      }
      levels.push_back(std::move(l));
      replicate.push_back(at_centre ? centre++ : 0);
    }
  }
  std::vector<StudyCase> cases;
  const int width = levels.size() >= 1000 ? 4 : 3;
  for (std::size_t c = 0; c < levels.size(); ++c) {
    StudyCase sc;
    sc.id = fmt::format("c{:0{}}", c + 1, width);
    sc.level = levels[c];
    sc.replicate = replicate[c];
    sc.overrides = s.set;
    for (std::size_t f = 0; f < s.factors.size(); ++f) {
      const StudyFactor& fa = s.factors[f];
      sc.overrides.push_back(fa.key + "=" + fa.values_toml[sc.level[f]]);
      for (const auto& l : fa.linked) sc.overrides.push_back(l.key + "=" + l.values_toml[sc.level[f]]);
    }
    if (sc.replicate > 0)
      sc.overrides.push_back(fmt::format("simulation.seed={}", base_seed + static_cast<std::uint64_t>(sc.replicate)));
    cases.push_back(std::move(sc));
  }
  return cases;
}

std::string specimen_text(const std::string& scenario_text, const std::string& source) {
  toml::table doc;
  try {
    doc = toml::parse(scenario_text, source);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(fmt::format("{}:{}: {}", source, e.source().begin.line, e.description()));
  }
  for (const char* t : {"flow", "run", "fluid", "triaxial"}) doc.erase(t);
  if (toml::table* sim = doc["simulation"].as_table()) sim->erase("name");
  std::ostringstream os;
  os << doc;
  const bool embedded = source.empty() || source.front() == '<';
  os << "\n# relative paths from: "
     << (embedded ? std::string("<embedded>") : fs::absolute(fs::path(source)).parent_path().lexically_normal().string())
     << "\n";
  return os.str();
}

std::string specimen_key(const std::string& scenario_text, const std::string& source) {
  const std::string t = specimen_text(scenario_text, source) + kVersion + "/" + git_commit();
  return fmt::format("{:016x}", fnv1a64(t));
}

}  // namespace dfmdem
