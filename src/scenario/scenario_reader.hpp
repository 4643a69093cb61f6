#pragma once
// ScenarioReader: typed, unit-aware access to a TOML scenario file (SPEC §15).
//
// Values are SI numbers, or strings with a unit where a researcher would write
// one ("1.6 mm", "100 kPa", "2e-7 s", "15 %"), converted to SI on reading.
// Every access is range-checked; errors are ScenarioError and name the file,
// the dotted key and the allowed range. finish() rejects keys nobody read, so
// a typo never passes silently. Every key read is also recorded (unit,
// default, range, help) so `dfmdem describe` prints the same descriptions the
// parser uses.
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
}
}  // namespace toml

namespace dfmdem {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// One key as the parser understands it (for `describe` and the docs).
struct KeyDoc {
  std::string section;  // dotted section path, "" for the root
  std::string key;
  std::string type;  // number, integer, string, boolean, array
  std::string unit;  // SI unit, "-" for dimensionless
  std::string default_text;
  std::string range;
  std::string help;
};

// Converts "<number> [unit]" to SI for the SI unit `si_unit` (e.g. "m", "Pa").
// Throws std::invalid_argument when the text is not a number with a unit of
// that dimension. Known prefixes/units: m mm cm um km, Pa kPa MPa GPa, s ms us,
// kg g, N kN, N/m kN/m MN/m, kg/m^3 g/cm^3, Pa s mPa s, m/s mm/s, m^2, %.
double parse_quantity(const std::string& text, const std::string& si_unit);

class Section {
 public:
  inline static constexpr double kInf = std::numeric_limits<double>::infinity();

  bool has(const std::string& key) const;
  bool is_text(const std::string& key) const;  // present and a string
  double number(const std::string& key, double def, const std::string& unit, double min = -kInf,
                double max = kInf, const std::string& help = "");
  double number_required(const std::string& key, const std::string& unit, double min = -kInf,
                         double max = kInf, const std::string& help = "");
  std::int64_t integer(const std::string& key, std::int64_t def, std::int64_t min, std::int64_t max,
                       const std::string& help = "");
  std::string choice(const std::string& key, const std::string& def,
                     const std::vector<std::string>& allowed, const std::string& help = "");
  std::string text(const std::string& key, const std::string& def, const std::string& help = "");
  bool boolean(const std::string& key, bool def, const std::string& help = "");
  // Array of numbers (each may carry a unit); empty when absent and not required.
  std::vector<double> numbers(const std::string& key, const std::string& unit, double min = -kInf,
                              double max = kInf, const std::string& help = "",
                              bool required = false);
  // Nested table (an absent one reads as empty, so defaults apply).
  Section sub(const std::string& key);
  // Array of tables, e.g. [[grading.class]].
  std::vector<Section> subs(const std::string& key, const std::string& help = "");
  // Throws ScenarioError on any key of this section (not of sub-sections) not read.
  void finish() const;
  const std::string& path() const { return path_; }
  const std::string& file() const;
  // "file: key 'a.b'": prefix for messages about this section's keys.
  std::string where(const std::string& key) const;

 private:
  friend class ScenarioReader;
  struct Shared;
  Section(std::shared_ptr<Shared> sh, const toml::table* t, std::string path);
  void note(const std::string& key, const std::string& type, const std::string& unit,
            const std::string& def, const std::string& range, const std::string& help) const;
  const void* node(const std::string& key) const;

  std::shared_ptr<Shared> sh_;
  const toml::table* t_ = nullptr;  // null: absent section
  std::string path_;
  mutable std::shared_ptr<std::vector<std::string>> used_;
};

// Applies command-line overrides "dotted.key=VALUE" (VALUE in TOML syntax,
// e.g. run.duration="5 ms", flow.gradient=2.0) to a scenario text and returns
// the result (comments are not kept). Array-of-table entries are addressed
// as name[index] (e.g. grading.class[1].fraction=0.1). Throws ScenarioError
// naming the override when the path or value does not parse.
std::string apply_overrides(const std::string& text, const std::string& name,
                            const std::vector<std::string>& overrides);

class ScenarioReader {
 public:
  static ScenarioReader from_file(const std::string& path);
  static ScenarioReader from_string(const std::string& text, const std::string& name);
  Section root();
  // Every key read so far, in reading order (duplicates removed).
  std::vector<KeyDoc> documented_keys() const;
  const std::string& file() const;

 private:
  std::shared_ptr<Section::Shared> sh_;
};

}  // namespace dfmdem
