#pragma once
// Append-only CSV time series: the header (names carry their units, e.g.
// "time_s", "dp_Pa") is written once, then one flushed row per call, so an
// interrupted run keeps every complete row already written.
#include <fstream>
#include <string>
#include <vector>

namespace dfmdem {

class CsvWriter {
 public:
  // append = true continues an existing file (a restart) without a new header.
  CsvWriter(const std::string& path, const std::vector<std::string>& columns, bool append = false);
  void row(const std::vector<double>& values);
  std::size_t columns() const { return n_; }

 private:
  std::string path_;
  std::ofstream out_;
  std::size_t n_;
};

}  // namespace dfmdem
