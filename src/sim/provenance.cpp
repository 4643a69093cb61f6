#include "sim/provenance.hpp"

#include <unistd.h>

#include <array>
#include <chrono>
#include <ctime>

namespace dfmdem {

namespace {
std::string& the_command_line() {
  static std::string s;
  return s;
}
}  // namespace

void set_command_line(int argc, const char* const* argv) {
  std::string& s = the_command_line();
  s.clear();
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (k) s += ' ';
    const bool plain = !a.empty() && a.find_first_of(" \t\"'\\\\$`") == std::string::npos;
    if (plain) {
      s += a;
    } else {  // single-quoted as a shell would need it
      s += '\'';
      for (char c : a) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
      s += '\'';
    }
  }
}

const std::string& command_line() { return the_command_line(); }

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf.data();
}

std::string host_name() {
  std::array<char, 256> buf{};
  if (gethostname(buf.data(), buf.size() - 1) != 0) return "unknown";
  return buf.data();
}

}  // namespace dfmdem
