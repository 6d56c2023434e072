// Binary-coded decimal: USINT_TO_BCD_BYTE and its kind, and back (BYTE_BCD_TO_USINT...), as
// FORTE computes them (src/core/datatypes/convert/BcdConvertFunctions.h): a byte is two decimal
// digits, a wider string its halves, the upper one the more significant; every step wraps to
// its width as FORTE's casts do, so a value too large for the digits wraps rather than fails.
#pragma once

#include <cstdint>

#include "nodes.hpp"

namespace jb::st {

/// `v` as the BCD of `bits` bits.
constexpr std::uint64_t to_bcd(int bits, std::uint64_t v) {
  if (bits == 8) {
    const auto b = static_cast<std::uint8_t>(v);
    return static_cast<std::uint8_t>(b / 10 * 16 + b % 10);
  }
  const int half = bits / 2;
  const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  const std::uint64_t half_mask = (std::uint64_t{1} << half) - 1;
  const std::uint64_t div = half == 8 ? 100 : half == 16 ? 10'000 : 100'000'000;
  v &= mask;
  const std::uint64_t hi = to_bcd(half, (v / div) & half_mask);
  const std::uint64_t lo = to_bcd(half, (v % div) & half_mask);
  return ((hi << half) + lo) & mask;
}

/// The BCD `b` of `bits` bits as a number.
constexpr std::uint64_t from_bcd(int bits, std::uint64_t b) {
  if (bits == 8) {
    const auto x = static_cast<std::uint8_t>(b);
    return static_cast<std::uint8_t>(x / 16 * 10 + x % 16);
  }
  const int half = bits / 2;
  const std::uint64_t mask = bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  const std::uint64_t half_mask = (std::uint64_t{1} << half) - 1;
  const std::uint64_t mul = half == 8 ? 100 : half == 16 ? 10'000 : 100'000'000;
  const std::uint64_t hi = from_bcd(half, (b >> half) & half_mask);
  const std::uint64_t lo = from_bcd(half, b & half_mask);
  return (hi * mul + lo) & mask;
}

/// X_TO_BCD_Y (`encode`) or Y_BCD_TO_X of an argument of `bits` bits.
class Bcd final : public Node {
 public:
  Bcd(TypeKind to, bool encode, int bits, NodePtr from, int at)
      : Node(to, at), encode_(encode), bits_(bits), from_(std::move(from)) {}
  std::int64_t i(Ctx& c) const override {
    const auto v = static_cast<std::uint64_t>(from_->i(c));
    return static_cast<std::int64_t>(encode_ ? to_bcd(bits_, v) : from_bcd(bits_, v));
  }

 private:
  bool encode_;
  int bits_;
  NodePtr from_;
};

static_assert(to_bcd(8, 42) == 0x42 && from_bcd(8, 0x42) == 42);
static_assert(to_bcd(16, 1234) == 0x1234 && from_bcd(32, 0x12345678) == 12345678);

}  // namespace jb::st
