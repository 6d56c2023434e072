// The IEC 61131-3 functions as 4diac's function blocks (REQ -> CNF): arithmetic, comparison,
// selection, bitwise and shifts, numerical, character strings and every conversion, under the
// names of both generations of the IDE's library (F_ADD, ADD_3, F_ADD_3, AND_8, F_MUX_4,
// F_INT_TO_REAL, F_INT_AS_STRING...). Each is a simple FB whose one algorithm is a line of
// Structured Text run by the ST engine, so that a block F_SQRT and SQRT() in an algorithm are
// the same code (docs/compatibility.md). Their generic ports take their types when the network
// is wired (docs/runtime.md, "Generic ports"); the interfaces are the library's .fbt port for
// port (test_function_library).
#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/runtime/limits.hpp"
#include "jointblocks/runtime/type_registry.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::rt {
namespace {

/// One function block: its data ports ("IN1:ANY_NUM IN2:ANY_NUM", REQ WITH them all, CNF WITH
/// every output) and the algorithm REQ runs.
struct FunctionSpec {
  std::string name;
  std::string inputs;
  std::string outputs;
  std::string algorithm;
  std::string comment;
  std::string with = {};           ///< REQ's WITH, where the library's order is not the inputs' one
  bool one_type_per_class = true;  ///< false: APPEND_STRING's inputs, a string's L and P
  std::string internals = {};      ///< internal variables: "MEM:BOOL:=TRUE N:INT"
  std::string open_inputs = {};    ///< the type of a generic input nothing types (StType)
};

std::vector<DataPortInfo> ports_of(const std::string& text) {
  std::vector<DataPortInfo> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const auto end = std::min(text.find(' ', at), text.size());
    const std::string item = text.substr(at, end - at);
    at = end + 1;
    if (item.empty()) continue;
    const auto colon = item.find(':');
    DataPortInfo p;
    p.name = item.substr(0, colon);
    const auto init = item.find(":=", colon + 1);
    p.type = find_builtin_type(
        item.substr(colon + 1, init == std::string::npos ? std::string::npos : init - colon - 1));
    if (init != std::string::npos) p.initial = item.substr(init + 2);
    out.push_back(std::move(p));
  }
  return out;
}

std::shared_ptr<const st::StType> st_type_of(const FunctionSpec& f) {
  auto t = std::make_shared<st::StType>();
  t->name = f.name;
  t->file = "built-in " + f.name;
  t->interface.data_inputs = ports_of(f.inputs);
  t->interface.data_outputs = ports_of(f.outputs);
  EventPortInfo req{"REQ", {}};
  if (f.with.empty()) {
    for (std::size_t i = 0; i < t->interface.data_inputs.size(); ++i)
      req.with.push_back(static_cast<int>(i));
  } else {
    for (const DataPortInfo& w : ports_of(f.with))
      req.with.push_back(t->interface.find_data_input(w.name));
  }
  EventPortInfo cnf{"CNF", {}};
  for (std::size_t o = 0; o < t->interface.data_outputs.size(); ++o)
    cnf.with.push_back(static_cast<int>(o));
  t->interface.event_inputs.push_back(std::move(req));
  t->interface.event_outputs.push_back(std::move(cnf));
  auto body = std::make_shared<st::FbBody>();
  body->simple = true;
  for (const DataPortInfo& v : ports_of(f.internals))
    body->internals.push_back({v.name, v.type, v.initial, SourceLocation{t->file, 1, v.name}});
  body->algorithms.push_back({"REQ", f.algorithm, "ST", SourceLocation{t->file, 1, "REQ"}});
  t->body = std::move(body);
  t->typed_template = true;
  t->one_type_per_class = f.one_type_per_class;
  if (!f.open_inputs.empty()) t->open_inputs = find_builtin_type(f.open_inputs);
  return t;
}

void add(TypeRegistry& r, const FunctionSpec& f) {
  r.add_st_type(f.name, st_type_of(f), f.comment);
}

