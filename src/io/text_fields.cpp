// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>

namespace velbench::io {

// Built with append: GCC 12 reports a false -Wrestrict on `":" + std::to_string(line)`.
std::string ErrorText(const std::string& file, int line, const std::string& message) {
  std::string out = file;
  if (line > 0) out.append(":").append(std::to_string(line));
  return out.append(": ").append(message);
}

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return cells;
}

bool ParseNumber(std::string_view cell, double& out) {
  if (cell.size() > 1 && cell.front() == '+' && cell[1] != '-' && cell[1] != '+') cell.remove_prefix(1);
  if (cell.empty()) return false;
  const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), out);
  return res.ec == std::errc() && res.ptr == cell.data() + cell.size();
}

std::string Lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return out;
}

std::string Shorten(std::string_view s, std::size_t max_chars) {
  if (s.size() <= max_chars) return std::string(s);
  std::size_t cut = max_chars;
  // Not inside a UTF-8 character: continuation bytes are 10xxxxxx.
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0u) == 0x80u) --cut;
  return std::string(s.substr(0, cut)).append("...");
}

// Built with append: GCC 12 reports a false -Wrestrict on "'" + std::string.
std::string Quote(std::string_view s, std::size_t max_chars) {
  return std::string("'").append(Shorten(s, max_chars)).append("'");
}

bool NextLine(std::string_view text, std::size_t& pos, std::string_view& line, bool* ended) {
  if (pos >= text.size()) return false;
  // A plain loop: find_first_of("\r\n") is 3x slower, and two find()s would rescan a long
  // CR-only (or LF-only) text for the other ending at every line.
  std::size_t end = pos;
  while (end < text.size() && text[end] != '\n' && text[end] != '\r') ++end;
  line = text.substr(pos, end - pos);
  if (ended != nullptr) *ended = end < text.size();
  const bool crlf = end + 1 < text.size() && text[end] == '\r' && text[end + 1] == '\n';
  pos = std::min(text.size(), end + (crlf ? 2 : 1));
  return true;
}

bool LineReader::Next(std::string_view& line) {
  if (pos_ >= chunk_.size()) {
    if (!std::getline(in_, chunk_)) return false;
    pos_ = 0;
    if (chunk_.empty()) {
      line = {};
      return true;
    }
  }
  return NextLine(chunk_, pos_, line);
}

bool SignificantLines::Next(std::string_view& text) {
  std::string_view raw;
  while (lines_.Next(raw)) {
    ++line_;
    if (line_ == 1 && raw.starts_with("\xEF\xBB\xBF")) raw.remove_prefix(3);
    text = Trim(raw);
    if (!text.empty() && text.front() != '#') return true;
  }
  return false;
}

std::string FormatShortest(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

std::ifstream OpenCsvFile(const std::string& path, std::string& why) {
  std::error_code ec;
  why.clear();
  if (!std::filesystem::exists(path, ec)) {
    why = "no such file";
    return {};
  }
  if (std::filesystem::is_directory(path, ec)) {
    why = "is a directory, not a CSV file";
    return {};
  }
  // A device or FIFO would never end (/dev/zero) or block the open until a writer comes.
  if (!std::filesystem::is_regular_file(path, ec)) {
    why = "not a regular file (a device, FIFO or socket), not a CSV file";
    return {};
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) why = "cannot open for reading";
  return in;
}

}  // namespace velbench::io
