// The same files on two machines: the distributed SCARA split over two network namespaces joined
// by a veth pair (the simulator and the planner on one "host", the four joint modules on the
// other), each process on its host's address only, discovery by unicast to both. The arm must
// end where the same deployment on one host leaves it, to the last bit. The namespaces and the
// link are made and removed here; where the machine forbids them (no root, no CAP_NET_ADMIN, no
// `ip`) the test is skipped with the reason.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <future>
#include <sstream>
#include <string>
#include <vector>

namespace jb {
namespace {

struct CommandResult {
  int code;
  std::string out;
};

CommandResult shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// "drive 'arm' made 1500 steps; q = ..." of the simulator's device.
std::string final_state(const std::string& out) {
  std::stringstream ss(out);
  for (std::string l; std::getline(ss, l);)
    if (const auto at = l.find("drive 'arm' made "); at != std::string::npos) return l.substr(at);
  return {};
}

/// Two network namespaces and a veth pair between them, removed on destruction.
struct TwoHosts {
  std::string a, b, address_a, address_b, error;
  TwoHosts() {
    const std::string id = std::to_string(getpid() % 100000);
    a = "jbA" + id;
    b = "jbB" + id;
    const std::string net = "10.199." + std::to_string(getpid() % 250 + 1) + ".";
    address_a = net + "1";
    address_b = net + "2";
    const std::string va = "jbva" + id, vb = "jbvb" + id;
    for (const std::string& step :
         {"ip netns add " + a, "ip netns add " + b,
          "ip link add " + va + " type veth peer name " + vb, "ip link set " + va + " netns " + a,
          "ip link set " + vb + " netns " + b,
          "ip -n " + a + " addr add " + address_a + "/24 dev " + va,
          "ip -n " + b + " addr add " + address_b + "/24 dev " + vb,
          "ip -n " + a + " link set lo up", "ip -n " + b + " link set lo up",
          "ip -n " + a + " link set " + va + " up", "ip -n " + b + " link set " + vb + " up"}) {
      const CommandResult r = shell(step);
      if (r.code != 0) {
        error = step + ": " + r.out;
        return;
      }
    }
  }
  ~TwoHosts() {
    shell("ip netns del " + a);  // takes the veth pair with it
    shell("ip netns del " + b);
  }
};

TEST(TwoHosts, TheDistributedScaraRunsSplitOverTwoNetworkNamespaces) {
  if (shell("command -v ip").code != 0) GTEST_SKIP() << "no `ip` command (iproute2)";
  TwoHosts hosts;
  if (!hosts.error.empty())
    GTEST_SKIP() << "this machine does not allow network namespaces: " << hosts.error;
  const std::string root = std::string(JB_EXAMPLES_DIR) + "/..";
  const std::string file = "examples/scara_distributed.sys";
  // On one host first: the reference.
  const CommandResult one = shell("cd '" + root + "' && " + JB_BINARY + " deploy " + file +
                                  " --for 60s --watchdog 200ms");
  ASSERT_EQ(one.code, 0) << one.out;
  const std::string expected = final_state(one.out);
  ASSERT_NE(expected.find("made 1500 steps"), std::string::npos) << one.out;

  // Then over the link: Sim and Task on host A, the joints on host B.
  const std::string partition = "jb-two-hosts-" + std::to_string(getpid());
  struct Placed {
    std::string device, ns, address;
  };
  const std::vector<Placed> placed = {
      {"Sim", hosts.a, hosts.address_a},    {"Task", hosts.a, hosts.address_a},
      {"Joint1", hosts.b, hosts.address_b}, {"Joint2", hosts.b, hosts.address_b},
      {"Joint3", hosts.b, hosts.address_b}, {"Joint4", hosts.b, hosts.address_b}};
  std::vector<std::future<CommandResult>> runs;
  for (const Placed& p : placed) {
    const std::string cmd = "cd '" + root + "' && ip netns exec " + p.ns + " " + JB_BINARY +
                            " run " + file + " --device " + p.device + " --interface " + p.address +
                            " --peer " + hosts.address_a + " --peer " + hosts.address_b +
                            " --partition " + partition + " --wait 20s --for 60s --watchdog 200ms";
    runs.push_back(std::async(std::launch::async, [cmd] { return shell(cmd); }));
  }
  std::vector<CommandResult> results;
  for (auto& r : runs) results.push_back(r.get());
  for (std::size_t i = 0; i < placed.size(); ++i) {
    SCOPED_TRACE(placed[i].device + " on " + placed[i].ns);
    EXPECT_EQ(results[i].code, 0) << results[i].out;
    EXPECT_NE(results[i].out.find(" 0 refused"), std::string::npos) << results[i].out;
  }
  EXPECT_EQ(final_state(results[0].out), expected) << results[0].out;
}

}  // namespace
}  // namespace jb