/// A family PREFIX_n (ADD_3, AND_8, F_MUX_4): `make(n)` gives the function of n inputs.
void add_family(TypeRegistry& r, const std::string& prefix, std::string comment,
                std::function<FunctionSpec(int)> make) {
  r.add_st_family(
      prefix, [make](int n) { return st_type_of(make(n)); }, std::move(comment));
}

/// "IN1:T IN2:T ... INn:T" and "IN1 op IN2 op ... INn".
std::string numbered(int n, const std::string& type) {
  std::string s;
  for (int k = 1; k <= n; ++k) s += "IN" + std::to_string(k) + ":" + type + " ";
  return s;
}
std::string chained(int n, const std::string& op) {
  std::string s;
  for (int k = 1; k <= n; ++k) s += (k > 1 ? " " + op + " " : "") + "IN" + std::to_string(k);
  return s;
}

void add_arithmetic(TypeRegistry& r) {
  const std::string mag = "IN1:ANY_MAGNITUDE IN2:ANY_MAGNITUDE";
  add(r, {"F_ADD", mag, "OUT:ANY_MAGNITUDE", "OUT := IN1 + IN2;", "OUT := IN1 + IN2"});
  add(r, {"F_SUB", mag, "OUT:ANY_MAGNITUDE", "OUT := IN1 - IN2;", "OUT := IN1 - IN2"});
  add(r,
      {"F_MUL", "IN1:ANY_NUM IN2:ANY_NUM", "OUT:ANY_NUM", "OUT := IN1 * IN2;", "OUT := IN1 * IN2"});
  // FORTE's DIV and MOD give 0 for a zero divisor (src/core/iec61131_functions.h), integers
  // and reals alike; the ST operator faults instead (docs/compatibility.md).
  add(r, {"F_DIV", "IN1:ANY_NUM IN2:ANY_NUM", "OUT:ANY_NUM",
          "IF IN2 = 0 THEN OUT := 0; ELSE OUT := IN1 / IN2; END_IF;",
          "OUT := IN1 / IN2 (0 for a zero IN2, as FORTE)"});
  add(r, {"F_MOD", "IN1:ANY_INT IN2:ANY_INT", "OUT:ANY_NUM",
          "IF IN2 = 0 THEN OUT := 0; ELSE OUT := IN1 MOD IN2; END_IF;",
          "OUT := IN1 MOD IN2 (0 for a zero IN2, as FORTE)"});
  add(r, {"F_EXPT", "IN1:ANY_REAL IN2:ANY_REAL", "OUT:ANY_REAL", "OUT := EXPT(IN1, IN2);",
          "OUT := IN1 ** IN2"});
  add(r, {"F_MOVE", "IN:ANY", "OUT:ANY", "OUT := IN;", "OUT := IN"});
  add(r, {"F_ADD_3", numbered(3, "ANY_MAGNITUDE"), "OUT:ANY_MAGNITUDE",
          "OUT := " + chained(3, "+") + ";", "OUT := IN1 + IN2 + IN3"});
  // The standard's arithmetic of durations and dates.
  struct Timed {
    const char *name, *in1, *in2, *out, *op;
  };
  static constexpr Timed kTimed[] = {
      {"F_ADD_DT_TIME", "DATE_AND_TIME", "TIME", "DATE_AND_TIME", "+"},
      {"F_ADD_TOD_TIME", "TIME_OF_DAY", "TIME", "TIME_OF_DAY", "+"},
      {"F_SUB_DT_TIME", "DATE_AND_TIME", "TIME", "DATE_AND_TIME", "-"},
      {"F_SUB_TOD_TIME", "TIME_OF_DAY", "TIME", "TIME_OF_DAY", "-"},
      {"F_SUB_DT_DT", "DATE_AND_TIME", "DATE_AND_TIME", "TIME", "-"},
      {"F_SUB_TOD_TOD", "TIME_OF_DAY", "TIME_OF_DAY", "TIME", "-"},
      {"F_SUB_DATE_DATE", "DATE", "DATE", "TIME", "-"},
      {"F_MULTIME", "TIME", "ANY_NUM", "TIME", "*"},

  };
  for (const Timed& t : kTimed)
    add(r,
        {t.name, std::string("IN1:") + t.in1 + " IN2:" + t.in2, std::string("OUT:") + t.out,
         std::string("OUT := IN1 ") + t.op + " IN2;", std::string("OUT := IN1 ") + t.op + " IN2"});
  // FORTE's DIVTIME by zero gives IN1 (src/core/iec61131_functions.h).
  add(r, {"F_DIVTIME", "IN1:TIME IN2:ANY_NUM", "OUT:TIME",
          "IF IN2 = 0 THEN OUT := IN1; ELSE OUT := IN1 / IN2; END_IF;",
          "OUT := IN1 / IN2 (IN1 for a zero IN2, as FORTE)"});
  add(r, {"F_CONCAT_DATE_TOD", "IN1:DATE IN2:TIME_OF_DAY", "OUT:DATE_AND_TIME",
          "OUT := CONCAT_DATE_TOD(IN1, IN2);", "OUT := the DATE IN1 at the time of day IN2"});
}

