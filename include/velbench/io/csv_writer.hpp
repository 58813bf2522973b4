// SPDX-License-Identifier: Apache-2.0
#pragma once
// CSV output that is never left half-written: rows are formatted into a buffer (shortest
// round-trip decimal, std::to_chars, so equal numbers always print the same), flushed as whole
// lines to FILE.partial, and FILE.partial is renamed to FILE by Commit(). A writer destroyed
// without Commit() leaves FILE.partial with only complete lines and no FILE.
//
// Usage:
//   CsvWriter csv("run.csv", {"t_s", "w_rad_s"});
//   csv.Row({0.0, 1.5});
//   csv.Commit();

#include <cstdio>

#include "velbench/core/time_series.hpp"
#include <string>
#include <vector>

namespace velbench::io {

class CsvWriter {
 public:
  CsvWriter(std::string path, const std::vector<std::string>& columns);
  ~CsvWriter();
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  void Row(const double* values, std::size_t count);
  void Row(const std::vector<double>& values) { Row(values.data(), values.size()); }
  /// Writes a row whose cells are already text (for tables with names in them).
  void TextRow(const std::vector<std::string>& cells);
  /// Flushes complete lines (call at will, e.g. on a signal-driven stop).
  void Flush();
  /// Flushes, closes and renames to the final path. Throws std::runtime_error on I/O errors.
  void Commit();
  const std::string& path() const { return path_; }

 private:
  void Append(double v);
  std::string path_, partial_;
  std::size_t columns_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
};

/// Writes a whole time series (header + rows) and commits it.
void WriteTimeSeriesCsv(const std::string& path, const core::TimeSeries& series);

}  // namespace velbench::io
