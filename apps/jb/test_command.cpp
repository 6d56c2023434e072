#include "test_command.hpp"
#include "jointblocks/common/exit_codes.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <optional>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/service_sequence.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/st/st_block.hpp"
#include "junit_report.hpp"
#include "test_drive.hpp"

namespace jb::cli {
namespace {

namespace fs = std::filesystem;
using namespace jb::rt;

struct TestArgs {
  std::vector<std::string> types;
  std::vector<std::string> type_dirs;
  std::string sequence;
  std::string junit;
  bool prefer_type_files = false;
  std::string record;  ///< a table of inputs to fire and record as a new sequence
  std::string output;  ///< where the type file with the recorded sequence goes
};

/// The .fbt files a TYPE argument names: a file, the .fbt files under a folder, or a type name
/// found on the type path.
Result<std::vector<fs::path>> files_of(const std::string& arg, const std::vector<fs::path>& path) {
  std::error_code ec;
  if (fs::is_directory(arg, ec)) {
    std::vector<fs::path> out;
    for (auto it = fs::recursive_directory_iterator(arg, ec); !ec && it != fs::end(it);
         it.increment(ec))
      if (it->is_regular_file(ec) && it->path().extension() == ".fbt") out.push_back(it->path());
    if (ec) return Error{arg + ": cannot read it: " + ec.message()};
    std::sort(out.begin(), out.end());
    return out;
  }
  if (fs::is_regular_file(arg, ec)) return std::vector<fs::path>{arg};
  for (const fs::path& dir : path) {
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
         it.increment(ec))
      if (it->is_regular_file(ec) && it->path().filename() == arg + ".fbt")
        return std::vector<fs::path>{it->path()};
  }
  return Error{arg + ": no such file or folder, and no " + arg + ".fbt on the type path" +
               " (--types DIR adds to it)"};
}

/// Fresh instances of the block this runtime runs for the type of one file: its C++ block where
/// one has the type's name (unless the file is preferred), else the file's own basic or simple
/// FB, loaded and checked once for all the file's sequences (each instance compiles its
/// algorithms against its own variables, as in a network).
class BlockMaker {
 public:
  static Result<BlockMaker> for_file(const fs::path& file, const std::string& type,
                                     const TestArgs& a) {
    BlockMaker m;
    m.type_ = type;
    const TypeRegistry& registry = jb::blocks::joint_block_registry();
    if (!a.prefer_type_files && registry.contains(type)) return m;
    std::vector<fs::path> path{file.has_parent_path() ? file.parent_path() : fs::path(".")};
    for (const auto& d : a.type_dirs) path.emplace_back(d);
    path.push_back(jb::blocks::joint_types_dir());
    TypeLoader loader(path);
    auto tf = loader.load_file(file, *m.types_);
    if (!tf) return tf.error();
    if (tf->body) {
      auto st = loader.st_type(*tf, file, *m.types_);
      if (!st) return st.error();
      m.st_ = *st;
      return m;
    }
    if (registry.contains(type)) return m;
    return Error{file.string() + ": " + type +
                 (tf->composite ? " is a composite: jb test runs basic, simple and C++ blocks"
                                : " has no implementation in this runtime")};
  }

  Result<std::unique_ptr<Block>> make() const {
    if (st_) return jb::st::make_block(*st_);
    return jb::blocks::joint_block_registry().create(type_);
  }

