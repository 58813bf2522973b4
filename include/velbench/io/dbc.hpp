// SPDX-License-Identifier: Apache-2.0
#pragma once
// CAN databases in Vector's DBC format: the subset bench engineers write by hand and CANdb++ or
// cantools export.
//
//   BO_ <id> <name>: <dlc> <sender>
//    SG_ <name> [M|m<n>] : <start>|<length>@<0|1><+|-> (<factor>,<offset>) [<min>|<max>] "<unit>" <receivers>
//
// Every other statement (VERSION, NS_, BS_, BU_, CM_, BA_DEF_, BA_, VAL_, ...) is skipped, also
// when one of its strings runs over several lines (CM_ comments do). Two exceptions, because
// ignoring them would silently decode wrong values:
//   SIG_VALTYPE_ (IEEE float/double signals) is rejected;
//   the CANdb++ pseudo message VECTOR__INDEPENDENT_SIG_MSG (signals attached to no message) is
//   skipped with its signals, not loaded as a 0-byte message.
// A SG_ belongs to the BO_ above it; a blank line does not end the message, any other statement
// does. Lines end in \n, \r\n or a lone \r.
//
// Ids: bit 31 of the DBC id marks a 29-bit (extended) id. Messages store the bare 29-bit id and
// the flag, as CanFrame does.
//
// Bits as numbered in the DBC file: bit b is bit b%8 (0 = least significant) of byte b/8.
//   Intel (@1, little-endian): the start bit is the signal's least significant bit; the signal
//     runs towards higher bits and on into the next byte.
//   Motorola (@0, big-endian): the start bit is the signal's most significant bit; the signal
//     runs towards lower bits and continues at bit 7 of the next byte.
// physical = raw * factor + offset, raw in two's complement for '-' (signed) signals; a factor
// and offset whose physical value overflows a double anywhere in the raw range are an error.
//
// Usage:
//   DbcDatabase db = LoadDbc(ConfigPath("can/velbench.dbc"));   // throws DbcError (file, line)
//   const DbcMessage* msg = db.FindMessage("VCU_Pedal");         // nullptr when absent
//   const DbcSignal* pedal = msg->FindSignal("AccelPedal");
//   // in the loop: no allocation, no exception; NaN if the frame is too short for the signal
//   double pct = pedal->Decode(frame.data.data(), frame.len);
//   std::array<uint8_t, 8> out{};
//   pedal->Encode(42.0, out.data());                             // rounds, clamps to the raw range

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace velbench::io {

class DbcError : public std::runtime_error {
 public:
  DbcError(const std::string& file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 0 when the problem is not on one line

 private:
  std::string file_;
  int line_;
};

enum class ByteOrder { kIntel, kMotorola };

struct DbcSignal {
  std::string name;
  int start_bit = 0;  ///< as written in the DBC (see the bit numbering above)
  int length = 1;     ///< bits, 1..64
  ByteOrder byte_order = ByteOrder::kIntel;
  bool is_signed = false;
  double factor = 1.0;
  double offset = 0.0;
  double minimum = 0.0;  ///< the DBC's [min|max]; informative, Encode does not clamp to it
  double maximum = 0.0;
  std::string unit;
  std::vector<std::string> receivers;
  bool is_multiplexor = false;  ///< 'M' (also 'm<n>M', extended multiplexing)
  int multiplexer_value = -1;   ///< 'm<n>': sent only while the multiplexor equals n; -1 otherwise
  int line = 0;                 ///< line of the SG_ in the DBC file

  /// The shortest payload, in bytes, that holds the signal.
  std::size_t BytesNeeded() const;
  /// Physical value from a payload of `len` bytes; NaN when `len` < BytesNeeded(). A double
  /// holds raw values exactly up to 53 bits; longer signals decode to the nearest double.
  double Decode(const uint8_t* data, std::size_t len) const;
  /// Writes round((value - offset) / factor), clamped to the raw range of the signal's bits
  /// (NaN writes raw 0), into the signal's bits of `data`; the other bits are left as they are.
  /// `data` must hold at least BytesNeeded() bytes (the message's DLC always does).
  void Encode(double value, uint8_t* data) const;
  /// The definition as the DBC writes it after the name, for messages that blame a decoded value
  /// on it: "0|16@1+ (0.1,0) [0|100] \"%\"".
  std::string Definition() const;
};

struct DbcMessage {
  uint32_t id = 0;  ///< 11-bit or 29-bit, without the DBC's bit 31
  bool extended = false;
  std::string name;
  uint8_t dlc = 0;  ///< bytes, 0..64 (CAN FD databases go beyond 8)
  std::string sender;
  std::vector<DbcSignal> signals;  ///< in file order
  int line = 0;                    ///< line of the BO_ in the DBC file

  const DbcSignal* FindSignal(std::string_view name) const;  ///< nullptr when absent
};

struct DbcDatabase {
  std::string source;                ///< the file it was read from
  std::vector<DbcMessage> messages;  ///< in file order

  // Linear searches: databases hold tens to hundreds of messages, and a loop looks its messages
  // and signals up once, before it starts, and keeps the pointers.
  const DbcMessage* FindMessage(std::string_view name) const;  ///< nullptr when absent
  const DbcMessage* FindMessageById(uint32_t id, bool extended = false) const;
};

/// Reads a DBC file. Throws DbcError with the file and line of the first problem.
DbcDatabase LoadDbc(const std::string& path);
/// The same for DBC text held in memory; `source` names it in errors.
DbcDatabase ParseDbc(std::string_view text, const std::string& source = "<dbc text>");

}  // namespace velbench::io
