// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/csv_writer.hpp"
#include "velbench/core/errno_text.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

namespace velbench::io {

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& columns)
    : path_(std::move(path)), partial_(path_ + ".partial"), columns_(columns.size()) {
  fd_ = ::open(partial_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + partial_ + ": " + core::ErrnoText(errno));
  TextRow(columns);
}

CsvWriter::~CsvWriter() {
  if (fd_ < 0) return;
  try {
    Flush();
  } catch (const std::exception& e) {  // a destructor must not throw; the file stays .partial
    std::fprintf(stderr, "velbench: %s (the CSV stays %s)\n", e.what(), partial_.c_str());
  }
  if (fd_ >= 0) ::close(fd_);
}

void CsvWriter::Append(double v) {
  char buf[32];
  if (std::isnan(v)) {
    buffer_ += "nan";
    return;
  }
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  buffer_.append(buf, res.ptr);
}

void CsvWriter::EndLine() {
  buffer_ += '\n';
  ++lines_buffered_;
  if (buffer_.size() > kBufferBytes) Flush();
}

void CsvWriter::Row(const double* values, std::size_t count) {
  if (count != columns_) throw std::invalid_argument("CsvWriter: row has the wrong number of cells");
  if (failed_) return;
  for (std::size_t i = 0; i < count; ++i) {
    if (i) buffer_ += ',';
    Append(values[i]);
  }
  EndLine();
}

void CsvWriter::TextRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_) throw std::invalid_argument("CsvWriter: row has the wrong number of cells");
  if (failed_) return;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) buffer_ += ',';
    buffer_ += cells[i];
  }
  EndLine();
}

void CsvWriter::Flush() {
  if (fd_ < 0 || buffer_.empty()) return;
  std::size_t written = 0;
  while (written < buffer_.size()) {
    const ssize_t n = ::write(fd_, buffer_.data() + written, buffer_.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) Fail(n < 0 ? errno : EIO, written);
    written += static_cast<std::size_t>(n);
  }
  lines_in_file_ += std::exchange(lines_buffered_, 0);
  buffer_.clear();
}

// `written` bytes of the buffer reached the file: cut it back to the last line they complete.
void CsvWriter::Fail(int err, std::size_t written) {
  const std::size_t last_newline = buffer_.rfind('\n', written == 0 ? std::string::npos : written - 1);
  const std::size_t kept = written == 0 || last_newline == std::string::npos ? 0 : last_newline + 1;
  lines_in_file_ += std::count(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(kept), '\n');
  const off_t size = ::lseek(fd_, 0, SEEK_CUR) - static_cast<off_t>(written) + static_cast<off_t>(kept);
  const bool cut = ::ftruncate(fd_, size) == 0;
  ::close(std::exchange(fd_, -1));
  failed_ = true;
  buffer_.clear();
  lines_buffered_ = 0;
  const long long rows = std::max(0LL, lines_in_file_ - 1);  // the header is the first line
  throw CsvWriteError("write error on " + partial_ + ": " + core::ErrnoText(err) + "; it keeps " +
                          std::to_string(rows) + " complete rows" + (cut ? "" : " and a torn last line"),
                      partial_, rows);
}

void CsvWriter::Commit() {
  Flush();
  if (failed_) throw std::runtime_error("cannot commit " + partial_ + ": an earlier write failed");
  if (::close(std::exchange(fd_, -1)) != 0) throw std::runtime_error("cannot close " + partial_);
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    throw std::runtime_error("cannot rename " + partial_ + " to " + path_ + ": " + core::ErrnoText(errno));
  }
}

void WriteTimeSeriesCsv(const std::string& path, const core::TimeSeries& series) {
  CsvWriter csv(path, series.columns);
  const std::size_t n = series.columns.size();
  for (std::size_t i = 0; i < series.rows(); ++i) csv.Row(&series.values[i * n], n);
  csv.Commit();
}

}  // namespace velbench::io
