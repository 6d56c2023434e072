// libFuzzer target for the Structured Text engine: arbitrary bytes as an algorithm (and as a
// transition guard), compiled against variables of every kind the engine takes, and run once
// if they compile. It must never crash, hang or leak: a bad text is an Error value, a bad run a
// Fault (the loop budget bounds every run). Run: scripts/fuzz.sh st [seconds].
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "jointblocks/runtime/data_type.hpp"
#include "jointblocks/st/program.hpp"

namespace {

struct Variables {
  bool b = false;
  std::int8_t si = 0;
  std::int16_t i = 0;
  std::int32_t di = 0;
  std::int64_t li = 0;
  std::uint8_t usi = 0;
  std::uint16_t ui = 0;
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
  jb::st::Scope scope;
  Variables() {
    using jb::rt::TypeKind;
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
