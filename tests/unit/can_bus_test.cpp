// SPDX-License-Identifier: Apache-2.0
// CAN transports: the UDP bus in both directions and on the wire (cannelloni version 2, checked
// byte by byte with a plain UDP socket), malformed datagrams counted, helpful URL errors, log
// replay paced and fast, SocketCAN where the kernel has it.
#include "velbench/core/errno_text.hpp"
#include "velbench/can/can_bus.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "bus_impl.hpp"  // the cannelloni codec (tests/CMakeLists.txt: src/can)

namespace velbench::can {
namespace {

::testing::AssertionResult Contains(const std::string& text, const std::string& part) {
  if (text.find(part) != std::string::npos) {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << "'" << text << "' does not contain '" << part << "'";
}

// what() of the CanBusError that opening `url` throws, or "opened" when it opens.
std::string OpenError(const std::string& url) {
  try {
    OpenCanBus(url);
  } catch (const CanBusError& e) {
    EXPECT_EQ(e.url(), url);
    EXPECT_EQ(std::string(e.what()), "CAN bus '" + url + "': " + e.reason());
    return e.what();
  }
  return "opened";
}

::testing::AssertionResult SameFrame(const can_frame& got, const can_frame& want) {
  if (got.can_id != want.can_id || got.len != want.len) {
    return ::testing::AssertionFailure() << std::hex << "id 0x" << got.can_id << " len " << std::dec << int{got.len}
                                         << ", expected id 0x" << std::hex << want.can_id << " len " << std::dec
                                         << int{want.len};
  }
  if ((want.can_id & CAN_RTR_FLAG) == 0 && std::memcmp(got.data, want.data, want.len) != 0) {
    return ::testing::AssertionFailure() << "data differs for id 0x" << std::hex << want.can_id;
  }
  return ::testing::AssertionSuccess();
}

can_frame Frame(canid_t id, std::initializer_list<uint8_t> data) {
  can_frame f{};
  f.can_id = id;
  f.len = static_cast<uint8_t>(data.size());
  std::copy(data.begin(), data.end(), f.data);
  return f;
}

// A plain UDP socket on a loopback address with a kernel-chosen port: the other end of a bus
// in tests that look at the bytes on the wire.
class RawUdp {
 public:
  explicit RawUdp(const char* host = "127.0.0.1") {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    ::inet_pton(AF_INET, host, &addr.sin_addr);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr), 0)
        << velbench::core::ErrnoText(errno);
    socklen_t len = sizeof addr;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len);
    port_ = ntohs(addr.sin_port);
  }
  ~RawUdp() { ::close(fd_); }
  RawUdp(const RawUdp&) = delete;
  RawUdp& operator=(const RawUdp&) = delete;

  int port() const { return port_; }

  void SendTo(int port, const std::vector<uint8_t>& bytes) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    ASSERT_EQ(::sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to),
              static_cast<ssize_t>(bytes.size()));
  }

  // The next datagram, empty after a second without one.
  std::vector<uint8_t> ReceiveDatagram() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 1000) != 1) {
      return {};
    }
    std::vector<uint8_t> buffer(65536);
    const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), 0);
    buffer.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    return buffer;
  }

 private:
  int fd_ = -1;
  int port_ = 0;
};

std::string UdpUrl(int listen_port, int peer_port) {
  return "udp:listen=127.0.0.1:" + std::to_string(listen_port) + ",peer=127.0.0.1:" + std::to_string(peer_port);
}

// Two ports free a moment ago (held together so that they differ).
std::pair<int, int> FreePorts() {
  RawUdp a, b;
  return {a.port(), b.port()};
}

// Receives until `want` frames have come or 2 s have passed.
std::vector<TimedFrame> ReceiveFrames(CanBus& bus, std::size_t want) {
  std::vector<TimedFrame> got;
  TimedFrame rx[16];
  const double give_up = MonotonicSeconds() + 2.0;
  while (got.size() < want && MonotonicSeconds() < give_up) {
    const int n = bus.Receive(rx, 16, 0.1);
    got.insert(got.end(), rx, rx + n);
  }
  return got;
}