void add_comparison_and_selection(TypeRegistry& r) {
  const std::string two = "IN1:ANY_ELEMENTARY IN2:ANY_ELEMENTARY";
  struct Cmp {
    const char *name, *op;
  };
  static constexpr Cmp kCmp[] = {{"F_EQ", "="},  {"F_NE", "<>"}, {"F_GT", ">"},
                                 {"F_GE", ">="}, {"F_LT", "<"},  {"F_LE", "<="}};
  for (const Cmp& c : kCmp)
    add(r, {c.name, two, "OUT:BOOL", std::string("OUT := IN1 ") + c.op + " IN2;",
            std::string("OUT := IN1 ") + c.op + " IN2"});
  add(r, {"F_MAX", two, "OUT:ANY_ELEMENTARY", "OUT := MAX(IN1, IN2);", "OUT := MAX(IN1, IN2)"});
  add(r, {"F_MIN", two, "OUT:ANY_ELEMENTARY", "OUT := MIN(IN1, IN2);", "OUT := MIN(IN1, IN2)"});
  add(r, {"F_LIMIT", "MN:ANY_ELEMENTARY IN:ANY_ELEMENTARY MX:ANY_ELEMENTARY", "OUT:ANY_ELEMENTARY",
          "OUT := LIMIT(MN, IN, MX);", "OUT := LIMIT(MN, IN, MX)", "MN MX IN"});
  add(r, {"F_SEL", "G:BOOL IN0:ANY IN1:ANY", "OUT:ANY", "OUT := SEL(G, IN0, IN1);",
          "OUT := IN0 if G is FALSE, IN1 if TRUE", "G IN1 IN0"});
  // K counts from 0, as FORTE's; a K past the inputs leaves OUT as it was (FORTE logs it and
  // sends no CNF: here CNF goes out, with OUT unchanged).
  add_family(r, "F_MUX", "OUT := IN(K+1), K counted from 0", [](int count) {
    std::string args;
    for (int k = 1; k <= count; ++k) args += ", IN" + std::to_string(k);
    return FunctionSpec{
        "F_MUX_" + std::to_string(count),
        "K:ANY_INT " + numbered(count, "ANY"),
        "OUT:ANY",
        "IF K >= 0 AND K < " + std::to_string(count) + " THEN OUT := MUX(K" + args + "); END_IF;",
        "",
        numbered(count, "ANY") + "K"};
  });
}

