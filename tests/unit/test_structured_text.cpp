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
  std::uint8_t usi = 0, ch = 0;
  std::uint16_t ui = 0, wch = 0;
  std::uint64_t uli = 0;
  rt::Byte by;
  rt::Word w;
  float r = 0.0f;
  double lr = 0.0, lr2 = 0.0;
  rt::Dword dw;
  rt::Lword lw;
  rt::Time t, t2;
  std::uint64_t date = 0, tod = 0, dt = 0;  // the runtime's layout of DATE, TOD, DT
  std::string str, str2, ws;
  Scope scope;
  Vars() {
    scope.add("DW", TypeKind::Dword, &dw);
    scope.add("LW", TypeKind::Lword, &lw);
    scope.add("TM", TypeKind::Time, &t);
    scope.add("TM2", TypeKind::Time, &t2);
    scope.add("DA", engine_kind(*rt::find_builtin_type("DATE")), &date);
    scope.add("TD", engine_kind(*rt::find_builtin_type("TIME_OF_DAY")), &tod);
    scope.add("DT1", engine_kind(*rt::find_builtin_type("DT")), &dt);
    scope.add("C", engine_kind(*rt::find_builtin_type("CHAR")), &ch);
    scope.add("WC", engine_kind(*rt::find_builtin_type("WCHAR")), &wch);
    scope.add("S", TypeKind::String, &str);
    scope.add("S2", TypeKind::String, &str2);
    scope.add("WS", TypeKind::Wstring, &ws);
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
  // The same of `t := v op w` (one statement, fused at compile time): it wraps as t's type.
  v.run("j := 300; k := 200; i := j * k; si := 100; si := si + si; usi := 3; usi := usi - 5;");
  EXPECT_EQ(v.i, static_cast<std::int16_t>(60000));
  EXPECT_EQ(v.si, static_cast<std::int8_t>(200));
  EXPECT_EQ(v.usi, 254);
  v.run("j := -32768; k := 1; i := j - k; uli := 2; uli := uli * uli;");
  EXPECT_EQ(v.i, 32767);
  EXPECT_EQ(v.uli, 4u);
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

TEST(StructuredText, StringsAndTheStandardsStringFunctions) {
  Vars v;
  // Literals with the standard's $ escapes; a WSTRING's $hhhh is a code point (UTF-8 here).
  v.run("s := 'it$'s $$5$N'; ws := \"$00E9t$00E9\";");
  EXPECT_EQ(v.str, "it's $5\n");
  EXPECT_EQ(v.ws, "\xC3\xA9t\xC3\xA9");
  v.run("s := '$L$P$R$T$41$$';");
  EXPECT_EQ(v.str, "\n\f\r\tA$");
  v.run("s := 'ABCDE'; s2 := LEFT(s, ULINT#16#FFFFFFFFFFFFFFFF);");
  EXPECT_EQ(v.str2, "ABCDE");  // past LINT's range is still past the end
  v.run("s := 'ABCDE'; i := LEN(s); s2 := LEFT(s, 2);");
  EXPECT_EQ(v.i, 5);
  EXPECT_EQ(v.str2, "AB");
  v.run("s2 := RIGHT(s, 3);");
  EXPECT_EQ(v.str2, "CDE");
  v.run("s2 := MID(s, 2, 2);");  // two from the 2nd (positions count from 1)
  EXPECT_EQ(v.str2, "BC");
  v.run("s2 := INSERT(s, 'xy', 2);");  // after the 2nd
  EXPECT_EQ(v.str2, "ABxyCDE");
  v.run("s2 := DELETE(s, 3, 2);");  // three from the 2nd
  EXPECT_EQ(v.str2, "AE");
  v.run("s2 := REPLACE(s, 'z', 2, 3);");  // two from the 3rd replaced by 'z'
  EXPECT_EQ(v.str2, "ABzE");
  v.run("s2 := CONCAT(s, '-', 'F', '');");
  EXPECT_EQ(v.str2, "ABCDE-F");
  v.run("i := FIND(s, 'CD'); j := FIND(s, 'X'); di := LEN('');");
  EXPECT_EQ(v.i, 3);
  EXPECT_EQ(v.j, 0);
  EXPECT_EQ(v.di, 0);
  // The edges: lengths and positions past the string are clamped to it, never a fault.
  v.run("s2 := LEFT(s, 99); s := MID(s2, 5, 4);");
  EXPECT_EQ(v.str2, "ABCDE");
  EXPECT_EQ(v.str, "DE");
  v.run("s := 'ABCDE'; s2 := MID(s, 2, 9);");
  EXPECT_EQ(v.str2, "");
  v.run("s2 := LEFT(s, -1); i := LEN(RIGHT(s, 0));");
  EXPECT_EQ(v.str2, "");
  EXPECT_EQ(v.i, 0);
  v.run("s2 := DELETE(s, 10, 4);");
  EXPECT_EQ(v.str2, "ABC");
  // A string assigned to itself through a function: the function's result, not a torn copy.
  v.run("s := 'ab'; s := CONCAT(s, s, s);");
  EXPECT_EQ(v.str, "ababab");
  // Comparisons byte by byte; SEL and MUX of strings.
  v.run("s := 'abc'; s2 := 'abd'; b := s < s2; b2 := s = 'abc';");
  EXPECT_TRUE(v.b);
  EXPECT_TRUE(v.b2);
  v.run("s2 := SEL(b, 'no', 'yes'); s := MUX(2, 'a', 'b', 'c');");
  EXPECT_EQ(v.str2, "yes");
  EXPECT_EQ(v.str, "c");
  // Conversions through the runtime's literals.
  v.run("i := -42; s := INT_TO_STRING(i); lr := STRING_TO_LREAL('2.5'); j := STRING_TO_INT(s);");
  EXPECT_EQ(v.str, "-42");
  EXPECT_EQ(v.lr, 2.5);
  EXPECT_EQ(v.j, -42);
  v.run("s := BOOL_TO_STRING(TRUE); ws := STRING_TO_WSTRING(s);");
  EXPECT_EQ(v.str, "TRUE");
  EXPECT_EQ(v.ws, "TRUE");
  // Typed the IDE's way.
  EXPECT_NE(v.error("s := 5;").find("a number (write a STRING literal)"), std::string::npos);
  EXPECT_NE(v.error("i := s;").find("STRING_TO_INT"), std::string::npos);
  EXPECT_NE(v.error("s := ws;").find("WSTRING_TO_STRING"), std::string::npos);
  EXPECT_NE(v.error("s := s + 'x';").find("not a number"), std::string::npos);
  EXPECT_NE(v.error("s := CONCAT(s, ws);").find("a STRING and a WSTRING"), std::string::npos);
  EXPECT_NE(v.error("s := 'abc").find("not closed"), std::string::npos);
  EXPECT_NE(v.error("s := '$Q';").find("not an escape"), std::string::npos);
  // Text that is not a value of the type converted to is a fault naming the line.
  auto code = compile_algorithm("i := 1;\ni := STRING_TO_INT('x1');", v.scope);
  ASSERT_TRUE(code) << code.error().message;
  Fault f;
  EXPECT_FALSE(code->run(f));
  EXPECT_EQ(f.line, 2);
}

TEST(StructuredText, DurationsAndDatesAsTheStandardComputesThem) {
  Vars v;
  v.run("tm := T#1h2m3s4ms; tm2 := TIME#-1.5s;");
  EXPECT_EQ(v.t.ns, ((3600LL + 120 + 3) * 1000 + 4) * 1'000'000);
  EXPECT_EQ(v.t2.ns, -1'500'000'000);
  v.run("tm := T#1s + T#250ms; tm2 := tm - T#2s;");
  EXPECT_EQ(v.t.ns, 1'250'000'000);
  EXPECT_EQ(v.t2.ns, -750'000'000);
  v.run("tm := T#1s * 3; tm2 := 2 * T#1ms; i := 4; tm := tm / i;");
  EXPECT_EQ(v.t2.ns, 2'000'000);
  EXPECT_EQ(v.t.ns, 750'000'000);
  v.run("tm := T#1s * 0.25; tm2 := -tm; b := tm2 < T#0s; b2 := tm >= T#250ms;");
  EXPECT_EQ(v.t.ns, 250'000'000);
  EXPECT_EQ(v.t2.ns, -250'000'000);
  EXPECT_TRUE(v.b);
  EXPECT_TRUE(v.b2);
  v.run("tm := MAX(T#1s, T#2s, T#500ms);");
  EXPECT_EQ(v.t.ns, 2'000'000'000);
  v.run("tm := MIN(T#1s, T#-2s, T#500ms);");
  EXPECT_EQ(v.t.ns, -2'000'000'000);
  v.run("tm2 := LIMIT(T#0s, T#-3s, T#1s); tm := ABS(tm2 - T#1s);");
  EXPECT_EQ(v.t2.ns, 0);
  EXPECT_EQ(v.t.ns, 1'000'000'000);
  // A duration wraps as LINT does, and even the one without a negation is written out.
  v.run("tm := T#1ns * LINT#-9223372036854775808; s := TIME_TO_STRING(tm);");
  EXPECT_EQ(v.t.ns, INT64_MIN);
  EXPECT_EQ(v.str, "T#-106751d23h47m16s854ms775us808ns");
  // Written in ST a duration has its units, a date its dashes; T and D are prefixes only.
  EXPECT_NE(v.error("tm := T#100;").find("T#100 is not a TIME"), std::string::npos);
  EXPECT_NE(v.error("da := D#5;").find("D#5 is not a DATE"), std::string::npos);
  EXPECT_NE(v.error("tm := T#300000d;").find("is not a TIME"), std::string::npos);
  EXPECT_NE(v.error("VAR_TEMP x : T; END_VAR").find("an elementary type"), std::string::npos);
  // Dates: the runtime's nanoseconds since 1970 (since midnight for a time of day).
  v.run("da := D#1996-08-12; td := TOD#06:06:06.5; dt1 := DT#1989-06-15-13:56:14.77;");
  EXPECT_EQ(v.date, 839'808'000ULL * 1'000'000'000);  // date -u -d 1996-08-12 +%s
  EXPECT_EQ(v.tod, (6ULL * 3600 + 6 * 60 + 6) * 1'000'000'000 + 500'000'000);
  EXPECT_EQ(v.dt, 613'922'174ULL * 1'000'000'000 + 770'000'000);  // 1989-06-15 13:56:14 UTC
  v.run("td := td + T#1h; tm := TOD#12:00:00 - TOD#11:59:59; tm2 := DT1 - DT#1989-06-15-00:00:00;");
  EXPECT_EQ(v.tod, (7ULL * 3600 + 6 * 60 + 6) * 1'000'000'000 + 500'000'000);
  EXPECT_EQ(v.t.ns, 1'000'000'000);
  EXPECT_EQ(v.t2.ns, (13LL * 3600 + 56 * 60 + 14) * 1'000'000'000 + 770'000'000);
  // A time of day stays within its day, both ways.
  v.run("td := TOD#23:00:00 + T#2h; b := td < TOD#02:00:00;");
  EXPECT_EQ(v.tod, 3600ULL * 1'000'000'000);
  EXPECT_TRUE(v.b);
  v.run("td := TOD#00:30:00 - T#1h; tm := td - TOD#23:00:00;");
  EXPECT_EQ(v.tod, (23ULL * 3600 + 30 * 60) * 1'000'000'000);
  EXPECT_EQ(v.t.ns, 30LL * 60 * 1'000'000'000);
  v.run("td := TOD#12:00:00 + T#-3d12h;");  // whole days drop out
  EXPECT_EQ(v.tod, 0u);
  v.run("b := D#2024-01-31 < D#2024-02-01; s := TIME_TO_STRING(T#1m30s);");
  EXPECT_TRUE(v.b);
  EXPECT_EQ(v.str, "T#1m30s");
  // Typed: a TIME is no number, a date no TIME, and a wrong literal is named.
  EXPECT_NE(v.error("tm := 5;").find("a number (write a TIME literal)"), std::string::npos);
  EXPECT_NE(v.error("tm := da;").find("is TIME, the value is DATE"), std::string::npos);
  EXPECT_NE(v.error("tm := T#1s * T#1s;").find("not one of the standard's TIME"),
            std::string::npos);
  EXPECT_NE(v.error("da := da + T#1s;").find("not one of the standard's TIME"), std::string::npos);
  EXPECT_NE(v.error("td := TOD#06:06:66;").find("TOD#06:06:66 is not a TIME_OF_DAY"),
            std::string::npos);
  EXPECT_NE(v.error("li := TIME_TO_LINT(tm);").find("TIME_IN_MS_TO_LINT"), std::string::npos);
  // 4diac's TIME_IN_<unit>_TO_<type>: counted towards zero, wrapping as the type does.
  v.run(
      "li := TIME_IN_MS_TO_LINT(T#1.5s); di := TIME_IN_S_TO_DINT(T#-1.5s); "
      "lr := TIME_IN_US_TO_LREAL(T#1.5ms); lr2 := TIME_IN_S_TO_LREAL(T#-250ms);");
  EXPECT_EQ(v.li, 1500);
  EXPECT_EQ(v.di, -1);
  EXPECT_EQ(v.lr, 1500.0);
  EXPECT_EQ(v.lr2, -0.25);
  v.run(
      "di := TIME_IN_NS_TO_DINT(T#3s); uli := TIME_IN_MS_TO_ULINT(T#-1ms); "
      "tm := T#1d2h; li := TIME_IN_S_TO_LINT(tm);");
  EXPECT_EQ(v.di, static_cast<std::int32_t>(3'000'000'000LL - (1LL << 32)));
  EXPECT_EQ(v.uli, std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(v.li, 26 * 3600);
  EXPECT_NE(v.error("i := TIME_IN_MS_TO_INT(tm);").find("unknown function"), std::string::npos);
  EXPECT_NE(v.error("li := TIME_IN_MS_TO_LINT(5);").find("a number (write a TIME literal)"),
            std::string::npos)
      << v.error("li := TIME_IN_MS_TO_LINT(5);");
  // A date and time split into its day and its time of day, and joined again.
  v.run(
      "da := DT_TO_DATE(DT#1989-06-15-13:56:14.77); td := DATE_AND_TIME_TO_TIME_OF_DAY("
      "DT#1989-06-15-13:56:14.77); dt1 := CONCAT_DATE_TOD(D#1996-08-12, TOD#06:06:06.5);");
  const std::uint64_t into_day = (13ULL * 3600 + 56 * 60 + 14) * 1'000'000'000 + 770'000'000;
  EXPECT_EQ(v.date, 613'922'174ULL * 1'000'000'000 + 770'000'000 - into_day);
  EXPECT_EQ(v.tod, into_day);
  EXPECT_EQ(v.dt, 839'808'000ULL * 1'000'000'000 + (6ULL * 3600 + 6 * 60 + 6) * 1'000'000'000 +
                      500'000'000);
  EXPECT_NE(v.error("da := DT_TO_DATE(da);").find("is DATE_AND_TIME, the value is DATE"),
            std::string::npos)
      << v.error("da := DT_TO_DATE(da);");
  auto code = compile_algorithm("i := 0;\ntm := T#1s / i;", v.scope);
  ASSERT_TRUE(code) << code.error().message;
  Fault f;
  EXPECT_FALSE(code->run(f));
  EXPECT_EQ(f.line, 2);
  EXPECT_EQ(f.message, "division by zero");
}

TEST(StructuredText, PartialAccessToBitStrings) {
  Vars v;
  v.run("w := 16#00F0; b := w.4; b2 := w.%X3; bt := w.%B0;");
  EXPECT_TRUE(v.b);
  EXPECT_FALSE(v.b2);
  EXPECT_EQ(v.by.bits, 0xF0);
  v.run("w.0 := TRUE; w.%X4 := FALSE; w.%B1 := 16#AB;");
  EXPECT_EQ(v.w.bits, 0xABE1);
  v.run("lw := 16#1122334455667788; dw := lw.%D1; w := lw.%W0; b := lw.63;");
  EXPECT_EQ(v.dw.bits, 0x11223344u);
  EXPECT_EQ(v.w.bits, 0x7788);
  EXPECT_FALSE(v.b);
  v.run("lw.%D0 := 16#FFFFFFFF; lw.63 := TRUE;");
  EXPECT_EQ(v.lw.bits, 0x91223344FFFFFFFFull);
  EXPECT_NE(v.error("b := w.16;").find("has 16 bits, 0 to 15"), std::string::npos);
  EXPECT_NE(v.error("b := w.%X4294967299;").find("has 16 bits, 0 to 15"), std::string::npos);
  EXPECT_NE(v.error("b := w.%D0;").find("no DWORD parts"), std::string::npos);
  EXPECT_NE(v.error("b := i.3;").find("partial access is to a bit string"), std::string::npos);
  EXPECT_NE(v.error("w.3 := 5;").find("BOOL"), std::string::npos);
}

TEST(StructuredText, TheOperatorsAsFunctionsAndComparisonsOfMoreThanTwo) {
  Vars v;
  v.run("i := 3; j := 2; k := 1; b := GT(i, j, k); b2 := GT(i, k, j);");
  EXPECT_TRUE(v.b);
  EXPECT_FALSE(v.b2);
  v.run("b := EQ(i, 3, i); b2 := LE(k, j, j, i);");
  EXPECT_TRUE(v.b);
  EXPECT_TRUE(v.b2);
  v.run("b := NE(i, j); b2 := LT(1.0, lr, 2.0);");
  EXPECT_TRUE(v.b);
  EXPECT_FALSE(v.b2);  // lr is 0.0
  v.run("i := ADD(i, j, k, 4); j := MUL(2, 3, j); k := SUB(10, 4); di := MOVE(i);");
  EXPECT_EQ(v.i, 10);
  EXPECT_EQ(v.j, 12);
  EXPECT_EQ(v.k, 6);
  EXPECT_EQ(v.di, 10);
  v.run("i := DIV(7, 2); j := MOD(7, 2); tm := ADD(T#1s, T#2s);");
  EXPECT_EQ(v.i, 3);
  EXPECT_EQ(v.j, 1);
  EXPECT_EQ(v.t.ns, 3'000'000'000);
  EXPECT_NE(v.error("b := GT(i, s);").find("do not mix"), std::string::npos);
  EXPECT_NE(v.error("b := NE(i, j, k);").find("takes two arguments"), std::string::npos);
}

TEST(StructuredText, CaseLabelsAreIntegersOfTheSelectorsType) {
  Vars v;
  v.run("i := 5; CASE i OF INT#5: j := 1; ELSE j := 2; END_CASE;");
  EXPECT_EQ(v.j, 1);
  EXPECT_NE(v.error("CASE i OF 'abc': j := 1; END_CASE;"), "(compiled)");
  EXPECT_NE(v.error("CASE i OF STRING#'abc': j := 1; END_CASE;").find("a CASE label must be"),
            std::string::npos);
  for (const char* bad :
       {"CASE i OF T#5ms: j := 1; END_CASE;", "CASE si OF LINT#100000: j := 1; END_CASE;",
        "CASE i OF BOOL#TRUE: j := 1; END_CASE;"})
    EXPECT_NE(v.error(bad).find("a CASE label must be an integer literal"), std::string::npos)
        << bad << ": " << v.error(bad);
}

TEST(StructuredText, DeepTextIsAnErrorNotAStackOverflow) {
  // What the fuzzer found: a few thousand '(' overflowed the parser's stack.
  Vars v;
  EXPECT_NE(v.error("i := " + std::string(5000, '(') + "1" + std::string(5000, ')') + ";")
                .find("nested more than 64 levels deep"),
            std::string::npos);
  EXPECT_NE(
      v.error("b := " + std::string(3000, '-') + "i > 0;").find("nested more than 64 levels deep"),
      std::string::npos);
  std::string ifs, ends;
  for (int k = 0; k < 100; ++k) {
    ifs += "IF b THEN ";
    ends += " END_IF;";
  }
  EXPECT_NE(v.error(ifs + "i := 1;" + ends).find("nested more than 64 levels deep"),
            std::string::npos);
  std::string sum = "i := 1";
  for (int k = 0; k < 200; ++k) sum += " + 1";
  EXPECT_NE(v.error(sum + ";").find("more than 128 operators"), std::string::npos);
  // And an integer exponent is the real it is (the fuzzer saw its storage read as a double).
  v.run("i := 3; lr := 2.0 ** i; r := REAL#10.0 ** di;");
  EXPECT_EQ(v.lr, 8.0);
  EXPECT_EQ(v.r, 1.0f);  // di is 0
  // Real code is far inside the limits: 60 parentheses and 100 operators compile and run.
  v.run("i := " + std::string(60, '(') + "1" + std::string(60, ')') + ";");
  EXPECT_EQ(v.i, 1);
  std::string hundred = "i := 0";
  for (int k = 0; k < 100; ++k) hundred += " + 1";
  v.run(hundred + ";");
  EXPECT_EQ(v.i, 100);
}

TEST(StructuredText, TemporariesOfEveryKindStartFromTheirInitialValueEachRun) {
  Vars v;
  const std::string text =
      "VAR_TEMP n : STRING := 'x'; d : TIME := T#5ms; END_VAR\n"
      "n := CONCAT(n, s); d := d + tm; s := n; tm := d;";
  auto code = compile_algorithm(text, v.scope);
  ASSERT_TRUE(code) << code.error().message;
  v.str = "a";
  v.t.ns = 0;
  Fault f;
  ASSERT_TRUE(code->run(f));
  EXPECT_EQ(v.str, "xa");
  EXPECT_EQ(v.t.ns, 5'000'000);
  ASSERT_TRUE(code->run(f));
  EXPECT_EQ(v.str, "xxa");  // n began at 'x' again
  EXPECT_EQ(v.t.ns, 10'000'000);
}

TEST(StructuredText, ACallOnLiteralsOnlyIsBuiltForTheTypeItsUseAsksFor) {
  // Built after the call is parsed (found by the fuzzer: its check read the parser's locals,
  // gone by then; ASan sees it in CI).
  Vars v;
  v.run("w := ROL(77, 1); lr := MAX(1.5, 2.5, -1.0); i := SEL(TRUE, 3, 4);");
  EXPECT_EQ(v.w.bits, 154);
  EXPECT_EQ(v.lr, 2.5);
  EXPECT_EQ(v.i, 4);
  // The deferred build's own checks, for the type asked for.
  EXPECT_NE(v.error("lr := ROL(77, 1);").find("ROL of LREAL (a bit string)"), std::string::npos);
  EXPECT_EQ(v.error("i := WSTRING#7;"), "line 1, column 6: WSTRING#7 is not a value of WSTRING");
}

TEST(StructuredText, CharAndWcharAreCharactersNotNumbers) {
  Vars v;
  // Literals: 'a' and CHAR#'a' for a CHAR, "é" (its UTF-8 bytes) for a WCHAR.
  v.run("c := 'a'; b := c = 'a'; b2 := c < CHAR#'b';");
  EXPECT_EQ(v.ch, 'a');
  EXPECT_TRUE(v.b);
  EXPECT_TRUE(v.b2);
  v.run("wc := \"\xC3\xA9\"; ui := WCHAR_TO_UINT(wc);");  // U+00E9, two bytes of UTF-8
  EXPECT_EQ(v.wch, 0xE9);
  EXPECT_EQ(v.ui, 0xE9);
  // Conversions: to and from the code, and to and from a string of one character.
  v.run("c := USINT_TO_CHAR(66); usi := CHAR_TO_USINT(c) + 1; bt := CHAR_TO_BYTE(C);");
  EXPECT_EQ(v.ch, 'B');
  EXPECT_EQ(v.usi, 67);
  EXPECT_EQ(v.by.bits, 66);
  v.run("s := CONCAT(CHAR_TO_STRING(c), 'x'); c := STRING_TO_CHAR('zy');");
  EXPECT_EQ(v.str, "Bx");
  EXPECT_EQ(v.ch, 'z');
  v.run(
      "c := STRING_TO_CHAR(''); wc := WSTRING_TO_WCHAR(\"\xE2\x82\xAC\"); ws := "
      "WCHAR_TO_WSTRING(wc);");
  EXPECT_EQ(v.ch, 0);
  EXPECT_EQ(v.wch, 0x20AC);  // the euro sign, three bytes of UTF-8
  EXPECT_EQ(v.ws, "\xE2\x82\xAC");
  v.run("c := INT_TO_CHAR(321);");  // wraps as a byte, as any conversion to an 8-bit type
  EXPECT_EQ(v.ch, 321 - 256);
  // Refused, naming what is wrong.
  EXPECT_NE(v.error("c := c + c;").find("'+' of CHAR (not a number)"), std::string::npos);
  EXPECT_NE(v.error("c := c + 1;").find("is CHAR; 1 is a number"), std::string::npos);
  EXPECT_NE(v.error("c := 65;").find("is CHAR; 65 is a number"), std::string::npos);
  EXPECT_NE(v.error("c := 'ab';").find("the literal is not one character"), std::string::npos);
  EXPECT_NE(v.error("usi := c;").find("convert it: CHAR_TO_USINT"), std::string::npos);
  EXPECT_NE(v.error("c := CHAR#'ab';").find("CHAR# before one character"), std::string::npos);
  EXPECT_NE(v.error("ws := CHAR_TO_WSTRING(c);").find("not offered"), std::string::npos);
  EXPECT_EQ(v.error("c := \"a\";"),
            "line 1, column 6: 'C' is CHAR: its literal is in 'single quotes'");
  // Among characters, a string literal in the functions is a character too, as in c = 'a'.
  v.b = true;
  v.run("c := 'q'; b2 := EQ(c, 'q', CHAR#'q'); c := SEL(b, c, 'z');");
  EXPECT_EQ(v.ch, 'z');
  EXPECT_TRUE(v.b2);
  EXPECT_NE(v.error("lr := CHAR_TO_LREAL(c);").find("an integer, a bit string or a string"),
            std::string::npos);
}

TEST(StructuredText, ArraysOfStringsInVarTemp) {
  Vars v;
  // Initial values, the rest empty; elements read, assigned and passed to string functions; and
  // every run starts again from the initial values.
  auto code = compile_algorithm(
      "VAR_TEMP names : ARRAY [1..3] OF STRING := ['ab', 'c']; END_VAR\n"
      "names[3] := CONCAT(names[1], names[2]);\n"
      "FOR i := 1 TO 3 DO s := CONCAT(s, names[i], '|'); END_FOR;\n"
      "names[1] := 'zz'; i := LEN(names[3]);",
      v.scope);
  ASSERT_TRUE(code) << code.error().message;
  Fault f;
  v.str = "";
  ASSERT_TRUE(code->run(f)) << f.message;
  EXPECT_EQ(v.str, "ab|c|abc|");
  EXPECT_EQ(v.i, 3);
  v.str = "";
  ASSERT_TRUE(code->run(f)) << f.message;
  EXPECT_EQ(v.str, "ab|c|abc|");  // names[1] began at 'ab' again, not 'zz'
  EXPECT_EQ(v.error("VAR_TEMP b : ARRAY [0..1] OF STRING := ['a', 1]; END_VAR"),
            "line 1, column 46: the array's element is STRING; 1 is a number (write a STRING "
            "literal)");
}

TEST(StructuredText, ArraysInVarTempWithBoundsInitialValuesAndMoreThanOneDimension) {
  Vars v;
  const std::string decl =
      "VAR_TEMP a : ARRAY [1..4] OF INT := [10, 20]; m : ARRAY [0..1, -1..1] OF DINT;\n"
      "  x : ARRAY [0..2] OF LREAL := [0.5, -2.0]; END_VAR\n";
  // The rest of an array without initial values is zero; a[1, 2] is a[1][2].
  v.run(decl +
        "a[3] := a[1] + a[2]; a[4] := a[4] + 1;\n"
        "FOR i := 0 TO 1 DO FOR j := -1 TO 1 DO m[i, j] := i * 10 + j; END_FOR; END_FOR;\n"
        "di := m[1, 1] + m[0][-1] + a[3] + a[4]; lr := x[0] + x[1] + x[2];");
  EXPECT_EQ(v.di, 11 - 1 + 30 + 1);
  EXPECT_EQ(v.lr, -1.5);
  // A temporary starts again from its initial values on every run.
  auto code =
      compile_algorithm(decl + "a[4] := a[4] + 1; a[1] := a[1] * 2; i := a[4] + a[1];", v.scope);
  ASSERT_TRUE(code) << code.error().message;
  Fault f;
  for (int run = 0; run < 3; ++run) {
    ASSERT_TRUE(code->run(f));
    EXPECT_EQ(v.i, 21) << run;
  }
  // A computed index past the bounds is a fault that names them; a constant one an error.
  auto past = compile_algorithm(decl + "k := 5;\ni := a[k];", v.scope);
  ASSERT_TRUE(past) << past.error().message;
  EXPECT_FALSE(past->run(f));
  EXPECT_EQ(f.line, 4);
  EXPECT_NE(f.message.find("[1..4]"), std::string::npos) << f.message;
  EXPECT_NE(v.error(decl + "i := a[0];").find("outside 'A''s bounds [1..4]"), std::string::npos);
  EXPECT_NE(v.error(decl + "i := m[2, 0];").find("outside"), std::string::npos);
  EXPECT_NE(v.error(decl + "i := m[0, 0, 0];").find("no array of arrays"), std::string::npos);
  // A part of an element at a computed index, assigned: bit 3 and byte 1 of wa[1].
  v.run(
      "VAR_TEMP wa : ARRAY [0..2] OF WORD := [16#FFFF, 16#FFFF, 16#FFFF]; END_VAR\n"
      "k := 1; wa[k].3 := FALSE; wa[k].%B1 := 16#AB; wa[k + 1].%X0 := FALSE; w := wa[1];\n"
      "dw := WORD_TO_DWORD(wa[2]);");
  EXPECT_EQ(v.w.bits, 0xABF7);
  EXPECT_EQ(v.dw.bits, 0xFFFEu);
  auto part_past = compile_algorithm(
      "VAR_TEMP wa : ARRAY [0..2] OF WORD; END_VAR\nk := 3;\nwa[k].%B1 := 1;", v.scope);
  ASSERT_TRUE(part_past) << part_past.error().message;
  EXPECT_FALSE(part_past->run(f));
  EXPECT_EQ(f.line, 3);
  // What is refused, and named.
  EXPECT_NE(v.error("VAR_TEMP b : ARRAY [3..1] OF INT; END_VAR").find("no range"),
            std::string::npos);
  std::string deep = "VAR_TEMP b : ARRAY [0..0";
  for (int d = 1; d < 17; ++d) deep += ", 0..0";
  EXPECT_NE(v.error(deep + "] OF INT; END_VAR").find("an ARRAY of more than 16 dimensions"),
            std::string::npos);
  EXPECT_NE(v.error("VAR_TEMP b : ARRAY [0..1] OF POSE; END_VAR").find("an elementary type"),
            std::string::npos);
  EXPECT_NE(v.error("VAR_TEMP b : ARRAY [0..1] OF INT := [1, 2, 3]; END_VAR")
                .find("more initial values than the array has elements"),
            std::string::npos);
  EXPECT_NE(v.error("VAR_TEMP b : ARRAY [0..1] OF INT := [1, i]; END_VAR").find("literal"),
            std::string::npos);
  EXPECT_NE(v.error("VAR_TEMP b : ARRAY [0..1] OF INT := [1, 2.5]; END_VAR")
                .find("line 1, column 41: the array's element is INT: a real literal needs a "
                      "conversion"),
            std::string::npos);
}

}  // namespace
}  // namespace jb::st
