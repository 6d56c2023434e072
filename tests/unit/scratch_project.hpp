// For tests of systems written as a user (or the IDE) writes them: a scratch folder of type files
// and one application on one resource, loaded from it; and a block's interface as one line of
// text, to compare with a library file's.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "jointblocks/runtime/system.hpp"
#include "standard_options.hpp"

namespace jb::test {

/// A folder of types in the temp directory (the build tree's, for tests), removed at the end.
class ScratchProject {
 public:
  explicit ScratchProject(const std::string& tag)
      : dir_(std::filesystem::temp_directory_path() /
             ("jb_" + tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(dir_);
  }
  ~ScratchProject() { std::filesystem::remove_all(dir_); }
  ScratchProject(const ScratchProject&) = delete;
  ScratchProject& operator=(const ScratchProject&) = delete;

  const std::filesystem::path& dir() const { return dir_; }
  /// Writes NAME.fbt: its interface (the InterfaceList's children) and its body (SimpleFB ...).
  void type(const std::string& name, const std::string& iface, const std::string& body) const {
    std::ofstream(dir_ / (name + ".fbt"))
        << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<FBType Name=\"" << name
        << "\">\n<InterfaceList>" << iface << "</InterfaceList>\n"
        << body << "\n</FBType>\n";
  }
  /// The system of one application `App` of `network` (FBs and connections), the top-level
  /// `fbs` mapped to one resource, types from this folder; started, manual clock. The load's
  /// error if it fails.
  Result<std::unique_ptr<rt::System>> load(const std::string& network,
                                           const std::vector<std::string>& fbs) const {
    std::ofstream sys(dir_ / "app.sys");
    sys << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>" << network
        << "</SubAppNetwork></Application>"
           "<Device Name=\"PC\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>";
    for (const auto& fb : fbs)
      sys << "<Mapping From=\"App." << fb << "\" To=\"PC.R." << fb << "\"/>";
    sys << "</System>";
    sys.close();
    rt::SystemOptions o = jb::test::standard_options();
    o.manual_clock = true;
    o.type_path = {dir_};
    auto s = rt::System::load(dir_ / "app.sys", o);
    if (s) (*s)->start_manual();
    return s;
  }

 private:
  std::filesystem::path dir_;
};

/// The name the IDE's files use for a type (they write DATE_AND_TIME where we may say DT).
inline std::string canonical_type_name(const rt::DataType* t) {
  static const std::map<std::string, std::string> kAlias = {
      {"DT", "DATE_AND_TIME"}, {"TOD", "TIME_OF_DAY"}, {"LDT", "DATE_AND_TIME"}};
  const auto it = kAlias.find(t->name());
  return it == kAlias.end() ? t->name() : it->second;
}

/// `REQ(IN1,IN2,) -> CNF(OUT,) | IN1:INT IN2:INT | OUT:INT `: events with their WITH lists,
/// then the data ports with their types, in order.
inline std::string interface_text(const rt::BlockInterface& i) {
  std::string s;
  auto events = [&](const std::vector<rt::EventPortInfo>& ev,
                    const std::vector<rt::DataPortInfo>& data) {
    for (const auto& e : ev) {
      s += e.name + "(";
      for (int w : e.with) s += data[static_cast<std::size_t>(w)].name + ",";
      s += ") ";
    }
  };
  events(i.event_inputs, i.data_inputs);
  s += "-> ";
  events(i.event_outputs, i.data_outputs);
  s += "| ";
  for (const auto& d : i.data_inputs) s += d.name + ":" + canonical_type_name(d.type) + " ";
  s += "| ";
  for (const auto& d : i.data_outputs) s += d.name + ":" + canonical_type_name(d.type) + " ";
  return s;
}

}  // namespace jb::test
