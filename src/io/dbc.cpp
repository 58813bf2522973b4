// SPDX-License-Identifier: Apache-2.0
#include "velbench/io/dbc.hpp"
#include "velbench/io/text_fields.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

namespace velbench::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kBoSyntax = "BO_ <id> <name>: <dlc> <sender>";
constexpr const char* kSgSyntax =
    "SG_ <name> [M|m<n>] : <start>|<length>@<0|1><+|-> (<factor>,<offset>) [<min>|<max>] \"<unit>\" "
    "<receivers>";

// CANdb++ parks signals that belong to no message in this pseudo message (id 0xC0000000, DLC 0).
constexpr std::string_view kIndependentSignals = "VECTOR__INDEPENDENT_SIG_MSG";

constexpr uint64_t kExtendedFlag = 0x80000000u;
constexpr uint32_t kMaxStandardId = 0x7FFu;
constexpr uint32_t kMaxExtendedId = 0x1FFFFFFFu;
constexpr int kMaxDlc = 64;

std::string Hex(uint64_t x) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(x));
  return buf;
}

bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

// A left-to-right reader over one statement; every read skips the blanks before it.
class Cursor {
 public:
  explicit Cursor(std::string_view s) : s_(s) {}

  void SkipSpace() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  bool AtEnd() {
    SkipSpace();
    return pos_ >= s_.size();
  }
  char Peek() {
    SkipSpace();
    return pos_ < s_.size() ? s_[pos_] : '\0';
  }
  bool Eat(char c) {
    if (Peek() != c) return false;
    ++pos_;
    return true;
  }
  std::string_view Ident() {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && IsIdentChar(s_[pos_])) ++pos_;
    return s_.substr(start, pos_ - start);
  }
  bool Unsigned(uint64_t& out) {
    SkipSpace();
    const std::size_t start = pos_;
    while (pos_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[pos_])) != 0) ++pos_;
    const auto res = std::from_chars(s_.data() + start, s_.data() + pos_, out);
    return pos_ > start && res.ec == std::errc();
  }
  // A decimal number such as 0.1, -40, 1E-005 or +3; the whole token must be the number.
  bool Number(double& out) {
    SkipSpace();
    std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[pos_])) != 0 ||
                                std::string_view(".eE+-").find(s_[pos_]) != std::string_view::npos)) {
      ++pos_;
    }
    if (pos_ - start > 1 && s_[start] == '+') ++start;  // from_chars takes no '+'
    const auto res = std::from_chars(s_.data() + start, s_.data() + pos_, out);
    return pos_ > start && res.ec == std::errc() && res.ptr == s_.data() + pos_ && std::isfinite(out);
  }
  // "text" with \" and \\ escapes; false if the string does not close on this line.
  bool Quoted(std::string& out) {
    if (!Eat('"')) return false;
    out.clear();
    while (pos_ < s_.size()) {
      const char c = s_[pos_++];
      if (c == '"') return true;
      if (c == '\\' && pos_ < s_.size()) {
        out.push_back(s_[pos_++]);
      } else {
        out.push_back(c);
      }
    }
    return false;
  }
  std::string_view Rest() {
    SkipSpace();
    return s_.substr(pos_);
  }
  /// What is left, shortened, for "got '...'" in messages.
  std::string Got() {
    const std::string_view r = Rest();
    if (r.empty()) return "the end of the line";
    return Quote(r, 24);
  }

 private:
  std::string_view s_;
  std::size_t pos_ = 0;
};

// Whether a string is still open at the end of `line`, given whether one was open at its start.
// Skipped statements are only scanned this far: enough to know that the next line belongs to a
// CM_ comment, not to the next statement.
bool EndsInsideString(std::string_view line, bool inside) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (inside && line[i] == '\\') {
      ++i;  // an escaped character, possibly a quote
    } else if (line[i] == '"') {
      inside = !inside;
    }
  }
  return inside;
}

int MotorolaMsbPosition(int start_bit) { return (start_bit / 8) * 8 + (7 - start_bit % 8); }

