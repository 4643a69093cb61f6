#pragma once
// Atomic output: write to "<path>.tmp" then rename over <path>, so a reader
// (or an interrupted run) never sees a half-written file.
#include <fstream>
#include <functional>
#include <string>

namespace dfmdem {

// Calls fill(stream) on a temporary file next to path, flushes, renames.
// Throws std::runtime_error naming the path on any I/O failure.
void write_atomically(const std::string& path, const std::function<void(std::ostream&)>& fill);

// Creates a directory and its parents; throws naming the path on failure.
void make_directories(const std::string& path);

}  // namespace dfmdem
