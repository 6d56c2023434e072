// OUT_ANY_CONSOLE (4diac's util library): prints LABEL and IN on REQ when QI is TRUE.
#include <cstdio>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

class OUT_ANY_CONSOLE final : public Basic<OUT_ANY_CONSOLE> {
 public:
  In<bool> QI{*this, "QI"};
  In<std::string> LABEL{*this, "LABEL"};
  AnyIn IN{*this, "IN", *find_builtin_type("ANY")};
  EventIn REQ{*this, "REQ", {&QI, &LABEL, &IN}};
  Out<bool> QO{*this, "QO"};
  EventOut CNF{*this, "CNF", {&QO}};
  void on(const EventIn&) override {
    QO = *QI;
    if (*QI) {
      // A service block talks to the world: here, standard output (not a control-path block).
      std::printf("%s %s\n", LABEL->c_str(), IN.value().to_string().c_str());
      std::fflush(stdout);
    }
    CNF();
  }
};

}  // namespace

void register_console_blocks(TypeRegistry& r) {
  r.add<OUT_ANY_CONSOLE>("OUT_ANY_CONSOLE",
                         "prints LABEL and the value of IN on REQ when QI is TRUE");
}

}  // namespace jb::rt