bool ValidShape(const DbcSignal& s) { return s.length >= 1 && s.length <= 64 && s.start_bit >= 0; }

// `take` low bits set, take 0..8.
unsigned ByteMask(int take) { return (1u << take) - 1u; }

uint64_t Mask64(int length) { return length >= 64 ? ~uint64_t{0} : (uint64_t{1} << length) - 1u; }

// Byte-wise rather than bit-wise: at most 9 iterations for a 64-bit signal, and no allocation.
uint64_t ReadIntel(const uint8_t* data, int start, int length) {
  uint64_t raw = 0;
  int got = 0;
  int bit = start;
  while (got < length) {
    const int off = bit % 8;
    const int take = std::min(8 - off, length - got);
    const uint64_t chunk = (static_cast<unsigned>(data[bit / 8]) >> off) & ByteMask(take);
    raw |= chunk << got;
    got += take;
    bit += take;
  }
  return raw;
}

// Motorola in "MSB-first position" terms: position p is bit 7 - p%8 of byte p/8, so a signal
// occupies the consecutive positions msb .. msb+length-1, most significant first.
uint64_t ReadMotorola(const uint8_t* data, int start, int length) {
  uint64_t raw = 0;
  int pos = MotorolaMsbPosition(start);
  int left = length;
  while (left > 0) {
    const int avail = 8 - pos % 8;
    const int take = std::min(avail, left);
    const uint64_t chunk = (static_cast<unsigned>(data[pos / 8]) >> (avail - take)) & ByteMask(take);
    raw = (raw << take) | chunk;
    left -= take;
    pos += take;
  }
  return raw;
}

void WriteIntel(uint8_t* data, int start, int length, uint64_t raw) {
  int done = 0;
  int bit = start;
  while (done < length) {
    const int off = bit % 8;
    const int take = std::min(8 - off, length - done);
    const unsigned mask = ByteMask(take) << off;
    const unsigned chunk = static_cast<unsigned>((raw >> done) & ByteMask(take)) << off;
    uint8_t& byte = data[bit / 8];
    byte = static_cast<uint8_t>((byte & ~mask) | chunk);
    done += take;
    bit += take;
  }
}

void WriteMotorola(uint8_t* data, int start, int length, uint64_t raw) {
  int pos = MotorolaMsbPosition(start);
  int left = length;
  while (left > 0) {
    const int avail = 8 - pos % 8;
    const int take = std::min(avail, left);
    const int shift = avail - take;
    const unsigned mask = ByteMask(take) << shift;
    const unsigned chunk = static_cast<unsigned>((raw >> (left - take)) & ByteMask(take)) << shift;
    uint8_t& byte = data[pos / 8];
    byte = static_cast<uint8_t>((byte & ~mask) | chunk);
    left -= take;
    pos += take;
  }
}

