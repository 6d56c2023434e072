// FORTE's fbdk ASN.1 encoding, byte for byte. The vectors are FORTE's own: the bytes its unit
// tests expect of its serializer and feed its deserializer (eclipse-4diac/4diac-forte,
// tests/core/cominfra/fbdkasn1layer_serdeserdata.h, develop at b98bb397). The STRUCT, WCHAR,
// LTIME and date vectors, which those tests do not have, are worked out by hand from FORTE 3's
// fbdkasn1layer.cpp (tags from its fbdkasn1layer.h; a struct's tag is CIEC_STRUCT's 0x61).
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "jointblocks/runtime/data_type.hpp"
#include "jointblocks/runtime/fbdk_asn1.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::rt {
namespace {

std::vector<std::byte> bytes(std::initializer_list<int> b) {
  std::vector<std::byte> out;
  for (int v : b) out.push_back(std::byte(static_cast<std::uint8_t>(v)));
  return out;
}

std::vector<std::byte> bytes(std::initializer_list<int> head, std::string_view text) {
  auto out = bytes(head);
  for (char c : text) out.push_back(std::byte(static_cast<std::uint8_t>(c)));
  return out;
}

Value literal(const DataType& t, std::string_view text) {
  std::string error;
  Value v = Value::parse(t, text, error);
  EXPECT_TRUE(error.empty()) << t.name() << " " << text << ": " << error;
  return v;
}

/// `text` of type `t` encodes to `expected`, and `expected` decodes to a value equal to it.
void expect_vector(const DataType& t, std::string_view text,
                   const std::vector<std::byte>& expected) {
  const Value v = literal(t, text);
  std::vector<std::byte> out(fbdk::capacity(t));
  const std::size_t n = fbdk::encode_point(t, v.data(), out);
  ASSERT_GT(n, 0u) << t.name() << " " << text;
  out.resize(n);
  EXPECT_EQ(out, expected) << t.name() << " " << text;
  Value back(t);
  const auto d = fbdk::decode_point(t, expected, back.data());
  ASSERT_EQ(d.error, fbdk::Asn1Error::None) << t.name() << " " << text;
  EXPECT_EQ(d.used, expected.size());
  EXPECT_TRUE(t.equal(v.data(), back.data()))
      << t.name() << " " << text << " came back as " << back.to_string();
}

const DataType& type(std::string_view name) {
  const DataType* t = find_builtin_type(name);
  EXPECT_NE(t, nullptr) << name;
  return *t;
}

TEST(FbdkAsn1, ElementaryValuesAsFortesTestsHaveThem) {
  expect_vector(type("BOOL"), "FALSE", bytes({0x40}));
  expect_vector(type("BOOL"), "TRUE", bytes({0x41}));
  expect_vector(type("BYTE"), "12", bytes({0x51, 12}));
  expect_vector(type("BYTE"), "255", bytes({0x51, 255}));
  expect_vector(type("WORD"), "40396", bytes({0x52, 0x9D, 0xCC}));
  expect_vector(type("DWORD"), "690586453", bytes({0x53, 0x29, 0x29, 0x83, 0x55}));
  expect_vector(type("LWORD"), "3544923647067170873",
                bytes({0x54, 0x31, 0x32, 0x19, 0x46, 0x73, 0x52, 0x28, 0x39}));
  expect_vector(type("USINT"), "128", bytes({0x46, 128}));
  expect_vector(type("UINT"), "40396", bytes({0x47, 0x9D, 0xCC}));
  expect_vector(type("UDINT"), "4294967295", bytes({0x48, 0xFF, 0xFF, 0xFF, 0xFF}));
  expect_vector(type("ULINT"), "4294967296", bytes({0x49, 0, 0, 0, 1, 0, 0, 0, 0}));
  expect_vector(type("SINT"), "-128", bytes({0x42, 0x80}));
  expect_vector(type("SINT"), "-90", bytes({0x42, 0xA6}));
  expect_vector(type("INT"), "-129", bytes({0x43, 0xFF, 0x7F}));
  expect_vector(type("INT"), "-10934", bytes({0x43, 0xD5, 0x4A}));
  expect_vector(type("DINT"), "-800058586", bytes({0x44, 0xD0, 0x50, 0x13, 0x26}));
  expect_vector(type("DINT"), "2147483647", bytes({0x44, 0x7F, 0xFF, 0xFF, 0xFF}));
  expect_vector(type("LINT"), "-2147483649",
                bytes({0x45, 0xFF, 0xFF, 0xFF, 0xFF, 0x7F, 0xFF, 0xFF, 0xFF}));
  expect_vector(type("LINT"), "-800058586",
                bytes({0x45, 0xFF, 0xFF, 0xFF, 0xFF, 0xD0, 0x50, 0x13, 0x26}));
  expect_vector(type("REAL"), "2.2874e6", bytes({0x4A, 0x4A, 0x0B, 0x9C, 0xA0}));
  expect_vector(type("REAL"), "-6.2587e-4", bytes({0x4A, 0xBA, 0x24, 0x11, 0x6D}));
  expect_vector(type("REAL"), "1.0e-37", bytes({0x4A, 0x02, 0x08, 0x1C, 0xEA}));
  expect_vector(type("LREAL"), "2.28743e6",
                bytes({0x4B, 0x41, 0x41, 0x73, 0xA3, 0x00, 0x00, 0x00, 0x00}));
  expect_vector(type("LREAL"), "-6.2587e-4",
                bytes({0x4B, 0xBF, 0x44, 0x82, 0x2D, 0x97, 0x3C, 0xF2, 0xFB}));
  expect_vector(type("LREAL"), "36.0", bytes({0x4B, 0x40, 0x42, 0, 0, 0, 0, 0, 0}));
  expect_vector(type("STRING"), "''", bytes({0x50, 0, 0}));
  expect_vector(type("STRING"), "'HalloWorld'", bytes({0x50, 0, 10}, "HalloWorld"));
  expect_vector(type("WSTRING"), "\"\"", bytes({0x55, 0, 0}));
  expect_vector(type("WSTRING"), "\"HalloWorld\"",
                bytes({0x55, 0, 10,  0, 'H', 0, 'a', 0, 'l', 0, 'l', 0,
                       'o',  0, 'W', 0, 'o', 0, 'r', 0, 'l', 0, 'd'}));
  // Nihongo: three code units of the Basic Multilingual Plane (UTF-8 in the runtime).
  expect_vector(type("WSTRING"), "\"\xE6\x97\xA5\xE6\x9C\xAC\xE8\xAA\x9E\"",
                bytes({0x55, 0, 3, 0x65, 0xE5, 0x67, 0x2C, 0x8A, 0x9E}));
  expect_vector(type("TIME"), "T#0s", bytes({0x4C, 0, 0, 0, 0, 0, 0, 0, 0}));
  expect_vector(type("TIME"), "T#3000ms", bytes({0x4C, 0, 0, 0, 0, 0, 0x2D, 0xC6, 0xC0}));
  expect_vector(type("TIME"), "T#3s22ms", bytes({0x4C, 0, 0, 0, 0, 0, 0x2E, 0x1C, 0xB0}));
}

TEST(FbdkAsn1, ArraysAsFortesTestsHaveThem) {
  auto bools = DataType::make_array("ARRAY [0..4] OF BOOL", &type("BOOL"), 0, 5);
  expect_vector(*bools, "[TRUE, FALSE, FALSE, TRUE, TRUE]",
                bytes({0x76, 0, 5, 0x41, 0x40, 0x40, 0x41, 0x41}));
  auto sints = DataType::make_array("ARRAY [0..3] OF SINT", &type("SINT"), 0, 4);
  expect_vector(*sints, "[-128, 127, 0, -90]", bytes({0x76, 0, 4, 0x42, 0x80, 127, 0, 0xA6}));
  auto strings = DataType::make_array("ARRAY [0..1] OF STRING", &type("STRING"), 0, 2);
  expect_vector(*strings, "['', 'HalloWorld']",
                bytes({0x76, 0, 2, 0x50, 0, 0, 0, 10}, "HalloWorld"));
}

TEST(FbdkAsn1, TypesFortesTestsLeaveOutWorkedOutFromItsCode) {
  // A struct: its tag, then each member's value, a BOOL member as its tag.
  auto s = DataType::make_struct(
      "POINT", {{"on", &type("BOOL"), 0}, {"n", &type("DINT"), 4}, {"t", &type("TIME"), 8}});
  expect_vector(*s, "(on := TRUE, n := -2, t := T#1ms)",
                bytes({0x61, 0x41, 0xFF, 0xFF, 0xFF, 0xFE, 0, 0, 0, 0, 0, 0, 0x03, 0xE8}));
  // LTIME: tag 28, microseconds as TIME; DATE: FORTE 3's nanoseconds since 1970 (one day).
  expect_vector(type("LTIME"), "LTIME#2ms", bytes({0x5C, 0, 0, 0, 0, 0, 0, 0x07, 0xD0}));
  expect_vector(type("DATE"), "D#1970-01-02",
                bytes({0x4D, 0x00, 0x00, 0x4E, 0x94, 0x91, 0x4F, 0x00, 0x00}));
  expect_vector(type("CHAR"), "'A'", bytes({0x57, 0x41}));
  expect_vector(type("WCHAR"), "\"$00E9\"", bytes({0x58, 0x00, 0xE9}));
  // A code point above U+FFFF: a surrogate pair (G clef, U+1D11E).
  expect_vector(type("WSTRING"), "\"\xF0\x9D\x84\x9E\"",
                bytes({0x55, 0, 2, 0xD8, 0x34, 0xDD, 0x1E}));
}

TEST(FbdkAsn1, ABrokenPointIsRefusedWithItsReason) {
  std::int32_t n = 0;
  const auto wrong = fbdk::decode_point(type("DINT"), bytes({0x43, 0, 1}), &n);
  EXPECT_EQ(wrong.error, fbdk::Asn1Error::WrongTag);
  EXPECT_EQ(fbdk::tag_name(wrong.tag), "INT");
  EXPECT_EQ(fbdk::decode_point(type("DINT"), bytes({0x44, 0, 1}), &n).error,
            fbdk::Asn1Error::Truncated);
  std::string s;
  EXPECT_EQ(fbdk::decode_point(type("STRING"), bytes({0x50, 0, 9, 'a'}), &s).error,
            fbdk::Asn1Error::Truncated);
  EXPECT_EQ(fbdk::decode_point(type("WSTRING"), bytes({0x55, 0, 1, 0xDC, 0x00}), &s).error,
            fbdk::Asn1Error::BadText);  // a lone low surrogate
  auto sints = DataType::make_array("ARRAY [0..3] OF SINT", &type("SINT"), 0, 4);
  Value a(*sints);
  EXPECT_EQ(fbdk::decode_point(*sints, bytes({0x76, 0, 3, 0x42, 1, 2, 3}), a.data()).error,
            fbdk::Asn1Error::BadLength);
  bool b = false;
  EXPECT_EQ(fbdk::decode_point(type("BOOL"), bytes({0x42}), &b).error, fbdk::Asn1Error::WrongTag);
  // A string longer than the bound a block gave is not sent.
  const std::string long_text(fbdk::kMaxMessageString + 1, 'x');
  std::vector<std::byte> out(fbdk::kMaxMessageString + 8);
  EXPECT_EQ(fbdk::encode_point(type("STRING"), &long_text, out), 0u);
}

TEST(FbdkAsn1, TheManagementFramesAreStringPoints) {
  std::vector<std::byte> frame;
  ASSERT_TRUE(fbdk::append_string("", frame));
  ASSERT_TRUE(fbdk::append_string("<Request ID=\"1\" Action=\"START\"/>", frame));
  EXPECT_EQ(std::vector<std::byte>(frame.begin(), frame.begin() + 6),
            bytes({0x50, 0, 0, 0x50, 0, 32}));
  const auto dst = fbdk::read_string(frame);
  ASSERT_EQ(dst.error, fbdk::Asn1Error::None);
  EXPECT_EQ(dst.text, "");
  const auto req = fbdk::read_string(std::span(frame).subspan(dst.used));
  EXPECT_EQ(req.text, "<Request ID=\"1\" Action=\"START\"/>");
  EXPECT_EQ(fbdk::read_string(std::span(frame).subspan(dst.used, 10)).error,
            fbdk::Asn1Error::Truncated);
}

}  // namespace
}  // namespace jb::rt