void add_bitwise(TypeRegistry& r) {
  const std::string two = "IN1:ANY_BIT IN2:ANY_BIT";
  add(r, {"F_AND", two, "OUT:ANY_BIT", "OUT := IN1 AND IN2;", "OUT := IN1 AND IN2"});
  add(r, {"F_OR", two, "OUT:ANY_BIT", "OUT := IN1 OR IN2;", "OUT := IN1 OR IN2"});
  add(r, {"F_XOR", two, "OUT:ANY_BIT", "OUT := IN1 XOR IN2;", "OUT := IN1 XOR IN2"});
  add(r, {"F_NOT", "IN:ANY_BIT", "OUT:ANY_BIT", "OUT := NOT IN;", "OUT := NOT IN"});
  for (const char* op : {"AND", "OR", "XOR"}) {
    add(r, {std::string("F_") + op + "_3", numbered(3, "ANY_BIT"), "OUT:ANY_BIT",
            "OUT := " + chained(3, op) + ";",
            std::string("OUT := IN1 ") + op + " IN2 " + op + " IN3"});
    const std::string o = op;
    add_family(r, o, "OUT := IN1 " + o + " ... " + o + " INn", [o](int count) {
      return FunctionSpec{o + "_" + std::to_string(count), numbered(count, "ANY_BIT"),
                          "OUT:ANY_BIT", "OUT := " + chained(count, o) + ";", ""};
    });
  }
  add_family(r, "ADD", "OUT := IN1 + ... + INn", [](int count) {
    return FunctionSpec{"ADD_" + std::to_string(count), numbered(count, "ANY_MAGNITUDE"),
                        "OUT:ANY_MAGNITUDE", "OUT := " + chained(count, "+") + ";", ""};
  });
  for (const char* s : {"SHL", "SHR", "ROL", "ROR"})
    add(r, {std::string("F_") + s, "IN:ANY_BIT N:ANY_INT", "OUT:ANY_BIT",
            std::string("OUT := ") + s + "(IN, N);", std::string("OUT := ") + s + "(IN, N)"});
}

void add_numerical(TypeRegistry& r) {
  add(r, {"F_ABS", "IN:ANY_NUM", "OUT:ANY_NUM", "OUT := ABS(IN);", "OUT := ABS(IN)"});
  for (const char* f : {"SQRT", "LN", "LOG", "EXP", "SIN", "COS", "TAN", "ASIN", "ACOS", "ATAN"})
    add(r, {std::string("F_") + f, "IN:ANY_REAL", "OUT:ANY_REAL",
            std::string("OUT := ") + f + "(IN);", std::string("OUT := ") + f + "(IN)"});
}

void add_strings(TypeRegistry& r) {
  struct Str {
    const char *name, *inputs, *outputs, *call;
  };
  static constexpr Str kStr[] = {
      {"F_CONCAT", "IN1:ANY_STRING IN2:ANY_STRING", "OUT:ANY_STRING", "CONCAT(IN1, IN2)"},
      {"F_LEN", "IN:ANY_STRING", "OUT:ANY_INT", "LEN(IN)"},
      {"F_LEFT", "IN:ANY_STRING L:ANY_INT", "OUT:ANY_STRING", "LEFT(IN, L)"},
      {"F_RIGHT", "IN:ANY_STRING L:ANY_INT", "OUT:ANY_STRING", "RIGHT(IN, L)"},
      {"F_MID", "IN:ANY_STRING L:ANY_INT P:ANY_INT", "OUT:ANY_STRING", "MID(IN, L, P)"},
      {"F_FIND", "IN1:ANY_STRING IN2:ANY_STRING", "OUT:ANY_INT", "FIND(IN1, IN2)"},
      {"F_INSERT", "IN1:ANY_STRING IN2:ANY_STRING P:ANY_INT", "OUT:ANY_STRING",
       "INSERT(IN1, IN2, P)"},
      {"F_DELETE", "IN:ANY_STRING L:ANY_INT P:ANY_INT", "OUT:ANY_STRING", "DELETE(IN, L, P)"},
      {"F_REPLACE", "IN1:ANY_STRING IN2:ANY_STRING L:ANY_INT P:ANY_INT", "OUT:ANY_STRING",
       "REPLACE(IN1, IN2, L, P)"},
  };
  // A length and a position are integers of any type each (CONCAT of a STRING and a WSTRING is
  // the compiler's error, naming both).
  for (const Str& s : kStr)
    add(r, {s.name, s.inputs, s.outputs, std::string("OUT := ") + s.call + ";",
            std::string("OUT := ") + s.call, "", false});
}