std::string JoinNames(const std::vector<DbcSignal>& signals) {
  std::string out;
  for (const auto& s : signals) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

class Parser {
 public:
  explicit Parser(const std::string& source) { db_.source = source; }

  void Line(std::string_view raw_line) {
    ++line_no_;
    if (line_no_ == 1 && raw_line.substr(0, 3) == "\xEF\xBB\xBF") raw_line.remove_prefix(3);  // BOM
    if (in_string_) {
      in_string_ = EndsInsideString(raw_line, true);
      return;
    }
    const std::string_view text = Trim(raw_line);
    if (text.empty() || text.substr(0, 2) == "//") return;

    std::size_t end = 0;
    while (end < text.size() && IsIdentChar(text[end])) ++end;
    const std::string_view keyword = text.substr(0, end);
    if (keyword == "BO_") {
      Message(text);
    } else if (keyword == "SG_") {
      Signal(text);
    } else {
      // Any other statement ends the message's signal list.
      current_ = -1;
      skipping_ = false;
      // Inside NS_ the keyword stands alone on its line; only the statement has arguments.
      if (keyword == "SIG_VALTYPE_" && !Trim(text.substr(end)).empty()) {
        throw Error(
            "SIG_VALTYPE_ (IEEE float or double signals) is not supported: the signal would "
            "decode as an integer");
      }
      in_string_ = EndsInsideString(text, false);
      if (in_string_) open_string_line_ = line_no_;
    }
  }

  DbcDatabase Finish() {
    if (in_string_) {
      throw DbcError(db_.source, open_string_line_, "a string opened here is not closed before the end of the file");
    }
    return std::move(db_);
  }

 private:
  DbcError Error(const std::string& message) const { return DbcError(db_.source, line_no_, message); }

  void Message(std::string_view text) {
    current_ = -1;
    skipping_ = false;
    Cursor c(text);
    (void)c.Ident();  // BO_
    auto malformed = [&](const std::string& what) {
      return Error("malformed BO_: " + what + "; expected " + kBoSyntax);
    };
    uint64_t dbc_id = 0;
    if (!c.Unsigned(dbc_id)) throw malformed("expected a decimal id, got " + c.Got());
    const std::string_view name = c.Ident();
    if (name.empty() || std::isdigit(static_cast<unsigned char>(name.front())) != 0) {
      throw malformed("expected the message name, got " + c.Got());
    }
    if (!c.Eat(':')) throw malformed("expected ':' after the name '" + std::string(name) + "', got " + c.Got());
    uint64_t dlc = 0;
    if (!c.Unsigned(dlc)) throw malformed("expected the length in bytes (DLC), got " + c.Got());
    const std::string_view sender = c.Ident();
    if (!c.AtEnd()) throw malformed("unexpected " + c.Got() + " after the sender");

    if (name == kIndependentSignals) {
      skipping_ = true;
      return;
    }
    if (dbc_id > 0xFFFFFFFFu) throw malformed("id " + std::to_string(dbc_id) + " does not fit in 32 bits");
    const bool extended = (dbc_id & kExtendedFlag) != 0;
    const auto id = static_cast<uint32_t>(dbc_id & ~kExtendedFlag);
    if (extended && id > kMaxExtendedId) {
      throw malformed("id " + Hex(dbc_id) + " sets bits 29-30; an extended id has 29 bits plus bit 31");
    }
    if (!extended && id > kMaxStandardId) {
      throw malformed("id " + Hex(id) + " needs 29 bits but bit 31 (extended) is not set; write " +
                      std::to_string(dbc_id | kExtendedFlag) + " for the extended id " + Hex(id));
    }
    if (dlc > kMaxDlc) throw malformed("DLC " + std::to_string(dlc) + " is more than 64 bytes");
    for (const auto& m : db_.messages) {
      if (m.name == name) {
        throw Error("duplicate message name '" + m.name + "' (first defined on line " + std::to_string(m.line) + ")");
      }
      if (m.id == id && m.extended == extended) {
        throw Error("duplicate message id " + Hex(id) + ": '" + std::string(name) + "' and '" + m.name + "' (line " +
                    std::to_string(m.line) + ")");
      }
    }
    DbcMessage m;
    m.id = id;
    m.extended = extended;
    m.name = std::string(name);
    m.dlc = static_cast<uint8_t>(dlc);
    m.sender = std::string(sender);
    m.line = line_no_;
    db_.messages.push_back(std::move(m));
    current_ = static_cast<int>(db_.messages.size()) - 1;
  }

  // The fields of an SG_ line that are checked against its message once the line is read.
  struct SignalLayout {
    uint64_t start = 0, length = 0;
    char order = 0, sign = 0;
  };

  DbcError MalformedSignal(const DbcMessage& msg, const std::string& what) const {
    return Error("malformed SG_ in message '" + msg.name + "': " + what + "; expected " + kSgSyntax);
  }

  // The multiplexer indicator after the name: M (the multiplexor), m<n> or m<n>M.
  void ReadMultiplexIndicator(const DbcMessage& msg, Cursor& c, DbcSignal& s) const {
    const std::string mux(c.Ident());
    if (mux == "M") {
      s.is_multiplexor = true;
    } else if (mux.size() >= 2 && mux[0] == 'm') {
      std::size_t digits_end = 1;
      while (digits_end < mux.size() && std::isdigit(static_cast<unsigned char>(mux[digits_end])) != 0) {
        ++digits_end;
      }
      const auto res = std::from_chars(mux.data() + 1, mux.data() + digits_end, s.multiplexer_value);
      const std::string_view tail = std::string_view(mux).substr(digits_end);
      if (digits_end == 1 || res.ec != std::errc() || !(tail.empty() || tail == "M")) {
        throw MalformedSignal(msg, "multiplexer indicator '" + mux + "' is neither M nor m<n>");
      }
      s.is_multiplexor = tail == "M";
    } else {
      throw MalformedSignal(msg, "expected ':' or a multiplexer indicator (M, m<n>) after the name, got " +
                                     (mux.empty() ? c.Got() : "'" + mux + "'"));
    }
  }

  // ": start|length@order sign (factor,offset) [min|max] "unit"" into `s` (the layout returned).
  SignalLayout ReadSignalFields(const DbcMessage& msg, Cursor& c, DbcSignal& s) const {
    auto malformed = [&](const std::string& what) { return MalformedSignal(msg, what); };
    SignalLayout l;
    if (!c.Eat(':')) throw malformed("expected ':' after '" + s.name + "', got " + c.Got());
    if (!c.Unsigned(l.start)) throw malformed("expected the start bit, got " + c.Got());
    if (!c.Eat('|')) throw malformed("expected '|' after the start bit, got " + c.Got());
    if (!c.Unsigned(l.length)) throw malformed("expected the length in bits, got " + c.Got());
    if (!c.Eat('@')) throw malformed("expected '@' after the length, got " + c.Got());
    l.order = c.Peek();
    if (l.order != '0' && l.order != '1') {
      throw malformed("expected the byte order @0 (Motorola) or @1 (Intel), got " + c.Got());
    }
    (void)c.Eat(l.order);
    l.sign = c.Peek();
    if (l.sign != '+' && l.sign != '-') throw malformed("expected '+' (unsigned) or '-' (signed), got " + c.Got());
    (void)c.Eat(l.sign);
    if (!c.Eat('(')) throw malformed("expected '(<factor>,<offset>)', got " + c.Got());
    if (!c.Number(s.factor)) throw malformed("expected the factor, got " + c.Got());
    if (!c.Eat(',')) throw malformed("expected ',' after the factor, got " + c.Got());
    if (!c.Number(s.offset)) throw malformed("expected the offset, got " + c.Got());
    if (!c.Eat(')')) throw malformed("expected ')' after the offset, got " + c.Got());
    if (!c.Eat('[')) throw malformed("expected '[<min>|<max>]', got " + c.Got());
    if (!c.Number(s.minimum)) throw malformed("expected the minimum, got " + c.Got());
    if (!c.Eat('|')) throw malformed("expected '|' after the minimum, got " + c.Got());
    if (!c.Number(s.maximum)) throw malformed("expected the maximum, got " + c.Got());
    if (!c.Eat(']')) throw malformed("expected ']' after the maximum, got " + c.Got());
    if (!c.Quoted(s.unit)) throw malformed("expected the unit as a closed \"string\", got " + c.Got());
    return l;
  }

  // Receivers are comma separated in the standard; hand-written files also use blanks.
  static void ReadReceivers(std::string_view rest, DbcSignal& s) {
    while (!rest.empty()) {
      const auto sep = rest.find_first_of(", \t");
      const std::string_view node = rest.substr(0, sep);
      if (!node.empty()) s.receivers.emplace_back(node);
      if (sep == std::string_view::npos) break;
      rest.remove_prefix(sep + 1);
    }
  }

  // The layout against the message: length, factor, start bit and bytes within the DLC, unique name.
  void PlaceSignal(const DbcMessage& msg, const SignalLayout& l, DbcSignal& s) const {
    if (l.length < 1 || l.length > 64)
      throw MalformedSignal(msg, "length " + std::to_string(l.length) + " is not 1..64 bits");
    if (s.factor == 0.0) throw MalformedSignal(msg, "factor 0 would map every raw value to the offset");
    const uint64_t bits = 8u * msg.dlc;
    if (l.start >= bits) {
      throw Error("signal '" + s.name + "': start bit " + std::to_string(l.start) + " is outside the " +
                  std::to_string(msg.dlc) + "-byte message '" + msg.name + "'");
    }
    s.start_bit = static_cast<int>(l.start);
    s.length = static_cast<int>(l.length);
    s.byte_order = l.order == '1' ? ByteOrder::kIntel : ByteOrder::kMotorola;
    s.is_signed = l.sign == '-';
    CheckPhysicalRange(msg, s);
    if (s.BytesNeeded() > msg.dlc) {
      throw Error("signal '" + s.name + "' (" + std::to_string(s.length) + " bits from bit " +
                  std::to_string(s.start_bit) + (s.byte_order == ByteOrder::kIntel ? ", Intel" : ", Motorola") +
                  ") needs " + std::to_string(s.BytesNeeded()) + " bytes but message '" + msg.name + "' has DLC " +
                  std::to_string(msg.dlc));
    }
    if (msg.FindSignal(s.name) != nullptr) {
      throw Error("duplicate signal name '" + s.name + "' in message '" + msg.name + "' (first on line " +
                  std::to_string(msg.FindSignal(s.name)->line) + "; it has " + JoinNames(msg.signals) + ")");
    }
  }

  // Decode gives raw * factor + offset: at both ends of the raw range it must be a finite double
  // (a factor of 1e300 on a 16-bit signal would decode to inf, and inf - inf to NaN downstream).
  void CheckPhysicalRange(const DbcMessage& msg, const DbcSignal& s) const {
    const double raw_min = s.is_signed ? -std::ldexp(1.0, s.length - 1) : 0.0;
    const double raw_max = s.is_signed ? std::ldexp(1.0, s.length - 1) - 1.0 : std::ldexp(1.0, s.length) - 1.0;
    for (const double raw : {raw_min, raw_max}) {
      if (!std::isfinite(raw * s.factor + s.offset)) {
        throw MalformedSignal(msg, "factor " + FormatShortest(s.factor) + " and offset " + FormatShortest(s.offset) +
                                       " overflow a double at the raw value " + FormatShortest(raw) + " of its " +
                                       std::to_string(s.length) + " bits");
      }
    }
  }

  void Signal(std::string_view text) {
    if (skipping_) return;
    if (current_ < 0) {
      throw Error(
          "SG_ outside a message: a signal must follow its BO_ line (or another of the message's "
          "SG_ lines)");
    }
    DbcMessage& msg = db_.messages[static_cast<std::size_t>(current_)];
    Cursor c(text);
    (void)c.Ident();  // SG_
    DbcSignal s;
    s.line = line_no_;
    s.name = std::string(c.Ident());
    if (s.name.empty() || std::isdigit(static_cast<unsigned char>(s.name.front())) != 0) {
      throw MalformedSignal(msg, "expected the signal name, got " + c.Got());
    }
    if (c.Peek() != ':') ReadMultiplexIndicator(msg, c, s);
    const SignalLayout layout = ReadSignalFields(msg, c, s);
    ReadReceivers(c.Rest(), s);
    PlaceSignal(msg, layout, s);
    msg.signals.push_back(std::move(s));
  }

  DbcDatabase db_;
  int line_no_ = 0;
  int current_ = -1;          ///< index of the message whose SG_ lines may follow; -1: none
  bool skipping_ = false;     ///< inside VECTOR__INDEPENDENT_SIG_MSG
  bool in_string_ = false;    ///< a skipped statement's string runs on into the next line
  int open_string_line_ = 0;  ///< where that string opened, for the error at the end of the file
};

}  // namespace

