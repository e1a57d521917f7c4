// Big-endian (network order) reads and writes for the RTDE codec. A read past the end throws
// RtdeMalformedPackage naming what was being read, so that no decoder can run off a buffer.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "pushmog/drivers/ur/rtde_errors.hpp"

namespace pushmog::drivers::ur::detail {

template <class T>
void put_be(std::vector<std::uint8_t>& out, T value) {
  static_assert(std::is_arithmetic_v<T>);
  using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
               std::conditional_t<sizeof(T) == 2, std::uint16_t,
               std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  const auto bits = std::bit_cast<Bits>(value);
  for (std::size_t i = sizeof(T); i-- > 0;) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}

class ByteReader {
 public:
  explicit ByteReader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}

  template <class T>
  T get(std::string_view what) {
    static_assert(std::is_arithmetic_v<T>);
    using Bits = std::conditional_t<sizeof(T) == 1, std::uint8_t,
                 std::conditional_t<sizeof(T) == 2, std::uint16_t,
                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    require(sizeof(T), what);
    Bits bits = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i) bits = static_cast<Bits>((bits << 8) | bytes_[position_ + i]);
    position_ += sizeof(T);
    return std::bit_cast<T>(bits);
  }

  std::string text(std::size_t length, std::string_view what) {
    require(length, what);
    std::string value(reinterpret_cast<const char*>(bytes_.data() + position_), length);
    position_ += length;
    return value;
  }

  std::string rest() { return text(remaining(), "text"); }
  std::size_t remaining() const { return bytes_.size() - position_; }

  // Called by every decoder at the end: a payload longer than its layout is as malformed as a
  // shorter one (its size field and its contents disagree).
  void expect_end(std::string_view package) const {
    if (remaining() != 0)
      throw RtdeMalformedPackage("RTDE " + std::string(package) + ": " + std::to_string(remaining()) +
                                 " bytes beyond its layout");
  }

 private:
  void require(std::size_t count, std::string_view what) const {
    if (remaining() < count)
      throw RtdeMalformedPackage("RTDE: truncated " + std::string(what) + " (needs " + std::to_string(count) +
                                 " bytes, " + std::to_string(remaining()) + " left)");
  }

  std::span<const std::uint8_t> bytes_;
  std::size_t position_ = 0;
};

}  // namespace pushmog::drivers::ur::detail
