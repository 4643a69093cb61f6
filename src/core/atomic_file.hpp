#pragma once
// Atomic output: write to a temporary file next to <path> (a name unique to
// this process and call), flush it to the disk, then rename it over <path>,
// so a reader, an interrupted run or a crash never sees a half-written file.
#include <fstream>
#include <functional>
#include <string>

namespace dfmdem {

// Calls fill(stream) on a temporary file next to path, fsyncs, renames.
// Throws std::runtime_error naming the path on any I/O failure (disk full
// included), after removing the temporary file.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);

// Creates a directory and its parents; throws naming the path on failure.
void make_directories(const std::string& path);

}  // namespace dfmdem
