// IEC 61131-3 literals and values: parse, format, copy.
#include <gtest/gtest.h>

#include <memory>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::rt {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat4 = Eigen::Matrix4d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// A built-in type, or one of the joint blocks' robot types (VEC6, POSE...).
const DataType* type_named(const char* name) {
  const DataType* t = find_builtin_type(name);
  return t ? t : blocks::joint_block_registry().data_type(name);
}

Value parse(const char* type, const char* literal) {
  std::string err;
  Value v = Value::parse(*type_named(type), literal, err);
  EXPECT_EQ(err, "") << type << " " << literal;
  return v;
}

std::string error_of(const char* type, const char* literal) {
  std::string err;
  (void)Value::parse(*type_named(type), literal, err);
  return err;
}

TEST(Literals, Elementary) {
  EXPECT_TRUE(parse("BOOL", "TRUE").as<bool>());
  EXPECT_FALSE(parse("BOOL", "false").as<bool>());
  EXPECT_TRUE(parse("BOOL", "BOOL#1").as<bool>());
  EXPECT_EQ(parse("INT", "-1234").as<std::int16_t>(), -1234);
  EXPECT_EQ(parse("INT", "INT#1_000").as<std::int16_t>(), 1000);
  EXPECT_EQ(parse("UINT", "16#FFFF").as<std::uint16_t>(), 65535);
  EXPECT_EQ(parse("USINT", "2#1010").as<std::uint8_t>(), 10);
  EXPECT_EQ(parse("DINT", "8#777").as<std::int32_t>(), 511);
  EXPECT_EQ(parse("LINT", "-9223372036854775807").as<std::int64_t>(), -9223372036854775807LL);
  EXPECT_EQ(parse("ULINT", "18446744073709551615").as<std::uint64_t>(), 18446744073709551615ULL);
  EXPECT_EQ(parse("BYTE", "16#A5").as<Byte>().bits, 0xA5);
  EXPECT_DOUBLE_EQ(parse("LREAL", "LREAL#0.5").as<double>(), 0.5);
  EXPECT_DOUBLE_EQ(parse("LREAL", "-1.5E3").as<double>(), -1500.0);
  EXPECT_FLOAT_EQ(parse("REAL", "3.25").as<float>(), 3.25f);
  EXPECT_EQ(parse("STRING", "'it$'s $$5$N'").as<std::string>(), "it's $5\n");
  EXPECT_EQ(parse("STRING", "unquoted").as<std::string>(), "unquoted");
  EXPECT_EQ(parse("WSTRING", "\"wide\"").as<std::string>(), "wide");
  EXPECT_EQ(parse("WSTRING", "\"$00E9t$20AC\"").as<std::string>(), "\xC3\xA9t\xE2\x82\xAC");
  EXPECT_NE(error_of("WSTRING", "\"$E9\"").find("not a valid WSTRING"), std::string::npos);
}

TEST(Literals, CharactersAreOneCharacterNotANumber) {
  EXPECT_EQ(parse("CHAR", "'a'").as<std::uint8_t>(), 'a');
  EXPECT_EQ(parse("CHAR", "CHAR#'b'").as<std::uint8_t>(), 'b');
  EXPECT_EQ(parse("CHAR", "'$41'").as<std::uint8_t>(), 'A');
  EXPECT_EQ(parse("CHAR", "'$''").as<std::uint8_t>(), '\'');
  EXPECT_EQ(parse("WCHAR", "\"\xC3\xA9\"").as<std::uint16_t>(), 0xE9);  // UTF-8 for U+00E9
  EXPECT_EQ(parse("WCHAR", "WCHAR#\"$20AC\"").as<std::uint16_t>(), 0x20AC);
  EXPECT_EQ(parse("CHAR", "'a'").to_string(), "'a'");
  EXPECT_EQ(parse("CHAR", "'$0A'").to_string(), "'$0A'");
  EXPECT_EQ(parse("CHAR", "'$$'").to_string(), "'$$'");
  EXPECT_EQ(parse("WCHAR", "\"\xC3\xA9\"").to_string(), "\"$00E9\"");
  EXPECT_EQ(parse("WCHAR", "\"z\"").to_string(), "\"z\"");
  for (const char* bad : {"'ab'", "''", "65", "\"a\""})
    EXPECT_NE(error_of("CHAR", bad).find("one character"), std::string::npos) << bad;
  for (const char* bad :
       {"\"ab\"", "'a'", "\"\xF0\x9F\x98\x80\"", "\"$D800\""})  // past the BMP, half a pair
    EXPECT_NE(error_of("WCHAR", bad).find("one character"), std::string::npos) << bad;
  // Generic ports: a CHAR is ANY_CHAR and ANY_CHARS, no ANY_INT or ANY_NUM.
  const DataType& ch = *find_builtin_type("CHAR");
  EXPECT_TRUE(find_builtin_type("ANY_CHAR")->accepts(ch));
  EXPECT_TRUE(find_builtin_type("ANY_CHARS")->accepts(*find_builtin_type("STRING")));
  EXPECT_FALSE(find_builtin_type("ANY_INT")->accepts(ch));
  EXPECT_FALSE(find_builtin_type("ANY_NUM")->accepts(*find_builtin_type("WCHAR")));
  EXPECT_FALSE(ch.is_numeric());
}

