#include "coverage_command.hpp"
#include "jointblocks/common/exit_codes.hpp"

#include <unistd.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/common/log.hpp"
#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::cli {
namespace {

namespace fs = std::filesystem;
using namespace jb::rt;

struct Folder {
  int types = 0, known = 0, run = 0;
  std::vector<std::pair<std::string, std::string>> missing;  ///< file, why
};

/// The part of a load error after the file and line that name our scratch system, so that the
/// report says what is wrong with the type, not where the scratch file was.
std::string reason(const std::string& message, const fs::path& scratch) {
  std::string m = message;
  const std::string s = scratch.string();
  for (auto at = m.find(s); at != std::string::npos; at = m.find(s)) {
    auto end = m.find(": ", at);
    end = end == std::string::npos ? at + s.size() : end + 2;
    m.erase(at, end - at);
  }
  const std::string fb = "FB \"X\": block 'A.X': ";
  if (const auto at = m.find(fb); at != std::string::npos) m.erase(at, fb.size());
  if (m.size() > 300) m = m.substr(0, 297) + "...";
  return m;
}

/// The structure a STRUCT_MUX or STRUCT_DEMUX is configured with here, as the IDE configures
/// one (its StructuredType attribute): two members of two kinds.
constexpr const char* kStructure = "COVERAGE_PAIR";
void write_structure(const fs::path& dir) {
  std::ofstream(dir / (std::string(kStructure) + ".dtp"))
      << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<DataType Name=\"" << kStructure
      << "\"><StructuredType><VarDeclaration Name=\"A\" Type=\"INT\"/>"
         "<VarDeclaration Name=\"B\" Type=\"BOOL\"/></StructuredType></DataType>\n";
}

/// Whether a one-block system of `name` loads from the types of `dir` and starts; why not.
std::string run_one(const std::string& name, const fs::path& dir, const fs::path& scratch) {
  // A type configured by a structure (the IDE's StructMux): given one, as the IDE does.
  const bool structured = name == "STRUCT_MUX" || name == "STRUCT_DEMUX";
  {
    std::ofstream sys(scratch);
    sys << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<System Name=\"COVERAGE\">\n"
        << "<Application Name=\"A\"><SubAppNetwork>\n<FB Name=\"X\" Type=\"" << xml_escape(name)
        << "\">"
        << (structured
                ? std::string("<Attribute Name=\"StructuredType\" Type=\"STRING\" Value=\"") +
                      kStructure + "\"/>"
                : std::string())
        << "</FB>\n</SubAppNetwork></Application>\n"
        << "<Device Name=\"D\" Type=\"FORTE_PC\"><Resource Name=\"R\" Type=\"EMB_RES\">"
        << "<FBNetwork/></Resource></Device>\n<Mapping From=\"A.X\" To=\"D.R.X\"/>\n</System>\n";
  }
  SystemOptions opt;
  opt.manual_clock = true;
  opt.type_path = {dir, jb::blocks::joint_types_dir()};
  if (structured) opt.type_path.push_back(scratch.parent_path());
  opt.registry = &jb::blocks::joint_block_registry();
  auto sys = System::load(scratch, opt);
  if (!sys) return reason(sys.error().message, scratch);
  (*sys)->start_manual();
  (*sys)->run_until_idle();
  (*sys)->stop();
  return {};
}

}  // namespace

int type_coverage(const std::string& dir_arg) {
  const fs::path dir(dir_arg);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    std::fprintf(stderr, "jb types --coverage: %s is not a directory\n", dir_arg.c_str());
    return kExitBadInput;
  }
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec))
    if (it->path().extension() == ".fbt") files.push_back(it->path());
  std::sort(files.begin(), files.end());
  const fs::path scratch_dir =
      fs::temp_directory_path() / ("jb_coverage_" + std::to_string(::getpid()));
  fs::create_directories(scratch_dir);
  const fs::path scratch = scratch_dir / "coverage.sys";
  write_structure(scratch_dir);
  // The loader's warnings for each type would drown the report; the scratch folder goes, and the
  // log's level comes back, however this ends.
  struct Restore {
    fs::path dir;
    log::Level level;
    ~Restore() {
      log::set_level(level);
      std::error_code e;
      fs::remove_all(dir, e);
    }
  } restore{scratch_dir, log::level()};
  log::set_level(log::Level::Off);
  std::map<std::string, Folder> folders;
  for (const fs::path& f : files) {
    const fs::path rel = fs::relative(f, dir);
    Folder& folder = folders[rel.begin() == rel.end() || std::next(rel.begin()) == rel.end()
                                 ? std::string(".")
                                 : rel.begin()->string()];
    ++folder.types;
    TypeLibrary types = jb::blocks::joint_type_library();
    auto tf = load_type_file(f, types);
    if (!tf) {
      folder.missing.emplace_back(rel.string(), "its file does not load: " + tf.error().message);
      continue;
    }
    ++folder.known;
    const std::string why = run_one(tf->name, dir, scratch);
    if (why.empty())
      ++folder.run;
    else
      folder.missing.emplace_back(rel.string(), why);
  }
  int types = 0, known = 0, run = 0;
  std::printf("%-28s %6s %6s %6s %8s\n", "FOLDER", "TYPES", "KNOWN", "RUN", "MISSING");
  for (const auto& [name, f] : folders) {
    std::printf("%-28s %6d %6d %6d %8d\n", name.c_str(), f.types, f.known, f.run, f.types - f.run);
    types += f.types;
    known += f.known;
    run += f.run;
  }
  std::printf("%-28s %6d %6d %6d %8d\n", "total", types, known, run, types - run);
  for (const auto& [name, f] : folders)
    for (const auto& [file, why] : f.missing)
      std::printf("missing %s: %s\n", file.c_str(), why.c_str());
  return 0;
}

}  // namespace jb::cli
