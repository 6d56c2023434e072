// libFuzzer target for the Structured Text engine: arbitrary bytes as an algorithm (and as a
// transition guard), compiled against variables of every kind the engine takes, and run once
// if they compile. It must never crash, hang or leak: a bad text is an Error value, a bad run a
// Fault (the loop budget bounds every run). Run: scripts/fuzz.sh st [seconds].
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>

#include "jointblocks/runtime/data_type.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/st/program.hpp"

namespace {

/// An array and a struct (with an array of it) as a block's variables have them.
struct Aggregates {
  const jb::rt::DataType* int_ = jb::rt::find_builtin_type("INT");
  const jb::rt::DataType* string_ = jb::rt::find_builtin_type("STRING");
  const jb::rt::DataType* lreal_ = jb::rt::find_builtin_type("LREAL");
  std::unique_ptr<jb::rt::DataType> ints =
      jb::rt::DataType::make_array("ARRAY [-2..3] OF INT", int_, -2, 6);
  std::unique_ptr<jb::rt::DataType> point = jb::rt::DataType::make_struct(
      "PT", {{"X", lreal_, 0}, {"N", int_, 0}, {"TAG", string_, 0}, {"V", ints.get(), 0}});
  std::unique_ptr<jb::rt::DataType> points =
      jb::rt::DataType::make_array("ARRAY [0..2] OF PT", point.get(), 0, 3);
};
const Aggregates& aggregates() {
  static const Aggregates a;
  return a;
}

struct Variables {
  bool b = false;
  std::int8_t si = 0;
  std::int16_t i = 0;
  std::int32_t di = 0;
  std::int64_t li = 0;
  std::uint8_t usi = 0, c = 0;
  std::uint16_t ui = 0, wc = 0;
  std::uint32_t udi = 0;
  std::uint64_t uli = 0;
  jb::rt::Byte by;
  jb::rt::Word w;
  jb::rt::Dword dw;
  jb::rt::Lword lw;
  float r = 0;
  double lr = 0;
  jb::rt::Time t;
  std::uint64_t date = 0, tod = 0, dt = 0;
  std::string s, ws;
  jb::rt::Value a{*aggregates().ints}, pt{*aggregates().point}, pts{*aggregates().points};
  jb::st::Scope scope;
  Variables() {
    using jb::rt::TypeKind;
    scope.add("A", TypeKind::Array, a.data(), aggregates().ints.get());
    scope.add("P", TypeKind::Struct, pt.data(), aggregates().point.get());
    scope.add("PS", TypeKind::Array, pts.data(), aggregates().points.get());
    scope.add("B", TypeKind::Bool, &b);
    scope.add("SI", TypeKind::Sint, &si);
    scope.add("I", TypeKind::Int, &i);
    scope.add("DI", TypeKind::Dint, &di);
    scope.add("LI", TypeKind::Lint, &li);
    scope.add("USI", TypeKind::Usint, &usi);
    scope.add("UI", TypeKind::Uint, &ui);
    scope.add("UDI", TypeKind::Udint, &udi);
    scope.add("ULI", TypeKind::Ulint, &uli);
    scope.add("BY", TypeKind::Byte, &by);
    scope.add("W", TypeKind::Word, &w);
    scope.add("DW", TypeKind::Dword, &dw);
    scope.add("LW", TypeKind::Lword, &lw);
    scope.add("R", TypeKind::Real, &r);
    scope.add("LR", TypeKind::Lreal, &lr);
    scope.add("T", TypeKind::Time, &t);
    scope.add("DA", jb::st::engine_kind(*jb::rt::find_builtin_type("DATE")), &date);
    scope.add("TD", jb::st::engine_kind(*jb::rt::find_builtin_type("TOD")), &tod);
    scope.add("DT", jb::st::engine_kind(*jb::rt::find_builtin_type("DT")), &dt);
    scope.add("S", TypeKind::String, &s);
    scope.add("WS", TypeKind::Wstring, &ws);
    scope.add("C", jb::st::engine_kind(*jb::rt::find_builtin_type("CHAR")), &c);
    scope.add("WC", jb::st::engine_kind(*jb::rt::find_builtin_type("WCHAR")), &wc);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Variables v;
  if (auto code = jb::st::compile_algorithm(text, v.scope)) {
    jb::st::Fault fault;
    (void)code->run(fault);
    (void)code->run(fault);  // a second run: temporaries and buffers start again
  }
  if (auto guard = jb::st::compile_condition(text, v.scope)) {
    jb::st::Fault fault;
    (void)guard->eval(fault);
  }
  return 0;
}
