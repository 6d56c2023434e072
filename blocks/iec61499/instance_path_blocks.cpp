// GetInstancePath and GetInstancePathAndName (the IDE 3.0 library's utils): a block's own place
// in the system, as text. This runtime's instance path is the one the application gives it, its
// application first, then the subapplications it lies in, then its name (docs/compatibility.md:
// FORTE's own implementation came after the FORTE sources read here, so the library file's
// comments are what it follows).
#include <string>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

/// `App.Sub.X` with `sep` between its parts: `App/Sub/X`.
std::string joined(const std::string& path, char sep) {
  std::string out = path;
  for (char& c : out)
    if (c == '.') c = sep;
  return out;
}

class GetInstancePath final : public Basic<GetInstancePath> {
 public:
  In<std::uint8_t> Sep{*this, "Sep", *find_builtin_type("CHAR"), "'/'"};
  EventIn REQ{*this, "REQ", {&Sep}};
  Out<std::string> Path{*this, "Path"};
  EventOut CNF{*this, "CNF", {&Path}};
  void on(const EventIn&) override {
    Path = joined(name(), static_cast<char>(*Sep));
    CNF();
  }
};

class GetInstancePathAndName final : public Basic<GetInstancePathAndName> {
 public:
  In<std::uint8_t> Sep{*this, "Sep", *find_builtin_type("CHAR"), "'/'"};
  EventIn REQ{*this, "REQ", {&Sep}};
  Out<std::string> Path{*this, "Path"};
  Out<std::string> Name{*this, "Name"};
  EventOut CNF{*this, "CNF", {&Path, &Name}};
  void on(const EventIn&) override {
    const std::string& full = name();
    const auto dot = full.rfind('.');
    Path = dot == std::string::npos ? std::string()
                                    : joined(full.substr(0, dot), static_cast<char>(*Sep));
    Name = dot == std::string::npos ? full : full.substr(dot + 1);
    CNF();
  }
};

}  // namespace

void register_instance_path_blocks(TypeRegistry& r) {
  r.add<GetInstancePath>("GetInstancePath", "Path := this block's instance path, parts by Sep");
  r.add<GetInstancePathAndName>("GetInstancePathAndName",
                                "Path := the path of what holds this block, Name := its name");
}

}  // namespace jb::rt
