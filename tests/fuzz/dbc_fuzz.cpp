// SPDX-License-Identifier: Apache-2.0
// Fuzz target: DBC text (io::ParseDbc, what LoadDbc parses: `--dbc FILE`, the bench and daemon
// configuration's CAN database). Errors are io::DbcError. A database read is used as the program
// uses it (io/dbc.hpp): every message looked up by name and id, every signal by name, decoded from
// and encoded into a frame of the message's DLC; the promises checked: unique names and ids,
// signals inside their DLC, Decode NaN exactly when the frame is too short, Encode writing the
// signal's bits only and (factor 1, offset 0, up to 53 bits) decoding back to what was written.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "fuzz_support.hpp"
#include "velbench/io/dbc.hpp"

namespace {

using velbench::fuzz::Require;
namespace io = velbench::io;

constexpr std::size_t kMaxFrame = 64;

// A frame filled from the input's bytes (so the fuzzer steers the payload as well).
std::array<std::uint8_t, kMaxFrame> Payload(const std::uint8_t* data, std::size_t size, std::size_t seed) {
  std::array<std::uint8_t, kMaxFrame> frame{};
  for (std::size_t i = 0; i < frame.size(); ++i) {
    frame[i] = size == 0 ? static_cast<std::uint8_t>(i * 37u) : data[(seed + i) % size];
  }
  return frame;
}

void CheckSignal(const io::DbcMessage& msg, const io::DbcSignal& s, const std::array<std::uint8_t, kMaxFrame>& frame) {
  Require(msg.FindSignal(s.name) == &s, "FindSignal finds each signal (names unique)");
  Require(s.length >= 1 && s.length <= 64 && s.start_bit >= 0, "length 1..64, start bit >= 0");
  const std::size_t need = s.BytesNeeded();
  Require(need >= 1 && need <= msg.dlc, "the signal fits the message's DLC");
  Require(std::isnan(s.Decode(frame.data(), need - 1)), "Decode of a short frame is NaN");
  const double value = s.Decode(frame.data(), msg.dlc);
  Require(std::isfinite(value), "Decode of a full frame is a finite number");
  (void)s.Definition();

  // Encode over the payload changes only the bytes the signal needs, and only its bits.
  std::array<std::uint8_t, kMaxFrame> out = frame;
  s.Encode(value, out.data());
  Require(std::equal(out.begin() + static_cast<std::ptrdiff_t>(need), out.end(),
                     frame.begin() + static_cast<std::ptrdiff_t>(need)),
          "Encode writes within BytesNeeded()");
  std::array<std::uint8_t, kMaxFrame> ones{};
  ones.fill(0xFF);
  s.Encode(0.0, ones.data());
  std::array<std::uint8_t, kMaxFrame> zeros{};
  s.Encode(0.0, zeros.data());
  int differing_bits = 0;  // the signal's bits are equal in both, every other bit differs
  for (std::size_t i = 0; i < kMaxFrame; ++i)
    differing_bits += std::popcount(static_cast<std::uint8_t>(ones[i] ^ zeros[i]));
  Require(differing_bits == static_cast<int>(8 * kMaxFrame) - s.length, "Encode writes the signal's bits only");
  std::array<std::uint8_t, kMaxFrame> clean = ones;
  s.Encode(std::nan(""), clean.data());
  Require(s.Decode(clean.data(), msg.dlc) == s.offset, "NaN encodes raw 0");
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {value, -value, 1e300, -1e300, inf, -inf, s.minimum, s.maximum}) {
    s.Encode(v, out.data());  // clamps: no undefined conversion for any double
  }
  if (s.factor == 1.0 && s.offset == 0.0 && s.length <= 53) {
    std::array<std::uint8_t, kMaxFrame> back{};
    s.Encode(value, back.data());
    Require(s.Decode(back.data(), msg.dlc) == value, "an exact raw value encodes and decodes back");
  }
}

void CheckDatabase(const io::DbcDatabase& db, const std::uint8_t* data, std::size_t size) {
  for (std::size_t m = 0; m < db.messages.size(); ++m) {
    const io::DbcMessage& msg = db.messages[m];
    Require(db.FindMessage(msg.name) == &msg, "FindMessage finds each message (names unique)");
    Require(db.FindMessageById(msg.id, msg.extended) == &msg, "FindMessageById finds each message (ids unique)");
    Require(msg.id <= (msg.extended ? 0x1FFFFFFFu : 0x7FFu), "11-bit or 29-bit id");
    Require(msg.dlc <= kMaxFrame, "DLC <= 64");
    const std::array<std::uint8_t, kMaxFrame> frame = Payload(data, size, m * 131u);
    for (const io::DbcSignal& s : msg.signals) CheckSignal(msg, s, frame);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const io::DbcDatabase db = io::ParseDbc(velbench::fuzz::AsText(data, size), "fuzz.dbc");
    CheckDatabase(db, data, size);
  } catch (const io::DbcError&) {
    // the located error a user sees
  }
  return 0;
}
