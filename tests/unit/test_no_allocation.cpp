// The control cycle allocates nothing: every per-joint step, the whole-chain functions, event
// dispatch and the whole SCARA network against Bullet run under a counter of
//  - every form of the global operator new (plain, array, over-aligned), always, and
//  - malloc, calloc, realloc, aligned_alloc and posix_memalign, called by anything in the
//    process (Bullet's btAlignedAlloc, Eigen, the C library), except in the sanitizer build, where
//    AddressSanitizer owns malloc; there only operator new is counted;
// and, outside the sanitizer build, under a counter of pthread_mutex_lock and trylock (std::mutex,
// the logger's sinks): the cycle takes no lock and so cannot be logging either.
#include <gtest/gtest.h>
#include <unistd.h>

#include <dlfcn.h>
#include <pthread.h>
#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include <cerrno>
#include <cstdlib>
#include <mutex>
#include <new>

#include "allocation_counter.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/joint_transform.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/remote_links.hpp"
#include "jointblocks/runtime/system.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "jointblocks/scenario/tracking_run.hpp"
#include "jointblocks/st/st_block.hpp"
#include "standard_options.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

using test::AllocationCounter;
using test::g_allocations;
using test::g_locks;
using test::kCountsMalloc;

TEST(NoAllocation, CounterSeesAnAllocation) {
  const rt::DataType& mat6_type = rt::type_of<Mat6>();  // builds the type table first
  // operator new counts once, and once more where the malloc below it is counted too.
  const long per_new = kCountsMalloc ? 2 : 1;
  AllocationCounter c;
  auto* p = new int(3);
  EXPECT_EQ(c.count(), per_new);
  delete p;
  struct alignas(64) Line {
    double x[8];
  };
  Line* volatile line = new Line;  // volatile: the compiler may not elide the pair
  EXPECT_EQ(c.count(), 2 * per_new);
  delete line;
  rt::Value mat6(mat6_type);  // a value of more than a line: over-aligned storage
  EXPECT_EQ(c.count(), 3 * per_new);
  if (kCountsMalloc) {
    // A C allocation, as Bullet's btAlignedAlloc makes.
    void* volatile m = std::malloc(24);
    EXPECT_EQ(c.count(), 3 * per_new + 1);
    std::free(m);
    std::mutex mutex;
    const long locks = c.locks();
    { std::lock_guard hold(mutex); }
    EXPECT_EQ(c.locks(), locks + 1);
  }
}

