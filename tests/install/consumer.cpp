// Another project's program against the installed jointblocks: a block type of its own (SCALE,
// OUT = K * IN) registered beside the built-in and joint-module blocks, run in a system file it
// writes; and the robot core on the installed SCARA example. Exit 0 only if both give what they
// must.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/common/data_dir.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/system.hpp"

namespace {

class Scale final : public jb::rt::Basic<Scale> {
 public:
  jb::rt::In<double> K{*this, "K", "2.0"};
  jb::rt::In<double> IN{*this, "IN"};
  jb::rt::EventIn REQ{*this, "REQ", {&K, &IN}};
  jb::rt::Out<double> OUT{*this, "OUT"};
  jb::rt::EventOut CNF{*this, "CNF", {&OUT}};
  void on(const jb::rt::EventIn&) override {
    OUT = *K * *IN;
    CNF();
  }
};

int fail(const char* what) {
  std::fprintf(stderr, "consumer: %s\n", what);
  return 1;
}

}  // namespace

int main() {
  jb::rt::TypeRegistry registry(jb::blocks::joint_block_registry());
  registry.add<Scale>("SCALE", "OUT = K * IN");

  // START.COLD -> A.REQ, A.CNF -> B.REQ: 1.5 * 2 * 3 = 9.
  const auto file = std::filesystem::temp_directory_path() / "jb_consumer.sys";
  std::ofstream(file)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"A\" Type=\"SCALE\"><Parameter Name=\"IN\" Value=\"1.5\"/></FB>"
         "<FB Name=\"B\" Type=\"SCALE\"><Parameter Name=\"K\" Value=\"3.0\"/></FB>"
         "<EventConnections><Connection Source=\"A.CNF\" Destination=\"B.REQ\"/>"
         "</EventConnections><DataConnections><Connection Source=\"A.OUT\" "
         "Destination=\"B.IN\"/></DataConnections></SubAppNetwork></Application>"
         "<Device Name=\"D\"><Resource Name=\"R\" Type=\"EMB_RES\"><FBNetwork><EventConnections>"
         "<Connection Source=\"START.COLD\" Destination=\"A.REQ\"/></EventConnections>"
         "</FBNetwork></Resource></Device><Mapping From=\"App.A\" To=\"D.R.A\"/>"
         "<Mapping From=\"App.B\" To=\"D.R.B\"/></System>";
  jb::rt::SystemOptions options;
  options.registry = &registry;
  options.manual_clock = true;
  auto sys = jb::rt::System::load(file, options);
  if (!sys) return fail(sys.error().message.c_str());
  (*sys)->start_manual();
  const jb::rt::Block* b = (*sys)->find("App.B");
  const double out =
      *static_cast<const double*>(b->data_output_storage(b->interface().find_data_output("OUT")));
  std::printf("consumer: SCALE chain gives %g\n", out);
  if (out != 9.0) return fail("the SCALE chain did not give 9");

  // The robot core on the installed example: the SCARA stretched out reaches 0.8 m.
  auto scara = jb::load_robot((jb::data_dir("examples") / "robots" / "scara.urdf").string());
  if (!scara) return fail(scara.error().message.c_str());
  const jb::Pose p = jb::forward_kinematics(*scara, std::vector<double>{0.0, 0.0, 0.0, 0.0});
  std::printf("consumer: SCARA flange at %g m\n", p.p.head<2>().norm());
  if (std::abs(p.p.head<2>().norm() - 0.8) > 1e-12) return fail("the SCARA's reach is not 0.8 m");
  std::printf("consumer: ok\n");
  return 0;
}
