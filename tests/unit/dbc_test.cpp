// SPDX-License-Identifier: Apache-2.0
// DBC: the shipped database loads as written, Intel and Motorola signals decode and encode as
// a bit-by-bit reference of the DBC numbering says (signed, odd start bits, up to 64 bits),
// decoding does not allocate, and every malformed file is rejected with its line.
#include "velbench/io/dbc.hpp"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

// Counting operator new (tests/unit/counting_new.hpp): the paths under test must not allocate.
#include "counting_new.hpp"

namespace velbench::io {
namespace {

std::string SourcePath(const std::string& relative) { return std::string(VELBENCH_SOURCE_DIR) + "/" + relative; }

// --- Reference: the DBC bit numbering walked one bit at a time --------------------------------

// The bits of a signal, most significant first. Intel: start is the LSB, the signal runs up.
// Motorola: start is the MSB; within a byte it runs down, and after bit 0 of a byte it continues
// at bit 7 of the next byte (DBC bit b+15).
std::vector<int> SignalBits(int start, int length, ByteOrder order) {
  std::vector<int> msb_first;
  if (order == ByteOrder::kIntel) {
    for (int i = length - 1; i >= 0; --i) {
      msb_first.push_back(start + i);
    }
  } else {
    int b = start;
    for (int i = 0; i < length; ++i) {
      msb_first.push_back(b);
      b = (b % 8 == 0) ? b + 15 : b - 1;
    }
  }
  return msb_first;
}

uint64_t ReferenceRaw(const uint8_t* data, const std::vector<int>& bits) {
  uint64_t raw = 0;
  for (const int b : bits) {
    raw = (raw << 1) | ((data[b / 8] >> (b % 8)) & 1u);
  }
  return raw;
}

double ReferenceDecode(const DbcSignal& s, const uint8_t* data) {
  const uint64_t raw = ReferenceRaw(data, SignalBits(s.start_bit, s.length, s.byte_order));
  if (!s.is_signed) {
    return static_cast<double>(raw) * s.factor + s.offset;
  }
  // Two's complement by moving the sign bit to bit 63 and shifting back (arithmetic in C++20).
  const int unused = 64 - s.length;
  const int64_t value = static_cast<int64_t>(raw << unused) >> unused;
  return static_cast<double>(value) * s.factor + s.offset;
}

DbcSignal MakeSignal(int start, int length, ByteOrder order, bool is_signed, double factor = 1.0, double offset = 0.0) {
  DbcSignal s;
  s.name = "S";
  s.start_bit = start;
  s.length = length;
  s.byte_order = order;
  s.is_signed = is_signed;
  s.factor = factor;
  s.offset = offset;
  return s;
}

// Expects ParseDbc(text) to throw a DbcError on `line` whose message contains every part.
void ExpectDbcError(const std::string& text, int line, const std::vector<std::string>& parts) {
  try {
    (void)ParseDbc(text, "test.dbc");
    ADD_FAILURE() << "expected DbcError for:\n" << text;
  } catch (const DbcError& e) {
    EXPECT_EQ(e.file(), "test.dbc");
    EXPECT_EQ(e.line(), line) << e.what();
    // Built with append: GCC 12 reports a false -Wrestrict on "literal" + std::to_string(...).
    const std::string prefix = std::string("test.dbc").append(line > 0 ? ":" + std::to_string(line) : "").append(": ");
    EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    for (const auto& p : parts) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << p << " in " << e.what();
    }
  }
}

// --- The shipped database ----------------------------------------------------------------------

TEST(DbcTest, ShippedDatabaseHasTheBenchMessages) {
  const DbcDatabase db = LoadDbc(SourcePath("config/can/velbench.dbc"));
  EXPECT_EQ(db.source, SourcePath("config/can/velbench.dbc"));
  ASSERT_EQ(db.messages.size(), 4u);

  const DbcMessage* pedal = db.FindMessage("VCU_Pedal");
  ASSERT_NE(pedal, nullptr);
  EXPECT_EQ(pedal->id, 0x100u);
  EXPECT_FALSE(pedal->extended);
  EXPECT_EQ(pedal->dlc, 8);
  EXPECT_EQ(pedal->sender, "VCU");
  EXPECT_EQ(db.FindMessageById(0x100), pedal);
  const DbcSignal* accel = pedal->FindSignal("AccelPedal");
  ASSERT_NE(accel, nullptr);
  EXPECT_EQ(accel->start_bit, 0);
  EXPECT_EQ(accel->length, 16);
  EXPECT_EQ(accel->byte_order, ByteOrder::kIntel);
  EXPECT_FALSE(accel->is_signed);
  EXPECT_DOUBLE_EQ(accel->factor, 0.1);
  EXPECT_DOUBLE_EQ(accel->maximum, 100.0);
  EXPECT_EQ(accel->unit, "%");
  EXPECT_EQ(accel->receivers, (std::vector<std::string>{"BENCH"}));
  ASSERT_NE(pedal->FindSignal("BrakePedal"), nullptr);
  ASSERT_NE(pedal->FindSignal("PedalCounter"), nullptr);
  EXPECT_EQ(pedal->FindSignal("PedalCounter")->length, 4);
  EXPECT_EQ(pedal->FindSignal("accelpedal"), nullptr);  // names are case-sensitive, as in CANdb++

  const DbcMessage* torque = db.FindMessage("VCU_Torque");
  ASSERT_NE(torque, nullptr);
  EXPECT_EQ(torque->id, 0x101u);
  ASSERT_NE(torque->FindSignal("MotorTorqueReq"), nullptr);
  EXPECT_TRUE(torque->FindSignal("MotorTorqueReq")->is_signed);
  ASSERT_NE(torque->FindSignal("MotorTorqueAct"), nullptr);

  const DbcMessage* speed = db.FindMessageById(0x200);
  ASSERT_NE(speed, nullptr);
  EXPECT_EQ(speed->name, "BENCH_Speed");
  const DbcSignal* fl = speed->FindSignal("WheelSpeedFL");
  ASSERT_NE(fl, nullptr);
  EXPECT_EQ(fl->byte_order, ByteOrder::kMotorola);
  EXPECT_TRUE(fl->is_signed);
  EXPECT_DOUBLE_EQ(fl->factor, 0.01);
  EXPECT_EQ(fl->unit, "rad/s");
  EXPECT_NE(speed->FindSignal("WheelSpeedFR"), nullptr);

  // Bit 31 of the DBC id (2566853172 = 0x98FF1234) is the extended flag, not part of the id.
  const DbcMessage* status = db.FindMessageById(0x18FF1234, true);
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->name, "BENCH_Status");
  EXPECT_TRUE(status->extended);
  EXPECT_EQ(status->dlc, 4);
  EXPECT_EQ(db.FindMessageById(0x18FF1234, false), nullptr);
  EXPECT_EQ(db.FindMessageById(0x100, true), nullptr);  // 0x100 standard is not 0x100 extended
  EXPECT_EQ(db.FindMessage("VCU_Nothing"), nullptr);
}