TEST(NoAllocation, AStructuredTextBlocksEventsFlattenedAndWalked) {
  // A basic FB from its .fbt text: an algorithm with a VAR_TEMP array, FOR, CASE, LREAL and
  // TIME arithmetic; an ECC with a guard (walked at run time) and without (flattened).
  const char* fbt =
      "<FBType Name=\"Busy\"><InterfaceList>"
      "<EventInputs><Event Name=\"REQ\"><With Var=\"N\"/></Event><Event Name=\"TICK\"/>"
      "</EventInputs>"
      "<EventOutputs><Event Name=\"CNF\"><With Var=\"SUM\"/><With Var=\"X\"/></Event>"
      "<Event Name=\"BIG\"/></EventOutputs>"
      "<InputVars><VarDeclaration Name=\"N\" Type=\"DINT\"/></InputVars>"
      "<OutputVars><VarDeclaration Name=\"SUM\" Type=\"DINT\"/>"
      "<VarDeclaration Name=\"X\" Type=\"LREAL\"/><VarDeclaration Name=\"T\" Type=\"TIME\"/>"
      "<VarDeclaration Name=\"BIGS\" Type=\"UDINT\"/>"
      "</OutputVars></InterfaceList><BasicFB><ECC><ECState Name=\"START\"/>"
      "<ECState Name=\"Step\"><ECAction Algorithm=\"step\" Output=\"CNF\"/></ECState>"
      "<ECState Name=\"Big\"><ECAction Algorithm=\"big\" Output=\"BIG\"/></ECState>"
      "<ECState Name=\"Tick\"><ECAction Algorithm=\"tick\" Output=\"CNF\"/></ECState>"
      "<ECTransition Source=\"START\" Destination=\"Step\" Condition=\"REQ\"/>"
      "<ECTransition Source=\"START\" Destination=\"Tick\" Condition=\"TICK\"/>"
      "<ECTransition Source=\"Tick\" Destination=\"START\" Condition=\"1\"/>"
      "<ECTransition Source=\"Step\" Destination=\"Big\" Condition=\"SUM &gt; 100\"/>"
      "<ECTransition Source=\"Step\" Destination=\"START\" Condition=\"1\"/>"
      "<ECTransition Source=\"Big\" Destination=\"START\" Condition=\"1\"/></ECC>"
      "<Algorithm Name=\"step\"><ST><![CDATA[ALGORITHM step\n"
      "VAR_TEMP w : ARRAY [0..3] OF DINT := [1, 2, 3, 4]; k : INT; END_VAR\n"
      "FOR k := 0 TO 3 DO w[k] := w[k] * N; END_FOR;\n"
      "SUM := w[0] + w[1] + w[2] + w[3];\n"
      "CASE SUM MOD 3 OF 0: X := SQRT(ABS(X) + 1.0); 1: X := X * 0.5; ELSE X := X + 1.0; "
      "END_CASE;\nT := T + T#1ms;\nEND_ALGORITHM]]></ST></Algorithm>"
      "<Algorithm Name=\"tick\"><ST Text=\"SUM := SUM + 1;\"/></Algorithm>"
      "<Algorithm Name=\"big\"><ST Text=\"BIGS := BIGS + 1;\"/></Algorithm></BasicFB></FBType>";
  rt::TypeLibrary types = jb::test::standard_types();
  auto tf = rt::parse_type_file(fbt, "Busy.fbt", types);
  ASSERT_TRUE(tf) << tf.error().message;
  st::StType type{tf->name, "Busy.fbt", tf->interface, tf->body, tf->arrays};
  ASSERT_TRUE(st::check_type(type));
  auto block = st::make_block(type);
  ASSERT_TRUE(block) << block.error().message;
  // In a resource, as in a network (its events go to the resource's queue), not running.
  rt::Device device("dev", true);
  rt::Resource& res = device.add_resource("RES");
  rt::Block& b = **block;
  res.adopt(std::move(*block));
  b.finish_wiring();
  auto* n = static_cast<std::int32_t*>(b.data_input_storage(0));
  *n = 1;
  b.receive_event(0);  // once before counting
  AllocationCounter c;
  std::int32_t sum = 0;
  for (int k = 0; k < 1000; ++k) {
    *n = k % 20;  // SUM = 10 N: past 100 for N >= 11, through the guard to BIG
    b.receive_event(0);
    sum += *static_cast<const std::int32_t*>(b.data_output_storage(0));
    b.receive_event(1);  // TICK: SUM + 1, by the flattened path (no guard on its way)
    sum -= *static_cast<const std::int32_t*>(b.data_output_storage(0)) - 1;
  }
  EXPECT_EQ(c.count(), 0);
  EXPECT_EQ(c.locks(), 0);
  EXPECT_EQ(sum, 0);  // each TICK added one to what REQ computed
  // The guarded transition was taken where SUM > 100: N = 11..19, 9 in every 20 events.
  EXPECT_EQ(*static_cast<const std::uint32_t*>(b.data_output_storage(3)), 50u * 9u);
  EXPECT_EQ(*static_cast<const std::int32_t*>(b.data_output_storage(0)), 10 * 19 + 1);
  EXPECT_EQ(*st::st_fault(b), "");
}