// --- cannelloni datagrams by hand, following the format (docs/can.md) -----------------------

std::vector<uint8_t> Header(uint16_t count, uint8_t version = 2, uint8_t op_code = 0, uint8_t seq_no = 7) {
  return {version, op_code, seq_no, static_cast<uint8_t>(count >> 8), static_cast<uint8_t>(count)};
}

void Append(std::vector<uint8_t>& d, uint32_t can_id, uint8_t len, std::initializer_list<uint8_t> data = {}) {
  for (int shift = 24; shift >= 0; shift -= 8) d.push_back(static_cast<uint8_t>(can_id >> shift));
  d.push_back(len);
  d.insert(d.end(), data.begin(), data.end());
}

// --- UDP ------------------------------------------------------------------------------------

TEST(UdpCanBus, RoundTripOfManyFramesBothWays) {
  const auto [port_a, port_b] = FreePorts();
  const auto a = OpenCanBus(UdpUrl(port_a, port_b));
  const auto b = OpenCanBus(UdpUrl(port_b, port_a));
  EXPECT_EQ(a->url(), UdpUrl(port_a, port_b));

  std::mt19937 rng(6);
  std::vector<can_frame> sent;
  for (int i = 0; i < 2000; ++i) {
    can_frame f{};
    const bool extended = rng() % 2 == 0;
    f.can_id = extended ? (rng() & CAN_EFF_MASK) | CAN_EFF_FLAG : rng() & CAN_SFF_MASK;
    f.len = static_cast<uint8_t>(rng() % 9);
    if (rng() % 8 == 0) {
      f.can_id |= CAN_RTR_FLAG;  // a request: len is the requested DLC, no data
    } else {
      for (int k = 0; k < f.len; ++k) f.data[k] = static_cast<uint8_t>(rng());
    }
    sent.push_back(f);
  }
  // In batches: the kernel's receive buffer holds a few hundred datagrams, not thousands.
  constexpr std::size_t kBatch = 50;
  for (std::size_t start = 0; start < sent.size(); start += kBatch) {
    const bool a_to_b = (start / kBatch) % 2 == 0;
    CanBus& from = a_to_b ? *a : *b;
    CanBus& to = a_to_b ? *b : *a;
    const double before = MonotonicSeconds();
    for (std::size_t i = start; i < start + kBatch; ++i) from.Send(sent[i]);
    const std::vector<TimedFrame> got = ReceiveFrames(to, kBatch);
    const double after = MonotonicSeconds();
    ASSERT_EQ(got.size(), kBatch) << "batch at " << start;
    for (std::size_t i = 0; i < kBatch; ++i) {
      ASSERT_TRUE(SameFrame(got[i].frame, sent[start + i])) << "frame " << start + i;
      EXPECT_GE(got[i].time_s, before);
      EXPECT_LE(got[i].time_s, after);
    }
  }
  EXPECT_EQ(a->malformed() + b->malformed(), 0);
  EXPECT_EQ(a->sent_dropped() + b->sent_dropped(), 0);
  EXPECT_FALSE(a->at_end());
}