// Hand-computed frames of the shipped signals, both byte orders.
TEST(DbcTest, ShippedSignalsDecodeKnownFrames) {
  const DbcDatabase db = LoadDbc(SourcePath("config/can/velbench.dbc"));
  const DbcMessage& pedal = *db.FindMessage("VCU_Pedal");
  // AccelPedal 0x03E8 = 1000 -> 100.0 %, BrakePedal 0x0177 = 375 -> 37.5 %, counter 0xA in the
  // high nibble of byte 6.
  const std::array<uint8_t, 8> p = {0xE8, 0x03, 0x77, 0x01, 0x00, 0x00, 0xA0, 0x00};
  EXPECT_DOUBLE_EQ(pedal.FindSignal("AccelPedal")->Decode(p.data(), 8), 100.0);
  EXPECT_DOUBLE_EQ(pedal.FindSignal("BrakePedal")->Decode(p.data(), 8), 37.5);
  EXPECT_DOUBLE_EQ(pedal.FindSignal("PedalCounter")->Decode(p.data(), 8), 10.0);

  const DbcMessage& torque = *db.FindMessage("VCU_Torque");
  // Signed Intel: 0xFF9C = -100 -> -10.0 N*m; 0x8000 is the most negative raw value.
  const std::array<uint8_t, 8> t = {0x9C, 0xFF, 0x00, 0x80, 0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(torque.FindSignal("MotorTorqueReq")->Decode(t.data(), 8), -10.0);
  EXPECT_DOUBLE_EQ(torque.FindSignal("MotorTorqueAct")->Decode(t.data(), 8), -3276.8);

  const DbcMessage& speed = *db.FindMessage("BENCH_Speed");
  // Motorola: the MSB byte first. 0x0BB8 = 3000 -> 30.00 rad/s; 0xF448 = -3000 -> -30.00 rad/s.
  // BenchTemp 45|10@0-: raw 150 = 0b0010010110, top six bits in byte 5 bits 5..0, the low four in
  // byte 6 bits 7..4 -> 150 * 0.5 - 40 = 35 degC. SpeedCounter 51|4@0+: byte 6 bits 3..0.
  const std::array<uint8_t, 8> s = {0x0B, 0xB8, 0xF4, 0x48, 0x01, 0x09, 0x67, 0x00};
  EXPECT_DOUBLE_EQ(speed.FindSignal("WheelSpeedFL")->Decode(s.data(), 8), 30.0);
  EXPECT_DOUBLE_EQ(speed.FindSignal("WheelSpeedFR")->Decode(s.data(), 8), -30.0);
  EXPECT_DOUBLE_EQ(speed.FindSignal("SpeedStatus")->Decode(s.data(), 8), 1.0);
  EXPECT_DOUBLE_EQ(speed.FindSignal("BenchTemp")->Decode(s.data(), 8), 35.0);
  EXPECT_DOUBLE_EQ(speed.FindSignal("SpeedCounter")->Decode(s.data(), 8), 7.0);

  // And back: encoding every value into a zeroed buffer gives the same bytes.
  std::array<uint8_t, 8> again{};
  for (const char* name : {"WheelSpeedFL", "WheelSpeedFR", "SpeedStatus", "BenchTemp", "SpeedCounter"}) {
    const DbcSignal& sig = *speed.FindSignal(name);
    sig.Encode(sig.Decode(s.data(), 8), again.data());
  }
  EXPECT_EQ(again, s);
}

// --- Decode and encode against the reference -------------------------------------------------

TEST(DbcTest, IntelOddStartBitsAndSign) {
  // 12 bits from bit 4: byte 0 bits 7..4 are the low nibble, byte 1 the high byte.
  const std::array<uint8_t, 2> d = {0xC5, 0xAB};
  EXPECT_DOUBLE_EQ(MakeSignal(4, 12, ByteOrder::kIntel, false).Decode(d.data(), 2), 0xABC);
  // Signed: 0xABC has its top bit set: 0xABC - 0x1000 = -1348.
  EXPECT_DOUBLE_EQ(MakeSignal(4, 12, ByteOrder::kIntel, true).Decode(d.data(), 2), -1348.0);
  // 3 bits from bit 6 cross the byte boundary: byte 0 bits 7,6 (= 1,1) and byte 1 bit 0 (= 1).
  EXPECT_DOUBLE_EQ(MakeSignal(6, 3, ByteOrder::kIntel, false).Decode(d.data(), 2), 7.0);
  EXPECT_DOUBLE_EQ(MakeSignal(6, 3, ByteOrder::kIntel, true).Decode(d.data(), 2), -1.0);
  // One bit.
  EXPECT_DOUBLE_EQ(MakeSignal(0, 1, ByteOrder::kIntel, false).Decode(d.data(), 2), 1.0);
  EXPECT_DOUBLE_EQ(MakeSignal(1, 1, ByteOrder::kIntel, false).Decode(d.data(), 2), 0.0);
}

TEST(DbcTest, MotorolaOddStartBitsAndSign) {
  // 12 bits with the MSB at bit 3: byte 0 bits 3..0, then all of byte 1 -> 0x5AB.
  const std::array<uint8_t, 3> d = {0xC5, 0xAB, 0x0F};
  EXPECT_DOUBLE_EQ(MakeSignal(3, 12, ByteOrder::kMotorola, false).Decode(d.data(), 3), 0x5AB);
  EXPECT_DOUBLE_EQ(MakeSignal(3, 12, ByteOrder::kMotorola, true).Decode(d.data(), 3), 0x5AB);
  // 20 bits from bit 13: byte 1 bits 5..0 (0x2B), byte 2 (0x0F), byte 3 bits 7..2 -> needs 4 bytes.
  EXPECT_EQ(MakeSignal(13, 20, ByteOrder::kMotorola, false).BytesNeeded(), 4u);
  // 8 bits from bit 11: byte 1 bits 3..0 (0xB), byte 2 bits 7..4 (0x0) -> 0xB0, signed -80.
  EXPECT_DOUBLE_EQ(MakeSignal(11, 8, ByteOrder::kMotorola, false).Decode(d.data(), 3), 0xB0);
  EXPECT_DOUBLE_EQ(MakeSignal(11, 8, ByteOrder::kMotorola, true).Decode(d.data(), 3), -80.0);
  // A Motorola signal starting at bit 0 runs on into the next byte's bit 7.
  EXPECT_DOUBLE_EQ(MakeSignal(0, 2, ByteOrder::kMotorola, false).Decode(d.data(), 3), 0b11);
  EXPECT_EQ(MakeSignal(0, 2, ByteOrder::kMotorola, false).BytesNeeded(), 2u);
}

TEST(DbcTest, FactorAndOffset) {
  const std::array<uint8_t, 1> d = {200};
  EXPECT_DOUBLE_EQ(MakeSignal(0, 8, ByteOrder::kIntel, false, 0.5, -40.0).Decode(d.data(), 1), 60.0);
  EXPECT_DOUBLE_EQ(MakeSignal(0, 8, ByteOrder::kIntel, true, 0.5, -40.0).Decode(d.data(), 1), -68.0);
  EXPECT_DOUBLE_EQ(MakeSignal(0, 8, ByteOrder::kIntel, false, -2.0, 1.0).Decode(d.data(), 1), -399.0);
}

TEST(DbcTest, RandomShapesMatchTheBitByBitReference) {
  std::mt19937_64 rng(12345);
  int checked = 0;
  while (checked < 4000) {
    const auto order = (rng() & 1u) != 0 ? ByteOrder::kIntel : ByteOrder::kMotorola;
    const int length = 1 + static_cast<int>(rng() % 64);
    const int start = static_cast<int>(rng() % 64);
    const auto bits = SignalBits(start, length, order);
    bool fits = true;
    for (const int b : bits) {
      fits = fits && b >= 0 && b < 64;
    }
    if (!fits) {
      continue;
    }
    const bool is_signed = (rng() & 2u) != 0;
    const DbcSignal s = MakeSignal(start, length, order, is_signed, 0.25, -3.0);
    std::array<uint8_t, 8> data{};
    for (auto& byte : data) {
      byte = static_cast<uint8_t>(rng());
    }
    SCOPED_TRACE(std::to_string(start) + "|" + std::to_string(length) + (order == ByteOrder::kIntel ? "@1" : "@0") +
                 (is_signed ? "-" : "+"));
    int max_bit = 0;
    for (const int b : bits) {
      max_bit = std::max(max_bit, b);
    }
    ASSERT_EQ(s.BytesNeeded(), static_cast<std::size_t>(max_bit / 8 + 1));
    ASSERT_EQ(s.Decode(data.data(), 8), ReferenceDecode(s, data.data()));

    ++checked;
    // A physical value is a double: beyond 53 bits raw values no longer survive the trip (a
    // documented limit, not a bit-layout question), so the encode check stops at 50.
    if (length > 50) {
      continue;
    }
    // Encode writes exactly the signal's bits: into a copy with those bits flipped, the value
    // comes back and every other bit is untouched.
    std::array<uint8_t, 8> other = data;
    for (const int b : bits) {
      other[static_cast<std::size_t>(b / 8)] ^= static_cast<uint8_t>(1u << (b % 8));
    }
    const std::array<uint8_t, 8> flipped = other;
    s.Encode(s.Decode(data.data(), 8), other.data());
    ASSERT_EQ(other, data) << "encode touched other bits or lost the value";
    s.Encode(s.Decode(flipped.data(), 8), other.data());
    ASSERT_EQ(other, flipped);
  }
}

TEST(DbcTest, SixtyFourBitSignals) {
  const std::array<uint8_t, 8> d = {0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF};
  const DbcSignal intel = MakeSignal(0, 64, ByteOrder::kIntel, false);
  const DbcSignal moto = MakeSignal(7, 64, ByteOrder::kMotorola, false);
  EXPECT_DOUBLE_EQ(intel.Decode(d.data(), 8), static_cast<double>(0xEFCDAB8967452301ull));
  EXPECT_DOUBLE_EQ(moto.Decode(d.data(), 8), static_cast<double>(0x0123456789ABCDEFull));
  EXPECT_DOUBLE_EQ(MakeSignal(0, 64, ByteOrder::kIntel, true).Decode(d.data(), 8),
                   static_cast<double>(static_cast<int64_t>(0xEFCDAB8967452301ull)));
  // Saturation at the full 64-bit range does not overflow.
  std::array<uint8_t, 8> out{};
  intel.Encode(1e30, out.data());
  EXPECT_EQ(out, (std::array<uint8_t, 8>{0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF}));
  MakeSignal(0, 64, ByteOrder::kIntel, true).Encode(-1e30, out.data());
  EXPECT_EQ(out, (std::array<uint8_t, 8>{0, 0, 0, 0, 0, 0, 0, 0x80}));
}

TEST(DbcTest, EncodeRoundsAndClampsToTheRawRange) {
  const DbcSignal pct = MakeSignal(0, 16, ByteOrder::kIntel, false, 0.1);
  std::array<uint8_t, 2> d{};
  pct.Encode(42.04, d.data());  // 420.4 -> 420
  EXPECT_EQ(d, (std::array<uint8_t, 2>{0xA4, 0x01}));
  pct.Encode(42.06, d.data());  // 420.6 -> 421
  EXPECT_DOUBLE_EQ(pct.Decode(d.data(), 2), 42.1);
  pct.Encode(1e6, d.data());
  EXPECT_EQ(d, (std::array<uint8_t, 2>{0xFF, 0xFF}));
  pct.Encode(-5.0, d.data());
  EXPECT_EQ(d, (std::array<uint8_t, 2>{0x00, 0x00}));
  pct.Encode(std::nan(""), d.data());
  EXPECT_EQ(d, (std::array<uint8_t, 2>{0x00, 0x00}));

  const DbcSignal s8 = MakeSignal(7, 8, ByteOrder::kMotorola, true);
  std::array<uint8_t, 1> b{};
  s8.Encode(200.0, b.data());
  EXPECT_EQ(b[0], 0x7F);
  s8.Encode(-200.0, b.data());
  EXPECT_EQ(b[0], 0x80);
  s8.Encode(-1.0, b.data());
  EXPECT_EQ(b[0], 0xFF);
  s8.Encode(-2.6, b.data());  // rounds to the nearest raw value, -3
  EXPECT_DOUBLE_EQ(s8.Decode(b.data(), 1), -3.0);
}

TEST(DbcTest, ShippedSignalsRoundTripWithinHalfAnLsb) {
  const DbcDatabase db = LoadDbc(SourcePath("config/can/velbench.dbc"));
  std::mt19937 rng(7);
  for (const auto& m : db.messages) {
    for (const auto& s : m.signals) {
      SCOPED_TRACE(m.name + "." + s.name);
      std::uniform_real_distribution<double> value(s.minimum, s.maximum);
      for (int i = 0; i < 200; ++i) {
        const double v = value(rng);
        std::array<uint8_t, 64> d{};
        s.Encode(v, d.data());
        ASSERT_LE(std::abs(s.Decode(d.data(), m.dlc) - v), 0.5 * std::abs(s.factor) * (1 + 1e-9));
      }
    }
  }
}

TEST(DbcTest, ShortPayloadDecodesAsNaN) {
  const DbcSignal s = MakeSignal(8, 16, ByteOrder::kIntel, false);
  const std::array<uint8_t, 3> d = {1, 2, 3};
  EXPECT_EQ(s.BytesNeeded(), 3u);
  EXPECT_TRUE(std::isnan(s.Decode(d.data(), 2)));
  EXPECT_FALSE(std::isnan(s.Decode(d.data(), 3)));
  // A hand-built signal with an impossible shape decodes as NaN and encodes nothing.
  const DbcSignal bad = MakeSignal(0, 65, ByteOrder::kIntel, false);
  EXPECT_TRUE(std::isnan(bad.Decode(d.data(), 3)));
  std::array<uint8_t, 3> out = d;
  bad.Encode(1.0, out.data());
  EXPECT_EQ(out, d);
}

// The loop calls Decode at 10 kHz: it must not touch the heap.
TEST(DbcTest, DecodeAndEncodeDoNotAllocate) {
  const DbcDatabase db = LoadDbc(SourcePath("config/can/velbench.dbc"));
  const DbcSignal* a = db.FindMessage("VCU_Pedal")->FindSignal("AccelPedal");
  const DbcSignal* w = db.FindMessage("BENCH_Speed")->FindSignal("WheelSpeedFL");
  std::array<uint8_t, 8> d = {0xE8, 0x03, 0x77, 0x01, 0x00, 0x00, 0xA0, 0x00};
  double sum = 0.0;
  const long before = velbench::testing::Allocations();
  for (int i = 0; i < 10000; ++i) {
    sum += a->Decode(d.data(), d.size()) + w->Decode(d.data(), d.size());
    w->Encode(0.01 * i, d.data());
  }
  const long after = velbench::testing::Allocations();
  EXPECT_EQ(after, before);
  EXPECT_TRUE(std::isfinite(sum));
}

// --- Parsing -------------------------------------------------------------------------------------

TEST(DbcTest, ToleratesTheSectionsItDoesNotRead) {
  const std::string text =
      "VERSION \"1.0\"\r\n"
      "\r\n"
      "NS_ :\r\n"
      "\tNS_DESC_\r\n"
      "\tSIG_VALTYPE_\r\n"
      "\tSG_MUL_VAL_\r\n"
      "\r\n"
      "BS_:\r\n"
      "BU_: ECU BENCH\r\n"
      "VAL_TABLE_ States 1 \"On\" 0 \"Off\" ;\r\n"
      "BO_ 291 Alpha: 8 ECU\r\n"  // line 11
      " SG_ Mux M : 0|8@1+ (1,0) [0|255] \"\" BENCH\r\n"
      " SG_ A0 m0 : 8|16@1- (0.5,-1) [-100|100] \"N m\" BENCH,ECU\r\n"
      "\r\n"  // a blank line does not end it
      " SG_ A1 m1 : 23|16@0+ (1E-002,+0) [0|655.35] \"rad/s\" BENCH ECU\r\n"
      " SG_ X m2M : 40|4@1+ (1,0) [0|0] \"\" Vector__XXX\r\n"
      "\r\n"
      "BO_ 2147484160 Beta: 2 BENCH\r\n"  // line 18: 0x80000200
      "\tSG_ B\t:\t0|12@1+\t(1,0)\t[0|4095]\t\"\"\tECU\r\n"
      "BO_TX_BU_ 291 : ECU,BENCH;\r\n"
      "CM_ \"A comment over lines that look like statements:\r\n"
      "BO_ 999 Fake: 8 X\r\n"
      " SG_ Fake : 0|8@1+ (1,0) [0|1] \"\" X\r\n"
      "and an escaped \\\" quote\";\r\n"
      "CM_ SG_ 291 A0 \"one line\";\r\n"
      "BA_DEF_ BO_ \"GenMsgCycleTime\" INT 0 1000;\r\n"
      "BA_ \"GenMsgCycleTime\" BO_ 291 10;\r\n"
      "VAL_ 291 Mux 0 \"zero\" 1 \"one\" ;\r\n"
      "BO_ 3221225472 VECTOR__INDEPENDENT_SIG_MSG: 0 Vector__XXX\r\n"
      " SG_ Orphan : 0|8@1+ (1,0) [0|0] \"\" Vector__XXX\r\n"
      "\r\n"
      "BO_ 1 Gamma : 1 ECU\r\n"  // line 32
      " SG_ G : 7|8@0- (1,0) [0|0] \"\" BENCH\r\n";
  const DbcDatabase db = ParseDbc(text, "test.dbc");
  ASSERT_EQ(db.messages.size(), 3u);
  const DbcMessage& alpha = db.messages[0];
  EXPECT_EQ(alpha.name, "Alpha");
  EXPECT_EQ(alpha.id, 291u);
  EXPECT_EQ(alpha.line, 11);
  ASSERT_EQ(alpha.signals.size(), 4u);
  EXPECT_TRUE(alpha.signals[0].is_multiplexor);
  EXPECT_EQ(alpha.signals[0].multiplexer_value, -1);
  EXPECT_FALSE(alpha.signals[1].is_multiplexor);
  EXPECT_EQ(alpha.signals[1].multiplexer_value, 0);
  EXPECT_EQ(alpha.signals[1].unit, "N m");
  EXPECT_DOUBLE_EQ(alpha.signals[1].factor, 0.5);
  EXPECT_DOUBLE_EQ(alpha.signals[1].offset, -1.0);
  EXPECT_EQ(alpha.signals[1].receivers, (std::vector<std::string>{"BENCH", "ECU"}));
  EXPECT_EQ(alpha.signals[2].multiplexer_value, 1);
  EXPECT_EQ(alpha.signals[2].byte_order, ByteOrder::kMotorola);
  EXPECT_DOUBLE_EQ(alpha.signals[2].factor, 0.01);
  EXPECT_EQ(alpha.signals[2].receivers, (std::vector<std::string>{"BENCH", "ECU"}));
  EXPECT_EQ(alpha.signals[2].line, 15);
  EXPECT_TRUE(alpha.signals[3].is_multiplexor);
  EXPECT_EQ(alpha.signals[3].multiplexer_value, 2);

  const DbcMessage& beta = db.messages[1];
  EXPECT_EQ(beta.name, "Beta");
  EXPECT_EQ(beta.id, 0x200u);
  EXPECT_TRUE(beta.extended);
  ASSERT_EQ(beta.signals.size(), 1u);
  EXPECT_EQ(beta.signals[0].length, 12);

  const DbcMessage& gamma = db.messages[2];
  EXPECT_EQ(gamma.name, "Gamma");
  EXPECT_EQ(gamma.line, 32);
  EXPECT_EQ(gamma.signals.size(), 1u);
  EXPECT_EQ(db.FindMessage("Fake"), nullptr);
  EXPECT_EQ(db.FindMessage("VECTOR__INDEPENDENT_SIG_MSG"), nullptr);
}

TEST(DbcTest, MalformedMessageLines) {
  ExpectDbcError("VERSION \"\"\nBO_ 256 Name 8 ECU\n", 2, {"malformed BO_", "expected ':'", "BO_ <id>"});
  ExpectDbcError("BO_ x256 Name: 8 ECU\n", 1, {"malformed BO_", "decimal id"});
  ExpectDbcError("BO_ 256 Name: eight ECU\n", 1, {"DLC"});
  ExpectDbcError("BO_ 256 Name: 8 ECU extra\n", 1, {"unexpected 'extra'"});
  ExpectDbcError("BO_ 256 Name: 65 ECU\n", 1, {"DLC 65"});
  ExpectDbcError("BO_ 2048 Name: 8 ECU\n", 1, {"0x800", "bit 31"});
  ExpectDbcError("BO_ 3221225473 Name: 8 ECU\n", 1, {"bits 29-30"});
  ExpectDbcError("BO_ 4294967296 Name: 8 ECU\n", 1, {"32 bits"});
}

TEST(DbcTest, MalformedSignalLines) {
  const std::string bo = "BO_ 256 Msg: 8 ECU\n";
  ExpectDbcError(bo + " SG_ S : 0|8@2+ (1,0) [0|1] \"\" X\n", 2, {"malformed SG_", "'Msg'", "@0 (Motorola)"});
  ExpectDbcError(bo + " SG_ S : 0|8@1 (1,0) [0|1] \"\" X\n", 2, {"'+' (unsigned)"});
  ExpectDbcError(bo + " SG_ S : 0-8@1+ (1,0) [0|1] \"\" X\n", 2, {"'|' after the start bit"});
  ExpectDbcError(bo + " SG_ S : 0|8@1+ (1;0) [0|1] \"\" X\n", 2, {"',' after the factor"});
  ExpectDbcError(bo + " SG_ S : 0|8@1+ (abc,0) [0|1] \"\" X\n", 2, {"the factor"});
  ExpectDbcError(bo + " SG_ S : 0|8@1+ (1,0) [0|1] \"unit X\n", 2, {"closed \"string\""});
  ExpectDbcError(bo + " SG_ S 0|8@1+ (1,0) [0|1] \"\" X\n", 2, {"expected ':'"});
  ExpectDbcError(bo + " SG_ S x3 : 0|8@1+ (1,0) [0|1] \"\" X\n", 2, {"multiplexer indicator"});
  ExpectDbcError(bo + " SG_ S mx : 0|8@1+ (1,0) [0|1] \"\" X\n", 2, {"'mx' is neither M nor m<n>"});
  ExpectDbcError(bo + " SG_ S : 0|0@1+ (1,0) [0|1] \"\" X\n", 2, {"length 0"});
  ExpectDbcError(bo + " SG_ S : 0|8@1+ (0,0) [0|1] \"\" X\n", 2, {"factor 0"});
}

// Fuzz finding (dbc): a factor of 1.1e307 on a 16-bit signal decoded to inf (the raw range times
// the factor overflows a double); the SG_ line is an error naming it.
TEST(DbcTest, PhysicalRangeMustBeFiniteDoubles) {
  const std::string bo = "BO_ 256 Msg: 8 ECU\n";
  ExpectDbcError(bo + " SG_ S : 16|16@1- (0.11e308,0) [0|1] \"\" X\n", 2,
                 {"malformed SG_", "'Msg'", "factor 1.1e+307 and offset 0 overflow a double", "raw value -32768"});
  ExpectDbcError(bo + " SG_ S : 0|64@1+ (1e300,0) [0|1] \"\" X\n", 2, {"overflow a double", "of its 64 bits"});
  ExpectDbcError(bo + " SG_ S : 0|8@1+ (1e308,1e308) [0|1] \"\" X\n", 2, {"offset 1e+308 overflow"});
  // The largest factors that stay finite are fine, and decode finite values.
  const DbcDatabase db = ParseDbc(bo + " SG_ S : 0|64@1- (1e289,-1e307) [0|1] \"\" X\n");
  const std::vector<uint8_t> ones(8, 0xFF);
  EXPECT_TRUE(std::isfinite(db.messages[0].signals[0].Decode(ones.data(), 8)));
}

TEST(DbcTest, SignalOutsideAMessage) {
  ExpectDbcError("VERSION \"\"\n\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n", 3, {"SG_ outside a message"});
  // Another statement between the BO_ and the SG_ ends the message.
  ExpectDbcError(
      "BO_ 256 Msg: 8 ECU\n SG_ A : 0|8@1+ (1,0) [0|1] \"\" X\nCM_ \"x\";\n"
      " SG_ B : 8|8@1+ (1,0) [0|1] \"\" X\n",
      4, {"SG_ outside a message"});
}

TEST(DbcTest, SignalMustFitInTheDlc) {
  ExpectDbcError("BO_ 256 Msg: 8 ECU\n SG_ S : 60|8@1+ (1,0) [0|1] \"\" X\n", 2, {"'S'", "needs 9 bytes", "DLC 8"});
  ExpectDbcError("BO_ 256 Msg: 1 ECU\n SG_ S : 7|16@0+ (1,0) [0|1] \"\" X\n", 2,
                 {"Motorola", "needs 2 bytes", "DLC 1"});
  ExpectDbcError("BO_ 256 Msg: 2 ECU\n SG_ S : 16|1@1+ (1,0) [0|1] \"\" X\n", 2, {"start bit 16", "outside"});
  // Motorola from bit 0 runs into byte 1: does not fit in one byte.
  ExpectDbcError("BO_ 256 Msg: 1 ECU\n SG_ S : 0|2@0+ (1,0) [0|1] \"\" X\n", 2, {"needs 2 bytes"});
  // Exactly filling the DLC is fine.
  EXPECT_NO_THROW((void)ParseDbc("BO_ 256 Msg: 1 ECU\n SG_ S : 7|8@0+ (1,0) [0|1] \"\" X\n"));
}

TEST(DbcTest, DuplicateNames) {
  ExpectDbcError("BO_ 256 Msg: 8 ECU\n\nBO_ 257 Msg: 8 ECU\n", 3, {"duplicate message name 'Msg'", "line 1"});
  ExpectDbcError("BO_ 256 A: 8 ECU\nBO_ 256 B: 8 ECU\n", 2, {"duplicate message id 0x100", "'A'"});
  ExpectDbcError("BO_ 256 Msg: 8 ECU\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n SG_ S : 8|8@1+ (1,0) [0|1] \"\" X\n", 3,
                 {"duplicate signal name 'S'", "'Msg'", "line 2"});
  // The same signal name in two messages is normal.
  EXPECT_NO_THROW(
      (void)ParseDbc("BO_ 256 A: 8 ECU\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n"
                     "BO_ 257 B: 8 ECU\n SG_ S : 0|8@1+ (1,0) [0|1] \"\" X\n"));
}

TEST(DbcTest, FloatSignalsAndUnclosedStringsAreRejected) {
  ExpectDbcError("BO_ 256 Msg: 8 ECU\n SG_ S : 0|32@1+ (1,0) [0|1] \"\" X\n\nSIG_VALTYPE_ 256 S : 1;\n", 4,
                 {"SIG_VALTYPE_", "not supported"});
  ExpectDbcError("BO_ 256 Msg: 8 ECU\nCM_ BO_ 256 \"never closed;\nBO_ 257 Next: 8 ECU\n", 2, {"not closed"});
}

TEST(DbcTest, MissingFileNamesThePath) {
  try {
    (void)LoadDbc("/nonexistent/velbench.dbc");
    FAIL() << "expected DbcError";
  } catch (const DbcError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/velbench.dbc");
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace velbench::io
