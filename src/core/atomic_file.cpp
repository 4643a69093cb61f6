#include "core/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace dfmdem {

namespace {

// Flushes a file (or a directory's entries) to the disk; false on failure.
bool sync_path(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
}

}  // namespace

void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill) {
  // A name no other writer of the same path uses (another process, another
  // thread, an earlier attempt that died): pid and a per-process counter.
  static std::atomic<std::uint64_t> counter{0};
  const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw std::runtime_error("cannot open " + tmp + " for writing");
      fill(out);
      out.flush();
      if (!out) throw std::runtime_error("write failed (disk full?): " + tmp);
    }
    // On the disk before the rename makes it the file: after a crash the path
    // holds either the old file or the complete new one.
    if (!sync_path(tmp)) throw std::runtime_error("cannot flush " + tmp + " to the disk");
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw std::runtime_error("cannot rename " + tmp + " to " + path + ": " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);  // no orphan temporary file
    throw;
  }
  const std::string parent = std::filesystem::path(path).parent_path().string();
  sync_path(parent.empty() ? "." : parent);  // the rename itself (best effort)
}

void make_directories(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec) throw std::runtime_error("cannot create directory " + path + ": " + ec.message());
}

}  // namespace dfmdem
