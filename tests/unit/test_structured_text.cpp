// The Structured Text engine on its own: values worked out from IEC 61131-3 (wrap-around of
// the declared type, truncating division, precedence, the loops' edges), the IDE's type rules
// (no narrowing without a conversion), and errors and faults as values naming the line.
#include <gtest/gtest.h>

#include <cmath>

#include "jointblocks/st/program.hpp"

namespace jb::st {
namespace {

struct Vars {
  bool b = false, b2 = false;
  std::int8_t si = 0;
  std::int16_t i = 0, j = 0, k = 0;
  std::int32_t di = 0;
  std::int64_t li = 0;
  std::uint8_t usi = 0;
  std::uint16_t ui = 0;
  std::uint64_t uli = 0;
  rt::Byte by;
  rt::Word w;
  float r = 0.0f;
  double lr = 0.0, lr2 = 0.0;
  Scope scope;
  Vars() {
    scope.add("B", TypeKind::Bool, &b);
    scope.add("B2", TypeKind::Bool, &b2);
    scope.add("SI", TypeKind::Sint, &si);
    scope.add("I", TypeKind::Int, &i);
    scope.add("J", TypeKind::Int, &j);
    scope.add("K", TypeKind::Int, &k);
    scope.add("DI", TypeKind::Dint, &di);
    scope.add("LI", TypeKind::Lint, &li);
    scope.add("USI", TypeKind::Usint, &usi);
    scope.add("UI", TypeKind::Uint, &ui);
    scope.add("ULI", TypeKind::Ulint, &uli);
    scope.add("BT", TypeKind::Byte, &by);
    scope.add("W", TypeKind::Word, &w);
    scope.add("R", TypeKind::Real, &r);
    scope.add("LR", TypeKind::Lreal, &lr);
    scope.add("LR2", TypeKind::Lreal, &lr2);
  }
  /// Compiles and runs `text`; fails the test on an error or a fault.
  void run(const std::string& text) {
    auto code = compile_algorithm(text, scope);
    ASSERT_TRUE(code) << text << "\n" << code.error().message;
    Fault f;
    ASSERT_TRUE(code->run(f)) << text << "\n" << f.message << " (line " << f.line << ")";
  }
  std::string error(const std::string& text) {
    auto code = compile_algorithm(text, scope);
    return code ? std::string("(compiled)") : code.error().message;
  }
};

TEST(StructuredText, IntegerArithmeticWrapsAsTheDeclaredTypeDoes) {
  Vars v;
  v.run("i := 32767; i := i + 1;");
  EXPECT_EQ(v.i, -32768);
  v.run("usi := 255; usi := usi + 1;");
  EXPECT_EQ(v.usi, 0);
  v.run("si := -128; si := -si;");  // the one value without a negation in SINT
  EXPECT_EQ(v.si, -128);
  v.run("ui := 0; ui := ui - 1;");
  EXPECT_EQ(v.ui, 65535);
  v.run("uli := 0; uli := uli - 1;");
  EXPECT_EQ(v.uli, UINT64_MAX);
  // Division truncates towards zero; MOD takes the dividend's sign.
  v.run("i := -7 / 2; j := -7 MOD 2; k := 7 MOD -2;");
  EXPECT_EQ(v.i, -3);
  EXPECT_EQ(v.j, -1);
  EXPECT_EQ(v.k, 1);
  // An INT times an INT is an INT: 300 * 300 wraps before it widens.
  v.run("i := 300; j := 300; di := i * j;");
  EXPECT_EQ(v.di, static_cast<std::int16_t>(90000));
}

TEST(StructuredText, OperatorsBindAsTheStandardsTableSays) {
  Vars v;
  v.run("i := 2 + 3 * 4 - 6 / 2;");
  EXPECT_EQ(v.i, 11);
  v.run("lr := -2.0 ** 2.0;");  // ** before the sign (Ed. 3, table 71)
  EXPECT_EQ(v.lr, -4.0);
  v.run("lr := 2.0 ** 3 ** 2;");  // left to right: (2^3)^2
  EXPECT_EQ(v.lr, 64.0);
  v.run("b := TRUE OR FALSE AND FALSE;");  // AND before OR
  EXPECT_TRUE(v.b);
  v.run("b := TRUE XOR TRUE OR TRUE;");  // XOR before OR
  EXPECT_TRUE(v.b);
  v.run("b := NOT TRUE = FALSE;");  // NOT before =
  EXPECT_TRUE(v.b);
  v.run("i := 5; b := 1 < i AND i <= 5 & i <> 4;");
  EXPECT_TRUE(v.b);
  v.run("bt := BYTE#16#F0; bt := NOT bt AND BYTE#16#3C OR BYTE#2#1;");
  EXPECT_EQ(v.by.bits, 0x0D);
}

TEST(StructuredText, ControlStatementsAndTheirEdges) {
  Vars v;
  v.run("i := 7; IF i < 5 THEN j := 1; ELSIF i < 10 THEN j := 2; ELSE j := 3; END_IF;");
  EXPECT_EQ(v.j, 2);
  const char* cases =
      "CASE i OF 1, 3: j := 10; 4..6: j := 20; -3..-1: j := 30; ELSE j := 40; END_CASE;";
  for (auto [in, out] : {std::pair{3, 10}, {5, 20}, {-2, 30}, {2, 40}, {7, 40}}) {
    v.i = static_cast<std::int16_t>(in);
    v.run(cases);
    EXPECT_EQ(v.j, out) << in;
  }
  v.run("j := 0; FOR i := 10 TO 1 BY -3 DO j := j + i; END_FOR;");  // 10, 7, 4, 1
  EXPECT_EQ(v.j, 22);
  EXPECT_EQ(v.i, -2);  // after the loop: the first value past its end, as FORTE's C++ leaves it
  v.run("j := 0; FOR i := 1 TO 0 DO j := j + 1; END_FOR;");  // runs no time
  EXPECT_EQ(v.j, 0);
  // Up to the type's last value without wrapping into an endless loop.
  v.run("usi := 0; j := 0; FOR usi := 250 TO 255 DO j := j + 1; END_FOR;");
  EXPECT_EQ(v.j, 6);
  // EXIT leaves the innermost loop only.
  v.run(
      "k := 0; FOR i := 1 TO 3 DO FOR j := 1 TO 10 DO IF j > 2 THEN EXIT; END_IF; k := k + 1; "
      "END_FOR; END_FOR;");
  EXPECT_EQ(v.k, 6);
  v.run(
      "k := 0; i := 0; WHILE i < 10 DO i := i + 1; IF i MOD 2 = 0 THEN CONTINUE; END_IF; "
      "k := k + i; END_WHILE;");
  EXPECT_EQ(v.k, 25);  // 1 + 3 + 5 + 7 + 9
  v.run("i := 0; REPEAT i := i + 1; UNTIL i >= 3 END_REPEAT;");
  EXPECT_EQ(v.i, 3);
  v.run("i := 1; RETURN; i := 2;");
  EXPECT_EQ(v.i, 1);
  // Temporaries, and the newer files' frame.
  v.run(
      "ALGORITHM REQ\nVAR_TEMP t : INT := 4; u : INT; END_VAR\nu := t * 2; i := u;\n"
      "END_ALGORITHM");
  EXPECT_EQ(v.i, 8);
  // Comments of every kind.
  v.run("(* a (* *)\ni := 1; // one\n/* two */ j := 2;");
  EXPECT_EQ(v.i + v.j, 3);
}

TEST(StructuredText, FunctionsAndConversions) {
  Vars v;
  v.run("i := MIN(5, -3, 7); j := MAX(i, 2); k := LIMIT(0, 12, 10);");
  EXPECT_EQ(v.i, -3);
  EXPECT_EQ(v.j, 2);
  EXPECT_EQ(v.k, 10);
  v.run("b := TRUE; i := SEL(b, 1, 2); j := MUX(2, 10, 20, 30); k := ABS(-4);");
  EXPECT_EQ(v.i, 2);
  EXPECT_EQ(v.j, 30);
  EXPECT_EQ(v.k, 4);
  v.run("lr := SQRT(2.0); r := LREAL_TO_REAL(lr);");
  EXPECT_EQ(v.lr, std::sqrt(2.0));
  EXPECT_EQ(v.r, static_cast<float>(std::sqrt(2.0)));
  // To an integer: rounded, halves away from zero; TRUNC towards zero.
  v.run("i := LREAL_TO_INT(2.5); j := LREAL_TO_INT(-2.5); di := TRUNC(-2.7);");
  EXPECT_EQ(v.i, 3);
  EXPECT_EQ(v.j, -3);
  EXPECT_EQ(v.di, -2);
  v.run("i := -1; ui := INT_TO_UINT(i); lr := INT_TO_LREAL(i);");
  EXPECT_EQ(v.ui, 65535);
  EXPECT_EQ(v.lr, -1.0);
  v.run("bt := BYTE#2#10010110; bt := ROL(bt, 3); w := SHL(WORD#1, 15);");
  EXPECT_EQ(v.by.bits, 0xB4);
  EXPECT_EQ(v.w.bits, 0x8000);
  // Implicit widening where the standard allows it.
  v.run("i := -5; di := i; lr := i; li := di * 2;");
  EXPECT_EQ(v.di, -5);
  EXPECT_EQ(v.lr, -5.0);
  EXPECT_EQ(v.li, -10);
}

TEST(StructuredText, TypeErrorsNameTheLineAndColumnAsTheIdeWould) {
  Vars v;
  EXPECT_EQ(v.error("i := 1;\nj := lr;"),
            "line 2, column 6: 'J' is INT, the value is LREAL (convert it: LREAL_TO_INT)");
  EXPECT_EQ(v.error("si := 300;"), "line 1, column 7: 300 is not a value of SINT ('SI')");
  // INT + REAL is REAL (INT widens): the assignment is the error.
  EXPECT_EQ(v.error("i := i + r;"),
            "line 1, column 8: 'I' is INT, the value is REAL (convert it: REAL_TO_INT)");
  EXPECT_EQ(v.error("lr := di + r;"),
            "line 1, column 10: DINT and REAL do not mix without a conversion (+)");
  EXPECT_EQ(v.error("x := 1;"), "line 1, column 1: 'X' is not a variable of this block");
  EXPECT_EQ(v.error("i := 1"), "line 1, column 7: expected ';', found the end");
  EXPECT_EQ(v.error("IF b THEN i := 1;"), "line 1, column 18: expected END_IF, found the end");
  EXPECT_EQ(v.error("EXIT;"), "line 1, column 1: EXIT outside a loop");
  EXPECT_EQ(v.error("b := i;"),
            "line 1, column 6: 'B' is BOOL, the value is INT (convert it: INT_TO_BOOL)");
  EXPECT_EQ(v.error("i := 5 MOD 0;"), "line 1, column 8: division by zero");
  EXPECT_EQ(v.error("(* open"), "line 1, column 1: a comment (* is not closed");
}

TEST(StructuredText, FaultsStopTheCodeAndSayWhere) {
  Vars v;
  auto div = compile_algorithm("i := 1;\nj := 0;\nk := i / j;\ni := 2;", v.scope);
  ASSERT_TRUE(div) << div.error().message;
  Fault f;
  EXPECT_FALSE(div->run(f));
  EXPECT_EQ(f.message, "division by zero");
  EXPECT_EQ(f.line, 3);
  EXPECT_EQ(v.i, 1);  // nothing after the fault ran
  auto endless = compile_algorithm("WHILE TRUE DO\n i := i + 1;\nEND_WHILE;", v.scope);
  ASSERT_TRUE(endless);
  Fault g;
  EXPECT_FALSE(endless->run(g));
  EXPECT_NE(g.message.find("budget"), std::string::npos) << g.message;
  EXPECT_EQ(g.line, 1);
}

TEST(StructuredText, Conditions) {
  Vars v;
  auto always = compile_condition("1", v.scope);
  ASSERT_TRUE(always) << always.error().message;
  Fault f;
  EXPECT_TRUE(always->eval(f));
  auto guard = compile_condition("i > 3 AND NOT b", v.scope);
  ASSERT_TRUE(guard) << guard.error().message;
  v.i = 4;
  EXPECT_TRUE(guard->eval(f));
  v.b = true;
  EXPECT_FALSE(guard->eval(f));
  EXPECT_FALSE(compile_condition("i + 1", v.scope));
}

}  // namespace
}  // namespace jb::st
