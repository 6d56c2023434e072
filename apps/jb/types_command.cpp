#include "types_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "cli_support.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/runtime/type_writer.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"

namespace jb::cli {

namespace fs = std::filesystem;
using namespace jb::rt;

int export_types(const RunArgs& a) {
  std::error_code ec;
  fs::create_directories(a.export_dir, ec);
  if (ec) {
    std::cerr << "jb types: cannot create " << a.export_dir << ": " << ec.message() << '\n';
    return kExitBadInput;
  }
  int n = 0;
  const TypeRegistry& registry = jb::blocks::joint_block_registry();
  for (const BlockTypeInfo* t : registry.types()) {
    // A family (PUBLISH_n, ARRAY2VALUES_n_TYPE): the IDE has its own generic types.
    if (t->generic || t->configured) continue;
    auto b = registry.create(t->name);
    if (!b) continue;
    // The IEC 61131-3 functions are the IDE's own library's types: it has their files.
    if (registry.st_type(t->name)) continue;
    // The block's service sequences (its unit tests, docs/testing.md), from its file in the
    // repository, so that the IDE shows them.
    std::string service =
        "  <Service Comment=\"implemented in C++ by the jointblocks runtime\"/>\n";
    if (std::ifstream in(jb::blocks::joint_types_dir() / (t->name + ".fbt")); in) {
      const std::string text((std::istreambuf_iterator<char>(in)),
                             std::istreambuf_iterator<char>());
      const auto from = text.find("<Service ");
      const auto to = text.find("</Service>");
      if (from != std::string::npos && to != std::string::npos && to > from)
        service = "  " + text.substr(from, to + 10 - from) + "\n";
    }
    const std::string text = fbt_text(t->name, t->comment, (*b)->interface(), service);
    if (auto w = write_file(fs::path(a.export_dir) / (t->name + ".fbt"), text); !w) {
      std::cerr << "jb types: " << w.error().message << '\n';
      return 1;
    }
    ++n;
  }
  // The joint modules' adapter and composite types, as they are in the repository.
  for (const auto& entry : fs::directory_iterator(jb::blocks::joint_types_dir())) {
    // The C++ blocks' own files were just written from their interfaces; copy the rest.
    if (registry.contains(entry.path().stem().string())) continue;
    fs::copy_file(entry.path(), fs::path(a.export_dir) / entry.path().filename(),
                  fs::copy_options::overwrite_existing, ec);
    if (ec) {
      std::cerr << "jb types: cannot write " << entry.path().filename() << ": " << ec.message()
                << '\n';
      return kExitBadInput;
    }
    ++n;
  }
  for (const DataType* t : registry.data_types()) {
    const std::string text = array_dtp_text(*t, "jointblocks robot type, column-major as Eigen");
    if (auto w = write_file(fs::path(a.export_dir) / (t->name() + ".dtp"), text); !w) {
      std::cerr << "jb types: " << w.error().message << '\n';
      return 1;
    }
    ++n;
  }
  std::cout << "wrote " << n << " type files to " << a.export_dir << '\n';
  return 0;
}

namespace {

const char* kind_name(TypeFile::Kind k) {
  switch (k) {
    case TypeFile::Kind::Composite:
      return "composite (file)";
    case TypeFile::Kind::Basic:
      return "basic FB (file, interface only)";
    case TypeFile::Kind::Simple:
      return "simple FB (file, interface only)";
    case TypeFile::Kind::Service:
      return "service FB (file, interface only)";
    case TypeFile::Kind::Adapter:
      return "adapter (file)";
    case TypeFile::Kind::Data:
      return "data type (file)";
    case TypeFile::Kind::SubApp:
      return "subapplication (file)";
  }
  return "file";
}

/// `jb types`: every type the runtime knows, with its kind and where it comes from.
}  // namespace

int list_types(const RunArgs& a) {
  const TypeRegistry& registry = jb::blocks::joint_block_registry();
  std::set<std::string> standard_names;
  for (const BlockTypeInfo* t : jb::blocks::standard_registry().types())
    standard_names.insert(t->name);
  std::printf("%-16s %-34s %s\n", "TYPE", "KIND", "FROM");
  for (const BlockTypeInfo* t : registry.types()) {
    const bool standard = standard_names.count(t->name) > 0;
    std::printf("%-16s %-34s %s\n", t->name.c_str(),
                t->generic      ? "C++ block, generic family"
                : t->configured ? "C++ block, configured family"
                                : "C++ block",
                standard ? "built in: IEC 61499 standard and 4diac library blocks"
                         : "built in: jointblocks joint-module blocks");
  }
  for (const DataType* t : registry.data_types())
    std::printf("%-16s %-34s %s\n", t->name().c_str(), "data type (C++)",
                "built in: jointblocks robot types");
  std::vector<fs::path> dirs;
  for (const auto& d : a.type_dirs) dirs.emplace_back(d);
  dirs.push_back(jb::blocks::joint_types_dir());
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(dir, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      const auto ext = it->path().extension();
      if (ext == ".fbt" || ext == ".adp" || ext == ".dtp" || ext == ".sub")
        files.push_back(it->path());
    }
    if (ec) {
      std::cerr << "jb types: cannot read " << dir << ": " << ec.message() << '\n';
      return kExitBadInput;
    }
    std::sort(files.begin(), files.end());
    TypeLoader loader({dir});
    for (const fs::path& f : files) {
      const std::string name = f.stem().string();
      if (registry.contains(name)) continue;  // its C++ implementation wins (listed above)
      TypeLibrary types = jb::blocks::joint_type_library();
      auto tf = loader.load_file(f, types);
      std::string kind = tf ? kind_name(tf->kind) : "unreadable file", why;
      if (tf && tf->body) {
        // A basic or simple FB runs from its Structured Text if the engine takes all of it.
        Result<bool> ok = true;
        if (auto st = loader.st_type(*tf, f, types); !st) {
          ok = st.error();
        } else if (auto block = jb::st::make_block(**st); !block) {
          ok = block.error();
        }
        const bool simple = tf->kind == TypeFile::Kind::Simple;
        kind = std::string(simple ? "simple" : "basic") +
               (ok ? " FB (file, Structured Text)" : " FB (file, interface only)");
        if (!ok) {
          why = ok.error().message;
          // The message starts with the file, which the line shows already.
          if (why.rfind(f.string(), 0) == 0) why = why.substr(f.string().size());
          if (!why.empty() && why[0] == ':') why = why.substr(why.find(' ') + 1);
        }
      }
      std::printf("%-16s %-34s %s%s\n", name.c_str(), kind.c_str(), f.string().c_str(),
                  why.empty() ? "" : ("  (does not run: " + why + ")").c_str());
    }
  }
  return 0;
}

}  // namespace jb::cli
