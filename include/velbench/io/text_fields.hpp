// SPDX-License-Identifier: Apache-2.0
#pragma once
// The small text pieces every line-oriented reader here shares (drive cycles, maneuver files,
// candump logs, DBC files, fit logs, NARX files): one error format, one way to split lines (\n,
// \r\n and a lone \r, old Mac files), one way to echo an offending cell (shortened), trimming,
// CSV cells, strict numbers.
//
// Usage:
//   throw MyError(ErrorText(path, line, "unsorted time"));       // "path:12: unsorted time"
//   for (std::string_view cell : SplitCells(line)) { double x; if (!ParseNumber(cell, x)) ... }
//   throw MyError(ErrorText(path, line, Quote(cell) + " is not a number"));   // at most 40 chars
//   LineReader lines(in); while (lines.Next(line)) { ... }        // a stream, any line ending
//   for (std::size_t pos = 0; NextLine(text, pos, line);) { ... }  // text in memory, likewise

#include <fstream>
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

/// How many characters of an offending cell a message echoes (a 1 MB cell must not give 1 MB of
/// stderr).
inline constexpr std::size_t kEchoMaxChars = 40;

/// `s` cut to `max_chars` (backed off to a whole UTF-8 character) with "..." appended when cut:
/// how every reader echoes text from its input in a message.
std::string Shorten(std::string_view s, std::size_t max_chars = kEchoMaxChars);

/// Shorten(s, max_chars) in single quotes: "'abc'", "'abcdef...'".
std::string Quote(std::string_view s, std::size_t max_chars = kEchoMaxChars);

/// The line of `text` that starts at `pos`, without its ending: "\n", "\r\n" or a lone "\r".
/// `pos` moves to the start of the next line. False when `pos` is at the end of `text`. `ended`
/// (optional) tells whether the line had an ending (a file's last line may not).
bool NextLine(std::string_view text, std::size_t& pos, std::string_view& line, bool* ended = nullptr);

/// The lines of a stream without their endings, split as NextLine splits (std::getline alone
/// reads a CR-only file as one line). Each line stays valid until the next call.
class LineReader {
 public:
  explicit LineReader(std::istream& in) : in_(in) {}
  bool Next(std::string_view& line);

 private:
  std::istream& in_;
  std::string chunk_;    // the stream up to its next '\n', which may hold lone-CR lines
  std::size_t pos_ = 0;  // where the next line starts in chunk_
};

/// The significant lines of a text stream (split by LineReader: \n, CRLF from spreadsheets, a lone
/// CR), a UTF-8 BOM removed, each line trimmed, blank lines and '#' comments skipped. line() is
/// the 1-based number of the last one.
class SignificantLines {
 public:
  explicit SignificantLines(std::istream& in) : lines_(in) {}
  bool Next(std::string_view& text);
  int line() const { return line_; }

 private:
  LineReader lines_;
  int line_ = 0;
};

/// Opens a CSV file for reading. On failure the stream is not open and `why` says why, in the
/// words the CSV loaders put after "file:0:": "no such file", "is a directory, not a CSV file",
/// "not a regular file (a device, FIFO or socket), not a CSV file", "cannot open for reading";
/// empty on success. Only regular files (or links to them) are opened: /dev/zero would be read
/// for ever, a FIFO would block.
std::ifstream OpenCsvFile(const std::string& path, std::string& why);

/// Feeds the significant lines of `in` to a CSV reader: `reader.line_no` is set to each line's
/// number, then the first line goes to `reader.ReadHeader(text)` (until `reader.header` is
/// filled) and every other to `reader.ReadRow(text)`.
template <class Reader>
void ReadHeaderAndRows(std::istream& in, Reader& reader) {
  SignificantLines lines(in);
  std::string_view text;
  while (lines.Next(text)) {
    reader.line_no = lines.line();
    if (reader.header.empty()) {
      reader.ReadHeader(text);
    } else {
      reader.ReadRow(text);
    }
  }
}

/// Shortest round-trip decimal: "0.01", not "0.010000".
std::string FormatShortest(double x);

}  // namespace velbench::io