/// F_X_TO_Y for the elementary types the IDE's libraries convert between, F_X_AS_STRING and
/// F_STRING_AS_X (3.0's names), the TIME_IN_ family and DT's parts; the BCD conversions are
/// add_bcd's.
void add_conversions(TypeRegistry& r) {
  static constexpr const char* kNumbers[] = {"BOOL",  "SINT",  "INT",   "DINT",  "LINT",
                                             "USINT", "UINT",  "UDINT", "ULINT", "BYTE",
                                             "WORD",  "DWORD", "LWORD", "REAL",  "LREAL"};
  auto conversion = [&](const std::string& from, const std::string& to, const std::string& fn) {
    const std::string name = "F_" + from + "_" + fn + "_" + to;
    add(r, {name, "IN:" + from, "OUT:" + to, "OUT := " + from + "_" + fn + "_" + to + "(IN);",
            "OUT := " + from + "_" + fn + "_" + to + "(IN)"});
  };
  for (const char* a : kNumbers)
    for (const char* b : kNumbers)
      if (std::string(a) != b) conversion(a, b, "TO");
  for (const char* a : kNumbers) {
    for (const char* text : {"STRING", "WSTRING"}) {
      conversion(a, text, "TO");
      conversion(text, a, "TO");
      conversion(a, text, "AS");
      conversion(text, a, "AS");
    }
  }
  for (const char* text : {"STRING", "WSTRING"}) {
    conversion("TIME", text, "TO");
    conversion(text, "TIME", "TO");
    conversion("TIME", text, "AS");
    conversion(text, "TIME", "AS");
  }
  conversion("STRING", "WSTRING", "TO");
  conversion("WSTRING", "STRING", "TO");
  add(r, {"F_DT_TO_DATE", "IN:DATE_AND_TIME", "OUT:DATE", "OUT := DT_TO_DATE(IN);",
          "OUT := the DATE of IN"});
  add(r, {"F_DT_TO_TOD", "IN:DATE_AND_TIME", "OUT:TIME_OF_DAY", "OUT := DT_TO_TOD(IN);",
          "OUT := the TIME_OF_DAY of IN"});
  for (const char* unit : {"S", "MS", "US", "NS"})
    for (const char* to : {"DINT", "LINT", "UDINT", "ULINT", "LREAL"}) {
      const std::string fn = std::string("TIME_IN_") + unit + "_TO_" + to;
      add(r, {"F_" + fn, "IN:TIME", std::string("OUT:") + to, "OUT := " + fn + "(IN);",
              "OUT := " + fn + "(IN)"});
    }
  // TRUNC: towards zero, to the integer type OUT is connected to.
  add(r, {"F_TRUNC", "IN:ANY_REAL", "OUT:ANY_INT", "OUT := TRUNC(IN);", "OUT := IN towards zero"});
}

void add_bcd(TypeRegistry& r) {
  struct Bcd {
    const char *number, *bits;
  };
  static constexpr Bcd kBcd[] = {
      {"USINT", "BYTE"}, {"UINT", "WORD"}, {"UDINT", "DWORD"}, {"ULINT", "LWORD"}};
  for (const Bcd& b : kBcd) {
    const std::string to = std::string(b.number) + "_TO_BCD_" + b.bits;
    const std::string from = std::string(b.bits) + "_BCD_TO_" + b.number;
    add(r, {"F_" + to, std::string("IN:") + b.number, std::string("OUT:") + b.bits,
            "OUT := " + to + "(IN);", "OUT := IN in binary-coded decimal"});
    add(r, {"F_" + from, std::string("IN:") + b.bits, std::string("OUT:") + b.number,
            "OUT := " + from + "(IN);", "OUT := the binary-coded decimal IN as a number"});
  }
}

