#include "io/csv_writer.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace dfmdem {

CsvWriter::CsvWriter(const std::string& path, const std::vector<std::string>& columns, bool append)
    : path_(path), n_(columns.size()) {
  out_.open(path, append ? std::ios::app : std::ios::trunc);
  if (!out_) throw std::runtime_error("cannot open " + path + " for writing");
  if (!append) {
    for (std::size_t k = 0; k < columns.size(); ++k) out_ << (k ? "," : "") << columns[k];
    out_ << "\n";
    out_.flush();
  }
}

void CsvWriter::row(const std::vector<double>& values) {
  if (values.size() != n_)
    throw std::logic_error(fmt::format("{}: row of {} values for {} columns", path_, values.size(), n_));
  std::string line;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (k) line += ',';
    line += std::isfinite(values[k]) ? fmt::format("{:.10g}", values[k]) : std::string("nan");
  }
  out_ << line << '\n';
  out_.flush();
  if (!out_) throw std::runtime_error("write failed: " + path_);
}

}  // namespace dfmdem