TEST(NoAllocation, PerJointStepsAndTheWholeCycle) {
  const auto chain = load_robot(test::examples("robots/scara.urdf"));
  ASSERT_TRUE(chain);
  const Chain& c = *chain;
  const std::vector<double> q = {0.3, 0.2, -0.1, 0.24}, qd = {0.1, -0.2, 0.3, 0.01},
                            qdd = {1, 2, 3, 0.1};
  std::vector<double> qdot(4), tau(4);
  DpWorkspace ws;
  Twist x;
  x << 0.1, -0.2, 0.0, 0.0, 0.0, 0.1;
  const DampingParams damping{0.1, 0.05};

  AllocationCounter counter;
  double sink = 0.0;
  for (int rep = 0; rep < 10; ++rep) {
    // The steps one joint module runs.
    const Pose A = joint_transform(c.joints[3], q[3]);
    KinematicsBackwardMessage in, out;
    JointKinematics jk;
    kinematics_backward_step(c.joints[3], A, damping, in, out, jk);
    double qd_acc = 0.0;
    const Twist eps = kinematics_forward_step(jk, x, qd_acc);
    const Twist s = folded_reference(out.V, x, 100);
    const Twist e = pose_error(out.tip, Pose::identity());
    JointDynamics jd;
    const LinkMotion m =
        rne_forward_step(c.joints[3], A, qd[3], qdd[3], base_motion(Vec3(0, 0, -9.81)), jd);
    double t = 0.0;
    const Wrench w = rne_backward_step(c.joints[3], jd, Wrench{}, t);
    // The whole chain, ring and folded.
    dp_solve(c, q, x, DpOptions{20, damping, IterationMode::Ring}, qdot, ws);
    dp_solve(c, q, x, DpOptions{100, damping, IterationMode::Folded}, qdot, ws);
    inverse_dynamics(c, q, qd, qdd, Vec3(0, 0, -9.81), tau);
    sink += eps(0) + s(0) + e(0) + m.dv(0) + w.f(0) + t + qd_acc + forward_kinematics(c, q).p(0);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(counter.locks(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(NoAllocation, EventDispatchOnceRunning) {
  // A ring of 100 blocks with data (E_CTU counting itself, E_SWITCH sampling its Q) and a
  // MAT6-free but WITH-heavy path: once built and started, dispatching allocates nothing.
  using namespace rt;
  test::ManualResource m;
  Resource& res = m.res;
  auto built = m.build(test::counting_ring());
  ASSERT_TRUE(built) << built.error().message;
  res.start_manual();
  res.enqueue(EventTarget{built->find("C0"), 0});
  res.run_until_idle(1000);  // warm up
  AllocationCounter counter;
  const std::size_t n = res.run_until_idle(200000);
  EXPECT_EQ(n, 200000u);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(counter.locks(), 0);
}

TEST(NoAllocation, GenericFunctionBlocksAndAnImplicitConversion) {
  // A ring of generic blocks typed at load time (F_ADD, F_MUL and F_LIMIT LREAL) and typed ones
  // (F_LREAL_TO_DINT's DINT widened on its connection into F_LINT_TO_LREAL's LINT): once built,
  // their events allocate nothing.
  using namespace rt;
  test::ManualResource m;
  Resource& res = m.res;
  NetworkSpec s;
  s.blocks.push_back({"ADD", "F_ADD", {{"IN2", "DINT#1", {}}}, {}, {}});
  s.blocks.push_back({"MUL", "F_MUL", {{"IN2", "LREAL#0.5", {}}}, {}, {}});
  s.blocks.push_back({"LIM", "F_LIMIT", {{"MN", "0.0", {}}, {"MX", "1.0E6", {}}}, {}, {}});
  s.blocks.push_back({"CONV", "F_LREAL_TO_DINT", {}, {}, {}});
  s.blocks.push_back({"WIDE", "F_LINT_TO_LREAL", {}, {}, {}});
  auto link = [&](const char* from, const char* to, const char* out, const char* in) {
    s.connections.push_back(
        {ConnectionKind::Event, std::string(from) + ".CNF", std::string(to) + ".REQ", {}});
    s.connections.push_back(
        {ConnectionKind::Data, std::string(from) + "." + out, std::string(to) + "." + in, {}});
  };
  link("ADD", "MUL", "OUT", "IN1");
  link("MUL", "LIM", "OUT", "IN");
  link("LIM", "CONV", "OUT", "IN");
  link("CONV", "WIDE", "OUT", "IN");  // DINT into LINT: widened on the connection
  link("WIDE", "ADD", "OUT", "IN1");
  auto built = m.build(s);
  ASSERT_TRUE(built) << built.error().message;
  EXPECT_EQ(built->find("ADD")->data_output_type(0).name(), "LREAL");
  EXPECT_EQ(built->find("WIDE")->data_input_type(0).name(), "LINT");
  res.start_manual();
  res.enqueue(EventTarget{built->find("ADD"), 0});
  res.run_until_idle(1000);  // warm up
  AllocationCounter counter;
  EXPECT_EQ(res.run_until_idle(100000), 100000u);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(counter.locks(), 0);
}

TEST(NoAllocation, ThePathPlannerFromItsFirstRequest) {
  // The path is built at INIT; the first REQ only sets the orientation to hold, in place.
  using namespace rt;
  Device device("dev", true);
  Resource& res = device.add_resource("RES");
  TypeLibrary types;
  types.registry = &blocks::joint_block_registry();
  Placement placement;
  placement.default_resource = &res;
  NetworkSpec s;
  s.blocks.push_back({"P",
                      "PATH_PLANNER",
                      {{"POINTS", "'0.7 0.3 0.16; -0.3 -0.7 0.16'", {}},
                       {"POSE",
                        "[0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.7, 0.3, "
                        "0.16, 1.0]",
                        {}}},
                      {},
                      {}});
  auto built = build_network(s, types, placement);
  ASSERT_TRUE(built) << built.error().message;
  Block* p = built->find("P");
  const auto& iface = p->interface();
  const auto init = static_cast<std::uint32_t>(iface.find_event_input("INIT"));
  const auto req = static_cast<std::uint32_t>(iface.find_event_input("REQ"));
  res.start_manual();
  res.enqueue(EventTarget{p, init});
  res.run_until_idle();
  ASSERT_TRUE(*static_cast<const bool*>(p->data_output_storage(iface.find_data_output("QO"))));
  AllocationCounter counter;
  for (int k = 0; k < 3; ++k) {
    res.enqueue(EventTarget{p, req});
    res.run_until_idle();
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(counter.locks(), 0);
  // And it is following the path (not holding where the flange is): T advanced to 2 ms.
  EXPECT_DOUBLE_EQ(*static_cast<const double*>(p->data_output_storage(iface.find_data_output("T"))),
                   2e-3);
  EXPECT_FALSE(
      *static_cast<const bool*>(p->data_output_storage(iface.find_data_output("FINISHED"))));
}

/// Hands a message straight to the receiving side's callback, on the sending thread, and says
/// that it receives on a thread of its own (as the DDS transport does) when `own_thread`: then
/// an idle receiving resource runs the message's work on the sender's thread.
class DirectTransport final : public rt::Transport {
 public:
  struct Net {
    std::map<std::pair<std::string, std::string>, Receive> receivers;
    std::map<std::pair<std::string, std::string>, std::uint64_t> sequences;
  };
  DirectTransport(Net& net, bool own_thread) : net_(net), own_thread_(own_thread) {}
  bool receives_on_own_thread() const override { return own_thread_; }
  class Out final : public Outbound {
   public:
    Out(Net& net, std::pair<std::string, std::string> key) : net_(net), key_(std::move(key)) {}
    bool send(std::span<const std::byte> m, std::uint64_t cycle) override {
      net_.receivers.at(key_)(++net_.sequences.at(key_), cycle, m);
      return true;
    }
    int matched() const override { return 1; }

   private:
    Net& net_;
    std::pair<std::string, std::string> key_;
  };
  class In final : public Inbound {
   public:
    int matched() const override { return 1; }
  };
  Result<Outbound*> outbound(const std::string& from, const std::string& to, std::size_t) override {
    net_.sequences[{from, to}] = 0;
    outs_.push_back(std::make_unique<Out>(net_, std::make_pair(from, to)));
    return outs_.back().get();
  }
  Result<Inbound*> inbound(const std::string& from, const std::string& to, std::size_t,
                           Receive on_message) override {
    net_.receivers[{from, to}] = std::move(on_message);
    return &in_;
  }
  Result<Outbound*> topic_writer(const std::string&, std::size_t) override {
    return Error{"no topics here"};
  }
  Result<Inbound*> topic_reader(const std::string&, std::size_t, Receive) override {
    return Error{"no topics here"};
  }

 private:
  Net& net_;
  bool own_thread_;
  In in_;
  std::vector<std::unique_ptr<Out>> outs_;
};

/// Two devices playing ping-pong: A's counter's CUO (with CV) counts on B's, whose CUO counts
/// on A's again, for ever.
std::filesystem::path ping_pong_system() {
  const auto file = std::filesystem::temp_directory_path() /
                    ("jb_no_allocation_ping_pong_" + std::to_string(::getpid()) + ".sys");
  std::ofstream(file)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"Ping\" Type=\"E_CTU\"/><FB Name=\"Pong\" Type=\"E_CTU\"/>"
         "<FB Name=\"Seen\" Type=\"E_CTU\"/><EventConnections>"
         "<Connection Source=\"Ping.CUO\" Destination=\"Pong.CU\"/>"
         "<Connection Source=\"Pong.CUO\" Destination=\"Ping.CU\"/>"
         "<Connection Source=\"Ping.CUO\" Destination=\"Seen.CU\"/></EventConnections>"
         "<DataConnections><Connection Source=\"Ping.CV\" Destination=\"Seen.PV\"/>"
         "</DataConnections></SubAppNetwork></Application>"
         "<Device Name=\"A\"><Resource Name=\"R\" Type=\"EMB_RES\"><FBNetwork><EventConnections>"
         "<Connection Source=\"START.COLD\" Destination=\"Ping.CU\"/></EventConnections>"
         "</FBNetwork></Resource></Device><Device Name=\"B\"><Resource Name=\"R\" "
         "Type=\"EMB_RES\"/></Device><Mapping From=\"App.Ping\" To=\"A.R.Ping\"/>"
         "<Mapping From=\"App.Pong\" To=\"B.R.Pong\"/><Mapping From=\"App.Seen\" "
         "To=\"B.R.Seen\"/></System>";
  return file;
}

std::unique_ptr<rt::System> load_device(const char* device, rt::Transport& t) {
  rt::SystemOptions o = jb::test::standard_options();
  o.device = device;
  o.transport = &t;
  o.manual_clock = true;
  auto s = rt::System::load(ping_pong_system(), o);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? std::move(*s) : nullptr;
}

TEST(NoAllocation, MessagesBetweenDevicesPostedToTheirResources) {
  // Each message: a batch at the sender's burst end, checked and stored on arrival, posted to
  // the receiving resource (it is busy: here, never started) and applied there.
  DirectTransport::Net net;
  DirectTransport ta(net, false), tb(net, false);
  auto a = load_device("A", ta);
  auto b = load_device("B", tb);
  ASSERT_TRUE(a && b);
  a->start_manual();
  b->start_manual();
  auto round = [&] {
    a->run_until_idle();
    b->run_until_idle();
  };
  for (int i = 0; i < 100; ++i) round();  // warm up (the inboxes grow to their size)
  AllocationCounter counter;
  for (int i = 0; i < 2000; ++i) round();
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GE(b->links()->counters().received.load(), 2100u);
  EXPECT_EQ(b->links()->counters().rejected() + a->links()->counters().rejected(), 0u);
}

TEST(NoAllocation, MessagesBetweenDevicesRunOnTheTransportsThread) {
  // Both resources running on threads; a message to an idle one runs there and then.
  DirectTransport::Net net;
  DirectTransport ta(net, true), tb(net, true);
  auto a = load_device("A", ta);
  auto b = load_device("B", tb);
  ASSERT_TRUE(a && b);
  b->start();
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // B's thread goes idle
  a->start();
  const auto& received = b->links()->counters().received;
  for (int i = 0; i < 2000 && received.load() < 5000; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  AllocationCounter counter;
  const std::uint64_t before = received.load();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const long allocations = counter.count();
  const std::uint64_t during = received.load() - before;
  a->stop();
  b->stop();
  EXPECT_EQ(allocations, 0) << during << " messages";
  EXPECT_GT(during, 1000u);
  EXPECT_EQ(b->links()->counters().rejected() + a->links()->counters().rejected(), 0u);
}

TEST(NoAllocation, TheWholeControlCycleOfTheScaraNetwork) {
  // The SCARA application from its XML, against Bullet: every event of every cycle (GetAngle,
  // the backward phase, ErrorVal, the forward pass, the Newton-Euler recursions, SetTorque,
  // SimControl's step) runs between two samples of the counter, 1200 cycles apart.
  long at_200 = -1, at_1400 = -1, locks_200 = -1, locks_1400 = -1;
  auto progress = [&](long k, long) {
    if (k == 200) {
      at_200 = g_allocations.load();
      locks_200 = g_locks.load();
    }
    if (k == 1400) {
      at_1400 = g_allocations.load();
      locks_1400 = g_locks.load();
    }
  };
  const auto file = std::filesystem::temp_directory_path() / "jb_no_allocation_scara.sys";
  auto r = scenario::run_tracking(scenario::paper_scara_task(JB_EXAMPLES_DIR), file, progress);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_GE(at_200, 0);
  EXPECT_EQ(at_1400, at_200) << "allocations in 1200 control cycles";
  EXPECT_EQ(locks_1400, locks_200) << "locks taken in 1200 control cycles";
}

}  // namespace
}  // namespace jb