/// The standard function blocks whose state is their variables: counters (IEC 61131-3's CTU,
/// CTD, CTUD, evaluated on each REQ as 4diac's FB_ versions are, for INT and the other integer
/// types of the libraries), bistables and edge detectors.
void add_standard_fbs(TypeRegistry& r) {
  struct Range {
    const char *suffix, *type, *max, *min;
  };
  static constexpr Range kRanges[] = {
      {"", "INT", "32767", "-32768"},
      {"_DINT", "DINT", "2147483647", "-2147483648"},
      {"_LINT", "LINT", "9223372036854775807", "-9223372036854775807 - 1"},
      {"_UDINT", "UDINT", "4294967295", "0"},
      {"_ULINT", "ULINT", "18446744073709551615", "0"},
  };
  for (const Range& k : kRanges) {
    const std::string t = k.type, up = std::string("CV < ") + k.max,
                      down = std::string("CV > ") + k.min;
    add(r, {std::string("FB_CTU") + k.suffix, "CU:BOOL R:BOOL PV:" + t, "Q:BOOL CV:" + t,
            "IF R THEN CV := 0; ELSIF CU AND " + up + " THEN CV := CV + 1; END_IF; Q := CV >= PV;",
            "up-counter", "CU R"});
    add(r,
        {std::string("FB_CTD") + k.suffix, "CD:BOOL LD:BOOL PV:" + t, "Q:BOOL CV:" + t,
         "IF LD THEN CV := PV; ELSIF CD AND " + down + " THEN CV := CV - 1; END_IF; Q := CV <= 0;",
         "down-counter", "CD PV LD"});
    add(r, {std::string("FB_CTUD") + k.suffix, "CU:BOOL CD:BOOL R:BOOL LD:BOOL PV:" + t,
            "QU:BOOL QD:BOOL CV:" + t,
            "IF R THEN CV := 0; ELSIF LD THEN CV := PV; ELSIF NOT (CU AND CD) THEN IF CU AND " +
                up + " THEN CV := CV + 1; ELSIF CD AND " + down +
                " THEN CV := CV - 1; END_IF; END_IF; QU := CV >= PV; QD := CV <= 0;",
            "up-down counter"});
  }
  add(r, {"FB_RS", "S:BOOL R1:BOOL", "Q1:BOOL", "Q1 := NOT R1 AND (S OR Q1);",
          "reset-dominant bistable"});
  add(r, {"FB_SR", "S1:BOOL R:BOOL", "Q1:BOOL", "Q1 := S1 OR (NOT R AND Q1);",
          "set-dominant bistable"});
  add(r, {"FB_R_TRIG", "CLK:BOOL", "Q:BOOL", "Q := CLK AND NOT M; M := CLK;", "rising edge", "",
          true, "M:BOOL"});
  // M starts TRUE, so that a CLK FALSE at the first REQ is no falling edge.
  add(r, {"FB_F_TRIG", "CLK:BOOL", "Q:BOOL", "Q := NOT CLK AND NOT M; M := NOT CLK;",
          "falling edge", "", true, "M:BOOL:=TRUE"});
}

/// 4diac's APPEND_STRING_n (utils): OUT := the inputs one after the other, each a STRING as
/// itself, a WSTRING in UTF-8, anything else as its literal text (FORTE's toString).
void add_append_string(TypeRegistry& r) {
  add_family(r, "APPEND_STRING", "OUT := IN_1, ..., IN_n as text, one after the other",
             [](int count) {
               std::string inputs, args;
               for (int k = 1; k <= count; ++k) {
                 const std::string p = "IN_" + std::to_string(k);
                 inputs += p + ":ANY ";
                 args += (k > 1 ? ", " : "") + std::string("${STRING:") + p + "}";
               }
               const std::string body =
                   count == 1 ? "OUT := " + args + ";" : "OUT := CONCAT(" + args + ");";
               return FunctionSpec{"APPEND_STRING_" + std::to_string(count),
                                   inputs,
                                   "OUT:STRING",
                                   body,
                                   "",
                                   "",
                                   false,
                                   "",
                                   "STRING"};
             });
}

}  // namespace

void register_standard_timers(TypeRegistry& r);  // timers.cpp
void register_random(TypeRegistry& r);           // random.cpp

void register_function_library(TypeRegistry& r) {
  register_standard_timers(r);
  register_random(r);
  add_append_string(r);
  add_standard_fbs(r);
  add_arithmetic(r);
  add_comparison_and_selection(r);
  add_bitwise(r);
  add_numerical(r);
  add_strings(r);
  add_conversions(r);
  add_bcd(r);
}

}  // namespace jb::rt