TEST(Literals, Time) {
  EXPECT_EQ(parse("TIME", "T#1ms").as<Time>().ns, 1'000'000);
  EXPECT_EQ(parse("TIME", "TIME#1.5s").as<Time>().ns, 1'500'000'000);
  EXPECT_EQ(parse("TIME", "t#1h2m3s4ms5us6ns").as<Time>().ns,
            3600'000'000'000LL + 120'000'000'000LL + 3'000'000'000LL + 4'000'000 + 5'000 + 6);
  EXPECT_EQ(parse("TIME", "T#-10ms").as<Time>().ns, -10'000'000);
  EXPECT_EQ(parse("TIME", "T#1d").as<Time>().ns, 86400'000'000'000LL);
  EXPECT_EQ(parse("TIME", "T#1s_500ms").as<Time>().ns, 1'500'000'000);
  EXPECT_EQ(Value::of(Time{1'500'000'000}).to_string(), "T#1s500ms");
}

TEST(Literals, DatesAndTimesOfDay) {
  auto ns = [](const char* type, const char* literal) {
    const DataType* t = find_builtin_type(type);
    std::uint64_t v = 0;
    const std::string err = t->parse(literal, &v);
    EXPECT_EQ(err, "") << type << " " << literal;
    return v;
  };
  constexpr std::uint64_t kDay = 86'400'000'000'000ULL;
  EXPECT_EQ(ns("DATE", "D#1970-01-02"), kDay);
  // 2024-02-29 is day 19782 of the epoch (a leap day).
  EXPECT_EQ(ns("DATE", "DATE#2024-02-29"), 19782 * kDay);
  EXPECT_EQ(ns("LDATE", "LD#2024-02-29"), 19782 * kDay);
  EXPECT_EQ(ns("TIME_OF_DAY", "TOD#12:30:15.25"),
            ((12ULL * 60 + 30) * 60 + 15) * 1'000'000'000 + 250'000'000);
  EXPECT_EQ(ns("TOD", "TIME_OF_DAY#00:00:00"), 0u);
  EXPECT_EQ(ns("DT", "DT#2024-02-29-12:30:15.25"),
            19782 * kDay + ((12ULL * 60 + 30) * 60 + 15) * 1'000'000'000 + 250'000'000);
  EXPECT_EQ(ns("DATE_AND_TIME", "1000"), 1000u);  // nanoseconds, as boot files may carry them
  for (const char* type : {"DATE", "TOD", "DT"}) {
    const DataType* t = find_builtin_type(type);
    Value v(*t);
    const char* literal = std::string(type) == "DATE"  ? "D#1999-12-31"
                          : std::string(type) == "TOD" ? "TOD#23:59:59.000000001"
                                                       : "DT#2038-01-19-03:14:08.5";
    ASSERT_EQ(t->parse(literal, v.data()), "");
    EXPECT_EQ(t->format(v.data()), literal);  // and back
  }
  std::uint64_t v = 0;
  for (const char* bad : {"D#2023-02-29", "D#2024-13-01", "TOD#24:00:00", "TOD#12:60:00",
                          "DT#2024-01-01", "D#2024-01-01x", "TOD#1:2"}) {
    const char* type = bad[0] == 'D' && bad[1] == '#' ? "DATE" : bad[1] == 'O' ? "TOD" : "DT";
    EXPECT_NE(find_builtin_type(type)->parse(bad, &v), "") << bad;
  }
  EXPECT_NE(find_builtin_type("DATE")->parse("TOD#12:00:00", &v), "");  // the wrong type's prefix
}

TEST(Literals, ArraysAndRobotTypes) {
  const Value v = parse("VEC6", "[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]");
  EXPECT_EQ(v.as<Vec6>()(5), 6.0);
  const Value partial = parse("VEC6", "[1.0, 2.0]");
  EXPECT_EQ(partial.as<Vec6>()(1), 2.0);
  EXPECT_EQ(partial.as<Vec6>()(2), 0.0);
  EXPECT_EQ(type_named("POSE")->size(), sizeof(Mat4));
  EXPECT_EQ(type_named("MAT6")->size(), sizeof(Mat6));
  EXPECT_EQ(&type_of<Mat6>(), type_named("mat6"));  // one object per name, any case
  EXPECT_EQ(find_builtin_type("VEC6"), nullptr);    // the joint blocks', not the runtime's
  EXPECT_EQ(Value::of(Vec6::Ones().eval()).to_string(), "[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]");
}

TEST(Literals, StructuredTypes) {
  auto t = DataType::make_struct("POINT", {{"x", find_builtin_type("LREAL"), 0},
                                           {"ok", find_builtin_type("BOOL"), 0},
                                           {"label", find_builtin_type("STRING"), 0}});
  std::string err;
  Value v = Value::parse(*t, "(x := 2.5, ok := TRUE, label := 'a')", err);
  ASSERT_EQ(err, "");
  EXPECT_EQ(v.to_string(), "(x := 2.5, ok := TRUE, label := 'a')");
  Value w = v;
  EXPECT_TRUE(w == v);
  EXPECT_NE(t->parse("(y := 1)", w.data()).find("no field y"), std::string::npos);
}

TEST(Literals, AStructStartsFromItsFieldsInitialValues) {
  auto t = DataType::make_struct("COUNTED", {{"n", find_builtin_type("INT"), 0, "INT#-5"},
                                             {"label", find_builtin_type("STRING"), 0, "'a'"},
                                             {"x", find_builtin_type("LREAL"), 0}});
  EXPECT_EQ(Value(*t).to_string(), "(n := -5, label := 'a', x := 0.0)");
}

TEST(Literals, BadOnesSayWhy) {
  EXPECT_EQ(error_of("INT", "40000"), "'40000' is not a valid INT literal");
  EXPECT_EQ(error_of("BOOL", "maybe"), "'maybe' is not a valid BOOL literal");
  EXPECT_EQ(error_of("TIME", "T#1parsec"), "'T#1parsec' is not a valid TIME literal");
  EXPECT_EQ(error_of("LREAL", "1.0.0"), "'1.0.0' is not a valid LREAL literal");
  EXPECT_NE(error_of("VEC6", "[1,2,3,4,5,6,7]").find("7 values for 6"), std::string::npos);
  EXPECT_NE(error_of("VEC6", "[1, x]").find("element 1"), std::string::npos);
}

TEST(Literals, ArraysOfTextKeepTheirQuotesAndEscapes) {
  // A $ before a quote, a comma or a quote of the other kind inside an element: one element.
  static const std::unique_ptr<DataType> chars =
      DataType::make_array("ARRAY [0..2] OF CHAR", find_builtin_type("CHAR"), 0, 3);
  std::string err;
  Value c = Value::parse(*chars, "['$$', '$'', ',']", err);
  ASSERT_EQ(err, "");
  EXPECT_EQ(c.to_string(), "['$$', '$'', ',']");
  Value again = Value::parse(*chars, c.to_string(), err);
  ASSERT_EQ(err, "");
  EXPECT_TRUE(c == again);
  static const std::unique_ptr<DataType> wide =
      DataType::make_array("ARRAY [0..1] OF WSTRING", find_builtin_type("WSTRING"), 0, 2);
  Value w = Value::parse(*wide, "[\"a, 'b\", \"$\"c\"]", err);
  ASSERT_EQ(err, "");
  EXPECT_EQ(static_cast<const std::string*>(w.data())[0], "a, 'b");
  EXPECT_EQ(static_cast<const std::string*>(w.data())[1], "\"c");
}

TEST(Values, FormatRoundTrips) {
  for (auto [type, lit] :
       std::vector<std::pair<const char*, const char*>>{{"BOOL", "TRUE"},
                                                        {"SINT", "-5"},
                                                        {"UDINT", "4000000000"},
                                                        {"LREAL", "0.1"},
                                                        {"TIME", "T#2m3s"},
                                                        {"STRING", "'a$'b'"},
                                                        {"WORD", "16#BEEF"},
                                                        {"CHAR", "'$''"},
                                                        {"CHAR", "'$FF'"},
                                                        {"WCHAR", "\"$20AC\""}}) {
    const Value v = parse(type, lit);
    const Value w = parse(type, v.to_string().c_str());
    EXPECT_TRUE(v == w) << type << " " << lit << " -> " << v.to_string();
  }
}

}  // namespace
}  // namespace jb::rt
