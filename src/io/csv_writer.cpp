// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/csv_writer.hpp"
#include "velbench/core/errno_text.hpp"

#include <cstdio>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace velbench::io {

CsvWriter::CsvWriter(std::string path, const std::vector<std::string>& columns)
    : path_(std::move(path)), partial_(path_ + ".partial"), columns_(columns.size()) {
  file_ = std::fopen(partial_.c_str(), "w");
  if (file_ == nullptr) throw std::runtime_error("cannot write " + partial_ + ": " + core::ErrnoText(errno));
  TextRow(columns);
}

CsvWriter::~CsvWriter() {
  if (file_ == nullptr) return;
  try {
    Flush();
  } catch (const std::exception& e) {  // a destructor must not throw; the file stays .partial
    std::fprintf(stderr, "velbench: %s (the CSV stays %s)\n", e.what(), partial_.c_str());
  }
  std::fclose(file_);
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

void CsvWriter::Row(const double* values, std::size_t count) {
  if (count != columns_) throw std::invalid_argument("CsvWriter: row has the wrong number of cells");
  for (std::size_t i = 0; i < count; ++i) {
    if (i) buffer_ += ',';
    Append(values[i]);
  }
  buffer_ += '\n';
  if (buffer_.size() > (1u << 16)) Flush();
}

void CsvWriter::TextRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_) throw std::invalid_argument("CsvWriter: row has the wrong number of cells");
  for (std::size_t i = 0; i < cells.size(); ++i) {
    if (i) buffer_ += ',';
    buffer_ += cells[i];
  }
  buffer_ += '\n';
}

void CsvWriter::Flush() {
  if (file_ == nullptr || buffer_.empty()) return;
  if (std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size() || std::fflush(file_) != 0) {
    throw std::runtime_error("write error on " + partial_ + ": " + core::ErrnoText(errno));
  }
  buffer_.clear();
}

void CsvWriter::Commit() {
  Flush();
  if (std::fclose(file_) != 0) {
    file_ = nullptr;
    throw std::runtime_error("cannot close " + partial_);
  }
  file_ = nullptr;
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
