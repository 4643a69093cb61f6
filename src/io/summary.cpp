#include "io/summary.hpp"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace dfmdem {

std::string json_quote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    switch (c) {
      case '"': o += "\\\""; break;
      case '\\': o += "\\\\"; break;
      case '\n': o += "\\n"; break;
      case '\t': o += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) o += fmt::format("\\u{:04x}", static_cast<int>(c));
        else o += c;
    }
  }
  return o + "\"";
}

static std::string number(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no inf/nan
  return fmt::format("{:.10g}", v);
}

void Summary::put(const std::string& key, Value v) {
  for (auto& [k, old] : entries_)
    if (k == key) {
      old = std::move(v);
      return;
    }
  entries_.emplace_back(key, std::move(v));
}

std::string Summary::to_json() const {
  std::string o = "{\n";
  for (std::size_t k = 0; k < entries_.size(); ++k) {
    const auto& [key, v] = entries_[k];
    o += "  " + json_quote(key) + ": ";
    if (auto d = std::get_if<double>(&v)) o += number(*d);
    else if (auto s = std::get_if<std::string>(&v)) o += json_quote(*s);
    else if (auto b = std::get_if<bool>(&v)) o += *b ? "true" : "false";
    else {
      const auto& a = std::get<std::vector<double>>(v);
      o += "[";
      for (std::size_t q = 0; q < a.size(); ++q) o += (q ? ", " : "") + number(a[q]);
      o += "]";
    }
    o += k + 1 < entries_.size() ? ",\n" : "\n";
  }
  return o + "}\n";
}

void Summary::write(const std::string& path) const {
  const std::string text = to_json();
  write_atomically(path, [&](std::ostream& out) { out << text; });
}

}  // namespace dfmdem