DbcError::DbcError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(ErrorText(file, line, message)), file_(file), line_(line) {}

std::size_t DbcSignal::BytesNeeded() const {
  if (!ValidShape(*this)) return std::numeric_limits<std::size_t>::max();
  const int last =
      byte_order == ByteOrder::kIntel ? start_bit + length - 1 : MotorolaMsbPosition(start_bit) + length - 1;
  return static_cast<std::size_t>(last) / 8 + 1;  // last >= 0: ValidShape
}

double DbcSignal::Decode(const uint8_t* data, std::size_t len) const {
  if (len < BytesNeeded()) return std::numeric_limits<double>::quiet_NaN();
  uint64_t raw =
      byte_order == ByteOrder::kIntel ? ReadIntel(data, start_bit, length) : ReadMotorola(data, start_bit, length);
  double r = 0.0;
  if (is_signed) {
    if (length < 64 && ((raw >> (length - 1)) & 1u) != 0) raw |= ~uint64_t{0} << length;  // sign-extend
    r = static_cast<double>(static_cast<int64_t>(raw));
  } else {
    r = static_cast<double>(raw);
  }
  return r * factor + offset;
}

void DbcSignal::Encode(double value, uint8_t* data) const {
  if (!ValidShape(*this)) return;
  const double x = std::round((value - offset) / factor);
  uint64_t raw = 0;
  // Compared as doubles before converting: converting an out-of-range double to an integer is
  // undefined. 2^n is exact in a double, so the bounds are exact for every length up to 64.
  if (std::isnan(x)) {
    raw = 0;
  } else if (is_signed) {
    const double half = std::ldexp(1.0, length - 1);
    int64_t s = 0;
    if (x < -half) {
      s = length == 64 ? std::numeric_limits<int64_t>::min() : -(int64_t{1} << (length - 1));
    } else if (x >= half) {
      s = length == 64 ? std::numeric_limits<int64_t>::max() : (int64_t{1} << (length - 1)) - 1;
    } else {
      s = static_cast<int64_t>(x);
    }
    raw = static_cast<uint64_t>(s) & Mask64(length);
  } else if (x >= std::ldexp(1.0, length)) {
    raw = Mask64(length);
  } else if (x > 0.0) {
    raw = static_cast<uint64_t>(x);
  }
  if (byte_order == ByteOrder::kIntel) {
    WriteIntel(data, start_bit, length, raw);
  } else {
    WriteMotorola(data, start_bit, length, raw);
  }
}

