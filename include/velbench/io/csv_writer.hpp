// SPDX-License-Identifier: Apache-2.0
#pragma once
// CSV output that is never left half-written: rows are formatted into a buffer (shortest
// round-trip decimal, std::to_chars, so equal numbers always print the same), written as whole
// lines to FILE.partial (whenever 64 KiB are buffered, and by Flush), and FILE.partial is renamed
// to FILE by Commit(). A writer destroyed without Commit() leaves FILE.partial with only complete
// lines and no FILE. An I/O failure (EFBIG at a file-size limit, ENOSPC) cuts FILE.partial back
// to its last complete line, closes it and throws CsvWriteError with the rows it keeps; the
// writer is then failed() and ignores further rows.
//
// Usage:
//   CsvWriter csv("run.csv", {"t_s", "w_rad_s"});
//   csv.Row({0.0, 1.5});
//   csv.Commit();

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "velbench/core/time_series.hpp"

namespace velbench::io {

/// A CSV that could not be written to its end: `partial` keeps the header and `rows` complete rows.
class CsvWriteError : public std::runtime_error {
 public:
  CsvWriteError(const std::string& message, std::string partial, long long rows)
      : std::runtime_error(message), partial_(std::move(partial)), rows_(rows) {}
  const std::string& partial() const { return partial_; }
  long long rows() const { return rows_; }

 private:
  std::string partial_;
  long long rows_;
};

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
  /// Writes the complete lines buffered so far (call at will, e.g. on a signal-driven stop).
  /// Throws CsvWriteError on I/O errors.
  void Flush();
  /// Flushes, closes and renames to the final path. Throws std::runtime_error on I/O errors
  /// (CsvWriteError when a write failed).
  void Commit();
  const std::string& path() const { return path_; }
  bool failed() const { return failed_; }

  static constexpr std::size_t kBufferBytes = std::size_t{1} << 16;

 private:
  void Append(double v);
  void EndLine();
  [[noreturn]] void Fail(int err, std::size_t written);
  std::string path_, partial_;
  std::size_t columns_;
  int fd_ = -1;
  bool failed_ = false;
  std::string buffer_;
  long long lines_in_file_ = 0, lines_buffered_ = 0;
};

/// Writes a whole time series (header + rows) and commits it.
void WriteTimeSeriesCsv(const std::string& path, const core::TimeSeries& series);

}  // namespace velbench::io
