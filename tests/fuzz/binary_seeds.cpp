// SPDX-License-Identifier: Apache-2.0
// Writes the seed corpora of the binary fuzz targets with the program's own encoders (run once,
// the output is committed; not a test):
//   fuzz_binary_seeds tests/fuzz/corpus
// cannelloni/ (EncodeCannelloni: classic, extended, RTR, multi-frame, FD, edge sizes),
// process_image/ (EncodeCommand, EncodeStatus), lcm_command/ (bench_command_t::encode).

#include <linux/can.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "bus_impl.hpp"
#include "velbench/bench_command_t.hpp"
#include "velbench/drive/process_image.hpp"

namespace {

namespace can = velbench::can::detail;
namespace drive = velbench::drive;
using Bytes = std::vector<std::uint8_t>;

std::string g_root;

void Write(const std::string& target, const std::string& name, const Bytes& bytes) {
  const std::string path = g_root + "/" + target + "/" + name + ".bin";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::fprintf(stderr, "cannot write %s\n", path.c_str());
}

can_frame Frame(std::uint32_t id, std::uint8_t len, std::uint8_t fill) {
  can_frame f{};
  f.can_id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len && i < CAN_MAX_DLEN; ++i) f.data[i] = static_cast<std::uint8_t>(fill + i);
  return f;
}

Bytes Encoded(const can_frame& f, std::uint8_t seq) {
  Bytes b(can::kMaxSingleFrameDatagram);
  b.resize(can::EncodeCannelloni(f, seq, b.data()));
  return b;
}

// Several frames in one datagram: the frames of one-frame datagrams after one header.
Bytes MultiFrame(const std::vector<Bytes>& frames, std::size_t count) {
  Bytes b(frames.front().begin(), frames.front().begin() + can::kCannelloniHeaderSize);
  b[3] = static_cast<std::uint8_t>(count >> 8);
  b[4] = static_cast<std::uint8_t>(count);
  for (const Bytes& f : frames) b.insert(b.end(), f.begin() + can::kCannelloniHeaderSize, f.end());
  return b;
}

// A CAN FD frame (the bus skips it): id, 0x80 | len, the flags byte, len data bytes.
Bytes FdFrame(std::uint32_t id, std::uint8_t len) {
  Bytes b = {std::uint8_t(id >> 24),
             std::uint8_t(id >> 16),
             std::uint8_t(id >> 8),
             std::uint8_t(id),
             std::uint8_t(can::kCannelloniFdFlag | len),
             0x01};
  for (std::uint8_t i = 0; i < len; ++i) b.push_back(i);
  return b;
}

void CannelloniSeeds() {
  const std::string t = "cannelloni";
  const Bytes pedal = Encoded(Frame(0x100, 8, 0x10), 0);
  Write(t, "classic-8", pedal);
  Write(t, "classic-0", Encoded(Frame(0x7FF, 0, 0), 1));
  Write(t, "extended-29bit", Encoded(Frame(CAN_EFF_FLAG | 0x18DAF110u, 8, 0x20), 2));
  Write(t, "rtr-dlc4", Encoded(Frame(CAN_RTR_FLAG | 0x123, 4, 0), 3));
  Write(t, "rtr-extended", Encoded(Frame(CAN_EFF_FLAG | CAN_RTR_FLAG | 0x1ABCDEu, 8, 0), 4));
  std::vector<Bytes> frames;
  for (std::uint8_t i = 0; i < 9; ++i) frames.push_back(Encoded(Frame(0x200u + i, i, i), 5));
  Write(t, "multi-9", MultiFrame(frames, frames.size()));
  Bytes mixed = MultiFrame({pedal, Encoded(Frame(CAN_RTR_FLAG | 0x300, 2, 0), 0)}, 3);
  const Bytes fd = FdFrame(0x400, 12);
  mixed.insert(mixed.end(), fd.begin(), fd.end());
  Write(t, "mixed-fd", mixed);
  Bytes fd64 = {can::kCannelloniVersion, can::kCannelloniOpData, 9, 0, 1};
  const Bytes fd_frame = FdFrame(CAN_EFF_FLAG | 0x1234u, 64);
  fd64.insert(fd64.end(), fd_frame.begin(), fd_frame.end());
  Write(t, "fd-64", fd64);
  Write(t, "header-only", Bytes{can::kCannelloniVersion, can::kCannelloniOpData, 0, 0, 0});
  Write(t, "count-65535", Bytes{can::kCannelloniVersion, can::kCannelloniOpData, 0, 0xFF, 0xFF, 0, 0, 1, 0, 8});
  // The largest datagram: kMaxFramesPerDatagram empty frames, and the bytes it leaves.
  std::vector<Bytes> empty(can::kMaxFramesPerDatagram, Encoded(Frame(0x1, 0, 0), 0));
  Bytes largest = MultiFrame(empty, empty.size());
  Write(t, "max-frames", largest);
  largest.resize(can::kMaxDatagram, 0);
  Write(t, "max-frames-trailing", largest);
}

