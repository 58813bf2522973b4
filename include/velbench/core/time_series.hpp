// SPDX-License-Identifier: Apache-2.0
#pragma once
// Row-major time series with named columns (SI units, named in the columns), the in-memory form
// every run records before it is written as CSV.

#include <stdexcept>
#include <string>
#include <vector>

namespace velbench::core {

struct TimeSeries {
  std::vector<std::string> columns;
  std::vector<double> values;
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double at(std::size_t row, std::size_t col) const { return values[row * columns.size() + col]; }
  std::size_t column(const std::string& name) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    throw std::out_of_range("time series has no column '" + name + "'");
  }
};

}  // namespace velbench::core
