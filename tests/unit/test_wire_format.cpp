// The fixed binary layout of every runtime value, as messages between processes carry it: each
// type round-trips bit for bit, the encoding fits the type's capacity, and a broken message is
// refused with the reason (and leaves the destination as it was where that matters).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/runtime/wire_format.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::rt {
namespace {

/// Random bytes for a plain value, a random length and text for a string, recursively.
void fill(const DataType& t, void* p, std::mt19937& rng) {
  auto* bytes = static_cast<unsigned char*>(p);
  switch (t.kind()) {
    case TypeKind::Bool:
      *static_cast<bool*>(p) = rng() % 2 == 1;
      return;
    case TypeKind::Real:
      *static_cast<float*>(p) = std::uniform_real_distribution<float>(-1e6F, 1e6F)(rng);
      return;
    case TypeKind::Lreal:
      *static_cast<double*>(p) = std::uniform_real_distribution<double>(-1e9, 1e9)(rng);
      return;
    case TypeKind::String:
    case TypeKind::Wstring: {
      std::string s(rng() % 40, ' ');
      for (char& c : s) c = static_cast<char>(' ' + rng() % 90);
      *static_cast<std::string*>(p) = s;
      return;
    }
    case TypeKind::Array:
      for (int i = 0; i < t.length(); ++i)
        fill(*t.element(), bytes + static_cast<std::size_t>(i) * t.element()->size(), rng);
      return;
    case TypeKind::Struct:
      for (const auto& f : t.fields()) fill(*f.type, bytes + f.offset, rng);
      return;
    case TypeKind::Any:
      return;
    default:
      for (std::size_t i = 0; i < t.size(); ++i) bytes[i] = static_cast<unsigned char>(rng());
  }
}

void expect_round_trip(const DataType& t, std::mt19937& rng) {
  for (int trial = 0; trial < 20; ++trial) {
    Value v(t);
    fill(t, v.data(), rng);
    std::vector<std::byte> buf(wire_capacity(t));
    const std::size_t n = encode_value(t, v.data(), buf);
    ASSERT_GT(n, 0u) << t.name();
    ASSERT_LE(n, wire_capacity(t)) << t.name();
    Value back(t);
    const Decoded d = decode_value(t, std::span<const std::byte>(buf.data(), n), back.data(), true);
    ASSERT_EQ(d.error, DecodeError::None) << t.name();
    EXPECT_EQ(d.used, n) << t.name();
    EXPECT_TRUE(t.equal(v.data(), back.data()))
        << t.name() << ": " << v.to_string() << " vs " << back.to_string();
  }
}

TEST(WireFormat, EveryBuiltInTypeRoundTrips) {
  std::mt19937 rng(41);
  int checked = 0;
  for (const DataType* t : builtin_types()) {
    if (t->is_any()) continue;
    expect_round_trip(*t, rng);
    ++checked;
  }
  EXPECT_GE(checked, 20);  // the elementary types and the dates
  for (const DataType* t : blocks::robot_types()) expect_round_trip(*t, rng);  // VEC3 ... MAT6
}

TEST(WireFormat, ArraysAndStructsFromATypeFile) {
  // A struct of the kinds a .dtp holds: numbers, a bool, a string, an array, a nested struct.
  TypeLibrary types;
  types.registry = &blocks::joint_block_registry();  // the file's POSE is the joint blocks' type
  auto inner = parse_type_file(
      "<DataType Name=\"INNER\"><StructuredType><VarDeclaration Name=\"on\" Type=\"BOOL\"/>"
      "<VarDeclaration Name=\"t\" Type=\"TIME\"/></StructuredType></DataType>",
      "inner.dtp", types);
  ASSERT_TRUE(inner) << inner.error().message;
  types.data_types["INNER"] = inner->data_type;
  auto outer = parse_type_file(
      "<DataType Name=\"OUTER\"><StructuredType><VarDeclaration Name=\"n\" Type=\"DINT\"/>"
      "<VarDeclaration Name=\"name\" Type=\"STRING\"/><VarDeclaration Name=\"q\" Type=\"LREAL\" "
      "ArraySize=\"7\"/><VarDeclaration Name=\"flags\" Type=\"BOOL\" ArraySize=\"3\"/>"
      "<VarDeclaration Name=\"in\" Type=\"INNER\"/><VarDeclaration Name=\"pose\" "
      "Type=\"POSE\"/></StructuredType></DataType>",
      "outer.dtp", types);
  ASSERT_TRUE(outer) << outer.error().message;
  std::mt19937 rng(42);
  expect_round_trip(*outer->data_type, rng);
  // 4 + (4 + 1024) + 56 + 3 + (1 + 8) + 128 bytes at most.
  EXPECT_EQ(wire_capacity(*outer->data_type), 4u + 1028u + 56u + 3u + 9u + 128u);
}

TEST(WireFormat, ABrokenMessageIsRefusedWithItsReason) {
  const DataType& lreal = *find_builtin_type("LREAL");
  using Vec3 = Eigen::Vector3d;
  const DataType& vec3 = type_of<Vec3>();
  const DataType& boolean = *find_builtin_type("BOOL");
  const DataType& text = *find_builtin_type("STRING");
  std::vector<std::byte> buf(64);
  // A NaN inside a VEC3: refused with finite_only, and the destination is untouched.
  Vec3 v(1.0, std::numeric_limits<double>::quiet_NaN(), 3.0);
  ASSERT_EQ(encode_value(vec3, &v, buf), 24u);
  Vec3 dst(7, 8, 9);
  EXPECT_EQ(decode_value(vec3, buf, &dst, true).error, DecodeError::NotANumber);
  EXPECT_EQ(dst, Vec3(7, 8, 9));
  EXPECT_EQ(decode_value(vec3, buf, &dst, false).error, DecodeError::None);  // when allowed
  const double inf = std::numeric_limits<double>::infinity();
  encode_value(lreal, &inf, buf);
  double d = 0;
  EXPECT_EQ(decode_value(lreal, buf, &d, true).error, DecodeError::NotANumber);
  // Truncated.
  EXPECT_EQ(decode_value(vec3, std::span<const std::byte>(buf.data(), 23), &dst).error,
            DecodeError::Truncated);
  // A BOOL byte that is neither 0 nor 1.
  buf[0] = std::byte{7};
  bool b = false;
  EXPECT_EQ(decode_value(boolean, buf, &b).error, DecodeError::BadBool);
  // A string whose length says more than the bound, or more than the message holds.
  std::uint32_t huge = kMaxWireString + 1;
  std::memcpy(buf.data(), &huge, 4);
  std::string s;
  EXPECT_EQ(decode_value(text, buf, &s).error, DecodeError::TooLong);
  std::uint32_t forty = 40;
  std::memcpy(buf.data(), &forty, 4);
  EXPECT_EQ(decode_value(text, std::span<const std::byte>(buf.data(), 20), &s).error,
            DecodeError::Truncated);
  // A string over the bound is not encoded at all.
  const std::string long_text(kMaxWireString + 1, 'x');
  std::vector<std::byte> big(wire_capacity(text) + 16);
  EXPECT_EQ(encode_value(text, &long_text, big), 0u);
  // Nor is a value into a buffer too small for it.
  EXPECT_EQ(encode_value(vec3, &v, std::span<std::byte>(buf.data(), 8)), 0u);
}

}  // namespace
}  // namespace jb::rt
