#include "velbench/io/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>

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
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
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

bool ReadLine(std::istream& in, std::string& line) {
  line.clear();
  const std::istream::sentry ok(in, true);  // keeps blanks; sets eof/fail on an empty stream
  if (!ok) return false;
  using Traits = std::istream::traits_type;
  std::streambuf& buf = *in.rdbuf();
  for (;;) {
    const Traits::int_type c = buf.sbumpc();
    if (Traits::eq_int_type(c, Traits::eof())) {
      in.setstate(line.empty() ? std::ios::eofbit | std::ios::failbit : std::ios::eofbit);
      return !line.empty();
    }
    if (c == '\n') return true;
    if (c == '\r') {
      if (Traits::eq_int_type(buf.sgetc(), Traits::to_int_type('\n'))) buf.sbumpc();
      return true;
    }
    line.push_back(Traits::to_char_type(c));
  }
}

bool NextLine(std::string_view text, std::size_t& pos, std::string_view& line, bool* ended) {
  if (pos >= text.size()) return false;
  const std::size_t end = text.find_first_of("\r\n", pos);
  line = text.substr(pos, end == std::string_view::npos ? std::string_view::npos : end - pos);
  if (ended != nullptr) *ended = end != std::string_view::npos;
  if (end == std::string_view::npos) {
    pos = text.size();
  } else {
    pos = end + (text[end] == '\r' && end + 1 < text.size() && text[end + 1] == '\n' ? 2 : 1);
  }
  return true;
}

bool SignificantLines::Next(std::string_view& text) {
  while (ReadLine(in_, buffer_)) {
    ++line_;
    if (line_ == 1 && buffer_.rfind("\xEF\xBB\xBF", 0) == 0) buffer_.erase(0, 3);
    text = Trim(buffer_);
    if (!text.empty() && text.front() != '#') return true;
  }
  return false;
}

std::string FormatShortest(double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

}  // namespace velbench::io