std::string DbcSignal::Definition() const {
  return std::to_string(start_bit) + "|" + std::to_string(length) + "@" +
         (byte_order == ByteOrder::kIntel ? "1" : "0") + (is_signed ? "-" : "+") + " (" + FormatShortest(factor) + "," +
         FormatShortest(offset) + ") [" + FormatShortest(minimum) + "|" + FormatShortest(maximum) + "] \"" + unit +
         "\"";
}

const DbcSignal* DbcMessage::FindSignal(std::string_view signal_name) const {
  for (const auto& s : signals) {
    if (s.name == signal_name) return &s;
  }
  return nullptr;
}

const DbcMessage* DbcDatabase::FindMessage(std::string_view message_name) const {
  for (const auto& m : messages) {
    if (m.name == message_name) return &m;
  }
  return nullptr;
}

const DbcMessage* DbcDatabase::FindMessageById(uint32_t id, bool extended) const {
  for (const auto& m : messages) {
    if (m.id == id && m.extended == extended) return &m;
  }
  return nullptr;
}

DbcDatabase ParseDbc(std::string_view text, const std::string& source) {
  Parser p(source);
  std::string_view line;
  for (std::size_t pos = 0; NextLine(text, pos, line);) p.Line(line);
  return p.Finish();
}

DbcDatabase LoadDbc(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw DbcError(path, 0, "no such file");
  if (fs::is_directory(path, ec)) throw DbcError(path, 0, "is a directory, not a DBC file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DbcError(path, 0, "cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw DbcError(path, 0, "read error");
  return ParseDbc(text.str(), path);
}

}  // namespace velbench::io