TEST(UdpCanBus, SendsOneCannelloniFramePerDatagram) {
  RawUdp peer;
  const int listen_port = FreePorts().first;
  const auto bus = OpenCanBus(UdpUrl(listen_port, peer.port()));
  bus->Send(Frame(0x123, {0xDE, 0xAD}));
  bus->Send(Frame(0x18FF1234 | CAN_EFF_FLAG, {1, 2, 3, 4, 5, 6, 7, 8}));
  can_frame request = Frame(0x7FF | CAN_RTR_FLAG, {});
  request.len = 4;
  bus->Send(request);
  bus->Send(Frame(0x001, {}));

  // version 2, op code DATA (0), sequence number, count 1 (big-endian), can_id big-endian with
  // its flags, len, data; a remote request has its DLC in len and no data bytes.
  EXPECT_EQ(peer.ReceiveDatagram(), (std::vector<uint8_t>{2, 0, 0, 0, 1, 0x00, 0x00, 0x01, 0x23, 2, 0xDE, 0xAD}));
  EXPECT_EQ(peer.ReceiveDatagram(),
            (std::vector<uint8_t>{2, 0, 1, 0, 1, 0x98, 0xFF, 0x12, 0x34, 8, 1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(peer.ReceiveDatagram(), (std::vector<uint8_t>{2, 0, 2, 0, 1, 0x40, 0x00, 0x07, 0xFF, 4}));
  EXPECT_EQ(peer.ReceiveDatagram(), (std::vector<uint8_t>{2, 0, 3, 0, 1, 0x00, 0x00, 0x00, 0x01, 0}));
}

TEST(UdpCanBus, ReceivesADatagramOfSeveralFramesAcrossCalls) {
  RawUdp peer;
  const int listen_port = FreePorts().first;
  const auto bus = OpenCanBus(UdpUrl(listen_port, peer.port()));
  std::vector<uint8_t> d = Header(4);
  Append(d, 0x123, 2, {0xAB, 0xCD});
  Append(d, 0x18FF1234 | CAN_EFF_FLAG, 8, {1, 2, 3, 4, 5, 6, 7, 8});
  Append(d, 0x7FF | CAN_RTR_FLAG, 4);  // no data bytes
  Append(d, 0x000, 0);
  peer.SendTo(listen_port, d);

  TimedFrame rx[8];
  ASSERT_EQ(bus->Receive(rx, 2, 1.0), 2);  // the rest waits in the bus for the next call
  EXPECT_TRUE(SameFrame(rx[0].frame, Frame(0x123, {0xAB, 0xCD})));
  EXPECT_TRUE(SameFrame(rx[1].frame, Frame(0x18FF1234 | CAN_EFF_FLAG, {1, 2, 3, 4, 5, 6, 7, 8})));
  const double first_time = rx[0].time_s;
  ASSERT_EQ(bus->Receive(rx, 8, 1.0), 2);
  can_frame request = Frame(0x7FF | CAN_RTR_FLAG, {});
  request.len = 4;
  EXPECT_TRUE(SameFrame(rx[0].frame, request));
  EXPECT_TRUE(SameFrame(rx[1].frame, Frame(0x000, {})));
  EXPECT_EQ(rx[1].time_s, first_time);  // one datagram, one reception time
  EXPECT_EQ(bus->Receive(rx, 8, 0.01), 0);
  EXPECT_EQ(bus->malformed(), 0);
}

// The codec (bus_impl.hpp) on a buffer no IPv4 datagram fills: longer than kMaxDatagram, its
// count announcing one frame more than kMaxFramesPerDatagram (fuzz finding, cannelloni: the
// frames were written past `out`; tests/fuzz/corpus/cannelloni/regress-frames-beyond-max.bin).
TEST(Cannelloni, ABufferLongerThanTheLargestDatagramIsMalformed) {
  std::vector<can_frame> out(detail::kMaxFramesPerDatagram);
  const auto datagram = [](std::size_t count) {
    std::vector<uint8_t> d = Header(static_cast<uint16_t>(count));
    for (std::size_t i = 0; i < count; ++i) Append(d, 0x001, 0);
    return d;
  };
  const std::vector<uint8_t> largest = datagram(detail::kMaxFramesPerDatagram);
  ASSERT_LE(largest.size(), detail::kMaxDatagram);
  const detail::CannelloniParse ok = detail::ParseCannelloni(largest.data(), largest.size(), out.data());
  EXPECT_EQ(ok.error, nullptr);
  EXPECT_EQ(ok.frames, static_cast<int>(detail::kMaxFramesPerDatagram));

  const std::vector<uint8_t> longer = datagram(detail::kMaxFramesPerDatagram + 1);
  ASSERT_GT(longer.size(), detail::kMaxDatagram);
  const detail::CannelloniParse bad = detail::ParseCannelloni(longer.data(), longer.size(), out.data());
  ASSERT_NE(bad.error, nullptr);
  EXPECT_STREQ(bad.error, "longer than the largest UDP datagram");
  EXPECT_EQ(bad.frames, 0);
}

TEST(UdpCanBus, CountsMalformedDatagramsAndKeepsReceiving) {
  RawUdp peer;
  RawUdp stranger("127.0.0.2");  // loopback too, but not the peer's address
  const int listen_port = FreePorts().first;
  const auto bus = OpenCanBus(UdpUrl(listen_port, peer.port()));

  std::vector<std::vector<uint8_t>> bad;
  bad.push_back({2, 0, 0});  // shorter than the header
  bad.emplace_back();        // empty
  {
    auto d = Header(1, /*version=*/1);
    Append(d, 0x100, 1, {0});
    bad.push_back(d);
  }
  {
    auto d = Header(1, 2, /*op_code=*/1);  // ACK
    Append(d, 0x100, 1, {0});
    bad.push_back(d);
  }
  {
    auto d = Header(1);
    Append(d, 0x100, 9, {1, 2, 3, 4, 5, 6, 7, 8, 9});  // classic len > 8
    bad.push_back(d);
  }
  {
    auto d = Header(2);  // count 2, one frame
    Append(d, 0x100, 1, {0});
    bad.push_back(d);
  }
  {
    auto d = Header(1);  // count 1, two frames
    Append(d, 0x100, 1, {0});
    Append(d, 0x101, 1, {0});
    bad.push_back(d);
  }
  {
    auto d = Header(1);
    Append(d, 0x100, 4, {1, 2});  // data cut short
    bad.push_back(d);
  }
  {
    auto d = Header(1);
    Append(d, 0x800, 0);  // 11-bit id beyond 0x7FF
    bad.push_back(d);
  }
  for (const auto& d : bad) peer.SendTo(listen_port, d);
  {
    auto d = Header(1);
    Append(d, 0x100, 1, {0x55});
    stranger.SendTo(listen_port, d);  // well formed, but not from the peer
  }
  // A CAN FD frame (len | 0x80, then a flags byte) is skipped and counted; the classic frame
  // after it in the same datagram arrives.
  auto good = Header(2);
  Append(good, 0x200, 0x80 | 12, {0x01, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  Append(good, 0x201, 1, {0x42});
  peer.SendTo(listen_port, good);

  const std::vector<TimedFrame> got = ReceiveFrames(*bus, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(SameFrame(got[0].frame, Frame(0x201, {0x42})));
  EXPECT_EQ(bus->malformed(), static_cast<long long>(bad.size()) + 1 + 1);
  TimedFrame rx[4];
  EXPECT_EQ(bus->Receive(rx, 4, 0.01), 0);
}

TEST(UdpCanBus, BusyPortIsAClearError) {
  RawUdp holder;
  const std::string url = UdpUrl(holder.port(), holder.port() == 65535 ? 65534 : holder.port() + 1);
  EXPECT_TRUE(Contains(OpenError(url), "udp: cannot bind 127.0.0.1:" + std::to_string(holder.port()) +
                                           ": EADDRINUSE: Address already in use"));
}

TEST(UdpCanBus, RefusesFramesThatAreNotClassicCan) {
  const auto [port_a, port_b] = FreePorts();
  const auto bus = OpenCanBus(UdpUrl(port_a, port_b));
  can_frame f{};
  f.can_id = 0x100;
  f.len = 9;
  try {
    bus->Send(f);
    ADD_FAILURE() << "a 9-byte frame was sent";
  } catch (const CanBusError& e) {
    EXPECT_TRUE(Contains(e.what(), "cannot send a frame of 9 bytes (classic CAN: 0..8)"));
  }
  f.len = 1;
  f.can_id = 0x800;
  try {
    bus->Send(f);
    ADD_FAILURE() << "an 11-bit id beyond 0x7FF was sent";
  } catch (const CanBusError& e) {
    EXPECT_TRUE(Contains(e.what(), "0x800: beyond 0x7FF"));
  }
}

// --- URLs -----------------------------------------------------------------------------------

TEST(OpenCanBus, UnknownOrBadUrlsSayWhatIsWrong) {
  const struct {
    std::string url;
    std::string says;
  } cases[] = {
      {"xyz:foo",
       "unknown CAN transport 'xyz' (known: socketcan:IFACE, udp:listen=HOST:PORT,peer=HOST:PORT, "
       "log:FILE[?speed=X|?fast])"},
      {"vcan0", "unknown CAN transport 'vcan0'"},
      {"", "empty URL"},
      {"udp:listen=127.0.0.1:5001", "udp: missing 'peer=HOST:PORT' (syntax: udp:listen=HOST:PORT,peer=HOST:PORT)"},
      {"udp:peer=127.0.0.1:5001", "udp: missing 'listen=HOST:PORT'"},
      {"udp:listen=127.0.0.1:5001,peer=127.0.0.1:5002,rate=5", "udp: unknown key 'rate' (known: listen, peer)"},
      {"udp:listen=127.0.0.1:5001,listen=127.0.0.1:5003", "udp: 'listen' given twice"},
      {"udp:listen=127.0.0.1:70000,peer=127.0.0.1:5002",
       "'listen=127.0.0.1:70000': port '70000' is not a number in 1..65535"},
      {"udp:listen=127.0.0.1:0,peer=127.0.0.1:5002", "port '0' is not a number in 1..65535"},
      {"udp:listen=127.0.0.1:50x1,peer=127.0.0.1:5002", "port '50x1'"},
      {"udp:listen=127.0.0.1,peer=127.0.0.1:5002", "'listen=127.0.0.1': expected HOST:PORT"},
      {"udp://127.0.0.1:5001>127.0.0.1:5002", "udp: expected key=value, got '//127.0.0.1:5001>127.0.0.1:5002'"},
      {"log:", "log: no file given"},
      {"log:/nonexistent/velbench.log", "/nonexistent/velbench.log"},
      {"log:/nonexistent/velbench.log?slow", "log: unknown option 'slow' (known: speed=X, fast, iface=NAME"},
      {"log:/nonexistent/velbench.log?speed=0", "log: speed '0' is not a positive number"},
      {"log:/nonexistent/velbench.log?speed=fast", "log: speed 'fast' is not a positive number"},
      {"log:/nonexistent/velbench.log?fast&speed=2", "'fast' and 'speed=' exclude each other"},
      {"socketcan:", "no interface given (socketcan:IFACE, e.g. socketcan:vcan0)"},
      {"socketcan:a_very_long_interface", "interface name 'a_very_long_interface' is longer than 15 characters"},
  };
  for (const auto& c : cases) {
    EXPECT_TRUE(Contains(OpenError(c.url), c.says)) << c.url;
  }
}

// --- log replay -----------------------------------------------------------------------------

class LogCanBusTest : public ::testing::Test {
 protected:
  void TearDown() override {
    for (const auto& p : files_) std::filesystem::remove(p);
  }

  // A temp file with the pid and the test name in its name (ctest may run tests in parallel).
  std::string Write(const std::string& text) {
    std::string path = (std::filesystem::temp_directory_path() /
                        ("velbench_canbus_" + std::to_string(::getpid()) + "_" +
                         ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".log"))
                           .string();
    std::ofstream(path, std::ios::binary) << text;
    files_.push_back(path);
    return path;
  }

  // Four frames 50 ms apart, a malformed line and an error frame (both counted, not replayed).
  std::string FourFrames() {
    return Write(
        "(1700000000.100000) can0 100#E803\n"
        "(1700000000.150000) can0 18FF1234#0102030405060708\n"
        "(1700000000.170000) can0 this is not a frame\n"
        "(1700000000.200000) can0 7FF#R4\n"
        "(1700000000.220000) can0 20000080#0000000000000000\n"
        "(1700000000.250000) can0 101#\n");
  }

  std::vector<std::string> files_;
};

TEST_F(LogCanBusTest, PacedReplayDeliversEachFrameWhenItsTimeHasCome) {
  const std::string path = FourFrames();
  const double opened = MonotonicSeconds();
  const auto bus = OpenCanBus("log:" + path);
  EXPECT_EQ(bus->malformed(), 2);
  std::vector<TimedFrame> got;
  std::vector<double> arrived;
  TimedFrame rx[8];
  while (!bus->at_end() && MonotonicSeconds() < opened + 2.0) {
    const int n = bus->Receive(rx, 8, 0.5);
    for (int i = 0; i < n; ++i) {
      got.push_back(rx[i]);
      arrived.push_back(MonotonicSeconds() - opened);
    }
  }
  ASSERT_EQ(got.size(), 4u);
  const double want_times[] = {0.0, 0.05, 0.10, 0.15};
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_NEAR(got[i].time_s, want_times[i], 1e-6) << i;
    EXPECT_GE(arrived[i], want_times[i]) << "frame " << i << " came early";
    EXPECT_LT(arrived[i], want_times[i] + 0.1) << "frame " << i << " came late (a loaded machine?)";
  }
  EXPECT_TRUE(SameFrame(got[0].frame, Frame(0x100, {0xE8, 0x03})));
  EXPECT_TRUE(SameFrame(got[1].frame, Frame(0x18FF1234 | CAN_EFF_FLAG, {1, 2, 3, 4, 5, 6, 7, 8})));
  can_frame request = Frame(0x7FF | CAN_RTR_FLAG, {});
  request.len = 4;
  EXPECT_TRUE(SameFrame(got[2].frame, request));
  EXPECT_TRUE(SameFrame(got[3].frame, Frame(0x101, {})));
  EXPECT_TRUE(bus->at_end());
  EXPECT_EQ(bus->Receive(rx, 8, 0.01), 0);
}

TEST_F(LogCanBusTest, SpeedScalesTheWaitNotTheFrameTimes) {
  const std::string path = Write(
      "(100.000000) can0 100#01\n"
      "(100.300000) can0 100#02\n");
  const double opened = MonotonicSeconds();
  const auto bus = OpenCanBus("log:" + path + "?speed=3");
  TimedFrame rx[4];
  ASSERT_EQ(bus->Receive(rx, 4, 0.5), 1);
  EXPECT_FALSE(bus->at_end());
  ASSERT_EQ(bus->Receive(rx, 4, 0.5), 1);
  const double elapsed = MonotonicSeconds() - opened;
  EXPECT_NEAR(rx[0].time_s, 0.3, 1e-6);  // the log's time, relative to its first frame
  EXPECT_GE(elapsed, 0.1);               // 0.3 s of log at speed 3
  EXPECT_LT(elapsed, 0.25);
  EXPECT_TRUE(bus->at_end());
}

TEST_F(LogCanBusTest, ReceiveWaitsNoLongerThanItsTimeout) {
  const std::string path = Write(
      "(100.000000) can0 100#01\n"
      "(110.000000) can0 100#02\n");
  const auto bus = OpenCanBus("log:" + path);
  TimedFrame rx[4];
  ASSERT_EQ(bus->Receive(rx, 4, 0.5), 1);
  const double before = MonotonicSeconds();
  EXPECT_EQ(bus->Receive(rx, 4, 0.05), 0);  // the next frame is 10 s away
  const double waited = MonotonicSeconds() - before;
  EXPECT_GE(waited, 0.05);
  EXPECT_LT(waited, 0.5);
  EXPECT_FALSE(bus->at_end());
}

TEST_F(LogCanBusTest, FastReplayReturnsEverythingAtOnce) {
  const std::string path = FourFrames();
  const double opened = MonotonicSeconds();
  const auto bus = OpenCanBus("log:" + path + "?fast");
  TimedFrame rx[16];
  ASSERT_EQ(bus->Receive(rx, 3, 0.0), 3);
  EXPECT_FALSE(bus->at_end());
  ASSERT_EQ(bus->Receive(rx + 3, 13, 0.0), 1);
  EXPECT_TRUE(bus->at_end());
  EXPECT_LT(MonotonicSeconds() - opened, 0.1);
  EXPECT_NEAR(rx[3].time_s, 0.15, 1e-6);  // times stay the log's
  EXPECT_EQ(bus->malformed(), 2);
}

TEST_F(LogCanBusTest, FramesSentToALogAreDroppedAndCounted) {
  const auto bus = OpenCanBus("log:" + FourFrames() + "?fast");
  bus->Send(Frame(0x200, {1, 2}));
  bus->Send(Frame(0x200, {3, 4}));
  EXPECT_EQ(bus->sent_dropped(), 2);
}

TEST_F(LogCanBusTest, InterfaceFilterAndEmptyLog) {
  const std::string path = Write(
      "(1.000000) can0 100#01\n"
      "(1.010000) can1 100#02\n"
      "(1.020000) can0 100#03\n");
  const auto bus = OpenCanBus("log:" + path + "?fast&iface=can1");
  TimedFrame rx[4];
  ASSERT_EQ(bus->Receive(rx, 4, 0.0), 1);
  EXPECT_EQ(rx[0].frame.data[0], 2);
  EXPECT_NEAR(rx[0].time_s, 0.0, 1e-9);  // relative to the first frame replayed

  // A log with nothing to replay is refused when the bus opens (docs/can.md, issue 14 item 8).
  EXPECT_THROW((void)OpenCanBus("log:" + Write("")), CanBusError);
}

// --- conversions ----------------------------------------------------------------------------

TEST(CanFrameConversion, RoundTripsIdsFlagsAndData) {
  io::CanFrame f;
  f.id = 0x18FF1234;
  f.extended = true;
  f.len = 3;
  f.data[0] = 1;
  f.data[1] = 2;
  f.data[2] = 3;
  const can_frame l = ToLinuxFrame(f);
  EXPECT_EQ(l.can_id, 0x18FF1234u | CAN_EFF_FLAG);
  EXPECT_EQ(l.len, 3);
  const io::CanFrame back = FromLinuxFrame(l, 1.5);
  EXPECT_EQ(back.id, f.id);
  EXPECT_TRUE(back.extended);
  EXPECT_FALSE(back.remote);
  EXPECT_EQ(back.data, f.data);
  EXPECT_EQ(back.time_s, 1.5);

  io::CanFrame r;
  r.id = 0x7FF;
  r.remote = true;
  r.len = 4;
  EXPECT_EQ(ToLinuxFrame(r).can_id, 0x7FFu | CAN_RTR_FLAG);
  EXPECT_TRUE(FromLinuxFrame(ToLinuxFrame(r), 0.0).remote);

  io::CanFrame fd;
  fd.len = 12;
  EXPECT_THROW(ToLinuxFrame(fd), std::invalid_argument);
  io::CanFrame wide;
  wide.id = 0x800;
  EXPECT_THROW(ToLinuxFrame(wide), std::invalid_argument);
}

// --- SocketCAN ------------------------------------------------------------------------------

TEST(SocketCanBus, RoundTripOnVcan0) {
  std::string why;
  if (!SocketCanAvailable(&why)) {
    GTEST_SKIP() << why;
  }
  std::unique_ptr<CanBus> a, b;
  try {
    a = OpenCanBus("socketcan:vcan0");
    b = OpenCanBus("socketcan:vcan0");
  } catch (const CanBusError& e) {
    GTEST_SKIP() << e.what();
  }
  // Raw sockets on one interface see each other's frames (not their own).
  const can_frame sent[] = {Frame(0x123, {1, 2, 3}), Frame(0x18FF1234 | CAN_EFF_FLAG, {}),
                            Frame(0x7FF, {9, 8, 7, 6, 5, 4, 3, 2})};
  for (const can_frame& f : sent) a->Send(f);
  const std::vector<TimedFrame> got = ReceiveFrames(*b, 3);
  ASSERT_EQ(got.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(SameFrame(got[i].frame, sent[i])) << i;
  }
}

TEST(SocketCanBus, WithoutKernelSupportOpeningSaysSo) {
  std::string why;
  if (SocketCanAvailable(&why)) {
    GTEST_SKIP() << "this kernel has SocketCAN";
  }
  EXPECT_TRUE(Contains(why, "socket(AF_CAN): "));
  if (why.find("Address family not supported") != std::string::npos) {  // this machine's case
    EXPECT_EQ(why,
              "this kernel has no SocketCAN support (socket(AF_CAN): EAFNOSUPPORT: Address family not supported by "
              "protocol)");
  }
  EXPECT_TRUE(Contains(OpenError("socketcan:vcan0"), why));
}

}  // namespace
}  // namespace velbench::can
