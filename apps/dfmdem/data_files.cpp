// Where the CLI finds its plot scripts: next to the executable, in the
// build tree (build/share/dfmdem/, copied there at build time) or in an
// installed tree (PREFIX/bin/dfmdem -> PREFIX/share/dfmdem/), so that
// neither a moved build nor an installed copy depends on the source tree.
#include <filesystem>
#include <system_error>

#include "commands.hpp"

namespace dfmdem::cli {

std::string data_file(const std::string& name) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return name;
  const fs::path dir = exe.parent_path();
  for (const fs::path& candidate : {dir / "share" / "dfmdem" / name, dir.parent_path() / "share" / "dfmdem" / name})
    if (fs::exists(candidate, ec)) return candidate.string();
  return (dir / "share" / "dfmdem" / name).string();  // named in the "not found" warning
}

std::string plot_script() { return data_file("dfmdem_plot.py"); }

}  // namespace dfmdem::cli
