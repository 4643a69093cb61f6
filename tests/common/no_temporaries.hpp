#pragma once
// Shared by the test folders: what an atomic write (core/atomic_file.hpp)
// must not leave behind.
#include <filesystem>
#include <string>

namespace dfmdem::test {

// No temporary file of an atomic write (<name>.tmp.<pid>.<n>) is left next to `path`.
inline bool no_temporaries(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string stem = p.filename().string() + ".tmp";
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    if (e.path().filename().string().rfind(stem, 0) == 0) return false;
  return true;
}

}  // namespace dfmdem::test