void ProcessImageSeeds() {
  const std::string t = "process_image";
  std::uint8_t buf[drive::kMaxFrameBytes];
  drive::CommandFrame c{.seq = 7, .t_us = 123456789, .control = drive::kControlEnable};
  c.machine_moment_ref_nm = {12.5, -3.25};
  c.drive_moment_nm = 80.0;
  c.brake_moment_nm = -5.0;
  Write(t, "command", Bytes(buf, buf + drive::EncodeCommand(c, buf)));
  c.control = drive::kControlConnect;
  Write(t, "command-connect", Bytes(buf, buf + drive::EncodeCommand(c, buf)));
  c.control = drive::kControlKeepAlive | drive::kControlFaultReset;
  c.seq = 0xFFFFFFFFu;
  Write(t, "command-keepalive-wrap", Bytes(buf, buf + drive::EncodeCommand(c, buf)));
  drive::StatusFrame s{.seq = 9, .command_seq = 7, .t_us = 42};
  s.side[0] = {drive::kStatusReady | drive::kStatusEnabled, 10.0, 10.1, 10.2, 10.3, 50.0, 51.0};
  s.side[1] = {drive::kStatusFault | drive::kStatusWatchdog, -1.0, -1.1, -1.2, -1.3, -5.0, -5.1};
  Write(t, "status", Bytes(buf, buf + drive::EncodeStatus(s, buf)));
  const std::size_t status_size = drive::EncodeStatus(s, buf);
  Write(t, "status-header-only", Bytes(buf, buf + drive::kHeaderBytes));
  Bytes longer(buf, buf + status_size);
  longer.resize(drive::kMaxFrameBytes, 0);
  Write(t, "status-too-long", longer);
}

Bytes Command(std::int8_t code, const std::string& maneuver, const std::string& controller, double duration_s) {
  velbench::bench_command_t m;
  m.utime = 1700000000000000;
  m.request_id = (1234LL << 20) | 1;
  m.command = code;
  m.maneuver = maneuver;
  m.controller = controller;
  m.log_path = code == velbench::bench_command_t::START ? "/tmp/velbench-fuzz-never-written.lcm" : "";
  m.duration_s = duration_s;
  m.sender = "velbench bench (fuzz:1)";
  Bytes b(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

void LcmCommandSeeds() {
  const std::string t = "lcm_command";
  using C = velbench::bench_command_t;
  Write(t, "status", Command(C::STATUS, "", "", 0.0));
  Write(t, "start-wltc1", Command(C::START, "wltc_class1", "", 0.0));
  Write(t, "start-nedc-pi-10s", Command(C::START, "nedc", "PI", 10.0));
  Write(t, "start-manual-lqi", Command(C::START, "", "LQI", 5.0));
  Write(t, "start-cycle-file", Command(C::START, "config/cycles/wltc_class1.csv", "LQI*", 0.0));
  Write(t, "start-unknown", Command(C::START, "no_such_cycle", "XYZ", -1.0));
  Write(t, "stop", Command(C::STOP, "", "", 0.0));
  Write(t, "estop", Command(C::ESTOP, "", "", 0.0));
  Write(t, "reset", Command(C::RESET, "", "", 0.0));
  Write(t, "shutdown", Command(C::SHUTDOWN, "", "", 0.0));
  Write(t, "unknown-code", Command(42, "", "", 0.0));
  Bytes hash_only = Command(C::STATUS, "", "", 0.0);
  hash_only.resize(8);
  Write(t, "hash-only", hash_only);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_binary_seeds CORPUS_DIR\n");
    return 2;
  }
  g_root = argv[1];
  CannelloniSeeds();
  ProcessImageSeeds();
  LcmCommandSeeds();
  return 0;
}