 private:
  std::string type_;
  std::unique_ptr<TypeLibrary> types_ = std::make_unique<TypeLibrary>();  ///< what blocks point to
  std::shared_ptr<const jb::st::StType> st_;
};

/// A harness whose system has the resting drive 'test_drive' (a fresh one each case: every
/// harness is a system of its own).
std::unique_ptr<BlockHarness> harness_with_test_drive(std::unique_ptr<Block> block) {
  auto harness = std::make_unique<BlockHarness>(std::move(block));
  jb::blocks::drive_registry(harness->services())
      .add(RestingTestDrive::kName, std::make_shared<RestingTestDrive>());
  return harness;
}

/// `--record INPUTS.csv -o OUT.fbt`: the table fired through a fresh block of the one type,
/// what it did written as a new sequence of the type's file.
int record(const TestArgs& a, const std::vector<fs::path>& files) {
  if (files.size() != 1 || a.output.empty()) {
    std::cerr << "jb test: --record takes one type file and -o FILE\n";
    return kExitBadInput;
  }
  const fs::path& file = files[0];
  std::ifstream table_in(a.record, std::ios::binary), type_in(file, std::ios::binary);
  if (!table_in || !type_in) {
    std::cerr << "jb test: cannot read " << (table_in ? file.string() : a.record) << '\n';
    return kExitBadInput;
  }
  const std::string table((std::istreambuf_iterator<char>(table_in)),
                          std::istreambuf_iterator<char>());
  const std::string fbt((std::istreambuf_iterator<char>(type_in)),
                        std::istreambuf_iterator<char>());
  auto rows = parse_input_table(table, a.record);
  auto service = load_service(file);
  if (!rows || !service) {
    std::cerr << "jb test: " << (rows ? service.error().message : rows.error().message) << '\n';
    return kExitBadInput;
  }
  auto maker = BlockMaker::for_file(file, service->type, a);
  if (!maker) {
    std::cerr << "jb test: " << maker.error().message << '\n';
    return kExitBadInput;
  }
  auto block = maker->make();
  if (!block) {
    std::cerr << "jb test: " << block.error().message << '\n';
    return kExitBadInput;
  }
  (*block)->set_identity(service->type, service->type);
  auto harness = harness_with_test_drive(std::move(*block));
  const std::string interface = service->left.empty() ? service->type : service->left;
  const std::string name = a.sequence.empty() ? "recorded" : a.sequence;
  auto seq = record_sequence(name, interface, *rows, *harness);
  if (!seq) {
    std::cerr << "jb test: " << a.record << ": " << seq.error().message << '\n';
    return kExitBadInput;
  }
  auto text = with_sequence(fbt, *seq, interface);
  if (!text) {
    std::cerr << "jb test: " << file.string() << ": " << text.error().message << '\n';
    return kExitBadInput;
  }
  std::ofstream out(a.output, std::ios::binary);
  out << *text;
  if (!out) {
    std::cerr << "jb test: cannot write " << a.output << '\n';
    return kExitBadInput;
  }
  std::printf("recorded '%s' (%zu transactions) into %s\n", name.c_str(), seq->transactions.size(),
              a.output.c_str());
  return 0;
}

int run_tests(const TestArgs& a) {
  std::vector<fs::path> path;
  for (const auto& d : a.type_dirs) path.emplace_back(d);
  path.push_back(jb::blocks::joint_types_dir());
  std::vector<fs::path> files;
  for (const std::string& t : a.types) {
    auto f = files_of(t, path);
    if (!f) {
      std::cerr << "jb test: " << f.error().message << '\n';
      return kExitBadInput;
    }
    files.insert(files.end(), f->begin(), f->end());
  }
  if (!a.record.empty()) return record(a, files);
  std::vector<CaseResult> results;
  for (const fs::path& file : files) {
    auto service = load_service(file);
    if (!service) {
      std::cerr << "jb test: " << service.error().message << '\n';
      return kExitBadInput;
    }
    std::optional<Result<BlockMaker>> maker;  // made at the first sequence that runs
    for (const ServiceSequence& seq : service->sequences) {
      if (!a.sequence.empty() && seq.name != a.sequence) continue;
      CaseResult r{service->type.empty() ? file.stem().string() : service->type, seq.name, {}, 0.0};
      const auto start = std::chrono::steady_clock::now();
      if (!maker) maker.emplace(BlockMaker::for_file(file, service->type, a));
      auto block = *maker ? (*maker)->make() : Result<std::unique_ptr<Block>>((*maker).error());
      if (!block) {
        r.outcome = {SequenceOutcome::Kind::Failed, block.error().message};
      } else {
        (*block)->set_identity(service->type, service->type);
        auto harness = harness_with_test_drive(std::move(*block));
        r.outcome = run_sequence(*service, seq, *harness);
      }
      r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const char* word = r.outcome.kind == SequenceOutcome::Kind::Passed   ? "passed"
                         : r.outcome.kind == SequenceOutcome::Kind::Failed ? "failed"
                                                                           : "skipped";
      std::printf("%s: %s %s%s%s\n", r.suite.c_str(), r.name.c_str(), word,
                  r.outcome.message.empty() ? "" : ": ", r.outcome.message.c_str());
      results.push_back(std::move(r));
    }
  }
  std::size_t passed = 0, failed = 0, skipped = 0;
  for (const auto& r : results) {
    passed += r.outcome.kind == SequenceOutcome::Kind::Passed;
    failed += r.outcome.kind == SequenceOutcome::Kind::Failed;
    skipped += r.outcome.kind == SequenceOutcome::Kind::Skipped;
  }
  std::printf("%zu passed, %zu failed%s\n", passed, failed,
              skipped ? (", " + std::to_string(skipped) + " skipped").c_str() : "");
  std::fflush(stdout);
  if (!a.junit.empty() && !write_junit(a.junit, results)) {
    std::cerr << "jb test: cannot write " << a.junit << '\n';
    return kExitBadInput;
  }
  if (results.empty()) {
    std::cerr << "jb test: no service sequence to run"
              << (a.sequence.empty() ? "" : " named '" + a.sequence + "'") << '\n';
    return 1;
  }
  return failed == 0 && passed > 0 ? 0 : 1;
}

}  // namespace

void add_test_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<TestArgs>();
  CLI::App* cmd = app.add_subcommand(
      "test", "run block types' service sequences (the <Service> of their .fbt) as unit tests");
  cmd->add_option("type", args->types,
                  "an .fbt file, a folder of them, or a type name on the type path")
      ->required();
  cmd->add_option("--types", args->type_dirs,
                  "more directories to search for .fbt/.adp/.dtp files");
  cmd->add_option("--sequence", args->sequence, "run only the sequences of this name");
  cmd->add_option("--junit", args->junit, "also write the results as JUnit XML to this file");
  cmd->add_option("--record", args->record,
                  "fire this table of input events and values (CSV: event,PORT,...) and write "
                  "what the block did as a new sequence (named by --sequence; default "
                  "'recorded') of the type's file, to -o");
  cmd->add_option("-o,--output", args->output, "with --record: the type file to write");
  cmd->add_flag("--prefer-type-files", args->prefer_type_files,
                "test a basic or simple FB's .fbt even where a C++ block has its name (by "
                "default the C++ block is what is tested)");
  cmd->callback([&exit_code, args] { exit_code = run_tests(*args); });
}

}  // namespace jb::cli
