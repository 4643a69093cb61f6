#pragma once
// Run summaries as flat JSON objects (summary.json, SPEC §15): ordered keys,
// numbers in SI units, strings, numeric arrays. Written atomically.
#include <string>
#include <variant>
#include <vector>

namespace dfmdem {

class Summary {
 public:
  using Value = std::variant<double, std::string, std::vector<double>, bool>;
  void set(const std::string& key, double v) { put(key, v); }
  void set(const std::string& key, const std::string& v) { put(key, v); }
  void set(const std::string& key, const char* v) { put(key, std::string(v)); }
  void set(const std::string& key, const std::vector<double>& v) { put(key, v); }
  void set(const std::string& key, bool v) { put(key, v); }
  std::string to_json() const;
  void write(const std::string& path) const;

 private:
  void put(const std::string& key, Value v);
  std::vector<std::pair<std::string, Value>> entries_;
};

// JSON string literal with escapes.
std::string json_quote(const std::string& s);

}  // namespace dfmdem
