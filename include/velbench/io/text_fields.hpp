#pragma once
// The small text pieces every line-oriented reader here shares (drive cycles, maneuver files,
// candump logs, DBC files): one error format, trimming, CSV cells, strict numbers.
//
// Usage:
//   throw MyError(ErrorText(path, line, "unsorted time"));       // "path:12: unsorted time"
//   for (std::string_view cell : SplitCells(line)) { double x; if (!ParseNumber(cell, x)) ... }

#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace velbench::io {

/// "file:line: problem", or "file: problem" when the problem is not on one line (line <= 0).
std::string ErrorText(const std::string& file, int line, const std::string& message);

/// Without leading and trailing blanks and tabs.
std::string_view Trim(std::string_view s);

/// The comma-separated cells of a line, each trimmed (an empty line gives one empty cell).
std::vector<std::string_view> SplitCells(std::string_view line);

/// The whole cell must be a number (a leading '+' is allowed). "nan"/"inf" parse: callers reject
/// them with their own message ("not finite" rather than "not a number").
bool ParseNumber(std::string_view cell, double& out);

std::string Lower(std::string_view s);

/// The significant lines of a text stream: CRLF (spreadsheets) and a UTF-8 BOM removed, each line
/// trimmed, blank lines and '#' comments skipped. line() is the 1-based number of the last one.
class SignificantLines {
 public:
  explicit SignificantLines(std::istream& in) : in_(in) {}
  bool Next(std::string_view& text);
  int line() const { return line_; }

 private:
  std::istream& in_;
  std::string buffer_;
  int line_ = 0;
};

/// Shortest round-trip decimal: "0.01", not "0.010000".
std::string FormatShortest(double x);

}  // namespace velbench::io
