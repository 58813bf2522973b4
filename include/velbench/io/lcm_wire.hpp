// SPDX-License-Identifier: Apache-2.0
#pragma once
// A check of an LCM message's encoding before lcm-gen's C++ decode reads it. The decode of
// lcm-gen 1.3.1 trusts each string's int32 length: a length of 0 or below makes
// std::string::assign throw std::length_error out of the LCM handler (the thread ends the
// process), and INT32_MIN (length - 1 overflows) reads 2 GiB past the buffer. A message that
// passes this check decodes without either; decode's own checks (hash, size) still apply.
//
// Usage (bench_command_t: hash, utime, request_id, command, maneuver, controller, log_path,
// duration_s, sender):
//   io::LcmWire wire(data, size);
//   wire.Fixed(8).Fixed(8).Fixed(8).Fixed(1).String().String().String().Fixed(8).String();
//   if (!wire.ok() || m.decode(data, 0, size) != size) ...malformed

#include <cstddef>
#include <cstdint>

namespace velbench::io {

class LcmWire {
 public:
  LcmWire(const void* data, int size)
      : data_(static_cast<const std::uint8_t*>(data)), size_(size > 0 ? static_cast<std::size_t>(size) : 0) {}

  /// A field of `bytes` bytes (the 8-byte hash, an int64 or double 8, an int8 1).
  LcmWire& Fixed(std::size_t bytes) {
    ok_ = ok_ && size_ - pos_ >= bytes;
    if (ok_) pos_ += bytes;
    return *this;
  }
  /// A string: int32 big-endian length L >= 1 (the characters and the NUL), then L bytes, the
  /// last of them 0.
  LcmWire& String() {
    if (!Fixed(4).ok_) return *this;
    const std::uint8_t* p = data_ + pos_ - 4;
    const auto length = static_cast<std::int32_t>((std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) |
                                                  (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]});
    ok_ = length >= 1 && static_cast<std::size_t>(length) <= size_ - pos_ &&
          data_[pos_ + static_cast<std::size_t>(length) - 1] == 0;
    if (ok_) pos_ += static_cast<std::size_t>(length);
    return *this;
  }
  /// Every field so far present and well formed (bytes after them are decode's to reject).
  bool ok() const { return ok_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
  bool ok_ = true;
};

}  // namespace velbench::io
