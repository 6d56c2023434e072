// The distributed SCARA's FOLDED cycle with no controller in it: the same six processes (the
// simulator, four joints, the planner), the same 18 messages a cycle between the same pairs and
// in the same causal order (13 hops on the critical path, docs/performance.md), sized as the
// real ones, over jb_dds's transport (what `jb demo scara --distributed` uses) and over raw UDP
// datagrams on loopback (one blocking receive thread a process: the transport's floor). What the
// SCARA costs beyond these is this project's, not the transport's. The same program then runs
// `jb demo scara --distributed` for 10 s free-running and 10 s paced at 1 kHz, so that the three
// are measured side by side (on an idle machine: six processes share the two cores).
//   build/bin/bench_cycle_pattern            (10 000 pattern cycles each, after a warm-up)
//   build/bin/bench_cycle_pattern --benchmark_filter=Pattern   (the pattern only)
// This program is also its own five helpers (re-executed with --pattern-role=...).
#include <benchmark/benchmark.h>

#include <arpa/inet.h>
#include <linux/futex.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cycle_pattern.hpp"
#include "jointblocks/dds/dds_transport.hpp"

extern char** environ;

namespace {

using namespace jb::bench;

// --- the two transports, behind one interface ---------------------------------------------------

/// One process's end: send(to, message) and a callback for what arrives.
class Net {
 public:
  virtual ~Net() = default;
  virtual void send(Message m) = 0;
  virtual bool ready() const = 0;  ///< every channel this process writes is matched
};

/// Raw UDP on loopback: a datagram per message (the state four times, as Fast DDS sends it to
/// four readers), one blocking receive thread.
class UdpNet final : public Net {
 public:
  UdpNet(int fd, std::array<std::uint16_t, kProcesses> ports, OnMessage on)
      : fd_(fd), ports_(ports), on_(std::move(on)) {
    thread_ = std::thread([this] {
      std::array<std::byte, 256> buf{};
      for (;;) {
        const ssize_t n = recv(fd_, buf.data(), buf.size(), 0);
        if (n < static_cast<ssize_t>(kHeader)) return;  // the socket was shut down
        on_(decode(std::span(buf.data(), static_cast<std::size_t>(n))));
      }
    });
  }
  ~UdpNet() override {
    shutdown(fd_, SHUT_RDWR);
    thread_.join();
    close(fd_);
  }
  void send(Message m) override {
    std::array<std::byte, 256> buf{};
    const auto bytes = encode(m, buf);
    for (int to : receivers(m)) {
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      a.sin_port = htons(ports_[static_cast<std::size_t>(to)]);
      sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a);
    }
  }
  bool ready() const override { return true; }

 private:
  int fd_;
  std::array<std::uint16_t, kProcesses> ports_;
  OnMessage on_;
  std::thread thread_;
};

/// jb_dds's transport: a topic per pair of processes that talk (as a device pair's channel), the
/// state one topic read by the four joints, the participant's QoS (best-effort, loopback).
class DdsNet final : public Net {
 public:
  DdsNet(int self, const std::string& partition, OnMessage on) : on_(std::move(on)) {
    auto p = jb::dds::Participant::create({0, partition, {}, {}, 64});
    if (!p) throw std::runtime_error(p.error().message);
    participant_ = std::move(*p);
    transport_ = std::make_unique<jb::dds::DdsTransport>(*participant_, "pattern");
    auto receive = [this](std::uint64_t, std::uint64_t, std::span<const std::byte> b) {
      on_(decode(b));
    };
    for (const auto& [from, to] : channels()) {
      if (from == self) {
        auto o = transport_->outbound(name(from), name(to), 256);
        if (!o) throw std::runtime_error(o.error().message);
        out_[static_cast<std::size_t>(to)] = *o;
      } else if (to == self) {
        auto i = transport_->inbound(name(from), name(to), 256, receive);
        if (!i) throw std::runtime_error(i.error().message);
      }
    }
    if (self == kSim) {
      auto o = transport_->topic_writer("state", 256);
      if (!o) throw std::runtime_error(o.error().message);
      state_ = *o;
    } else if (self >= kJ1 && self <= kJ4) {
      auto i = transport_->topic_reader("state", 256, receive);
      if (!i) throw std::runtime_error(i.error().message);
    }
  }
  void send(Message m) override {
    std::array<std::byte, 256> buf{};
    const auto bytes = encode(m, buf);
    auto* o = m.kind == Kind::State ? state_ : out_[static_cast<std::size_t>(m.to)];
    o->send(bytes, m.cycle);
  }
  bool ready() const override {
    for (auto* o : out_)
      if (o && !o->connected()) return false;
    return !state_ || state_->matched() == 4;
  }

 private:
  static std::string name(int p) { return "P" + std::to_string(p); }
  OnMessage on_;
  std::unique_ptr<jb::dds::Participant> participant_;
  std::unique_ptr<jb::dds::DdsTransport> transport_;
  std::array<jb::rt::Transport::Outbound*, kProcesses> out_{};
  jb::rt::Transport::Outbound* state_ = nullptr;
};

// --- the helpers (joints, planner) --------------------------------------------------------------

int run_role(int self, const std::string& transport, const std::string& partition, int fd,
             std::array<std::uint16_t, kProcesses> ports) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  std::mutex m;  // one receive thread in both transports; the lock is for safety, uncontended
  Net* net = nullptr;
  Reactor reactor(self);
  auto on = [&](Message in) {
    std::lock_guard lock(m);
    if (net) reactor.receive(in, [&](Message out) { net->send(out); });
  };
  std::unique_ptr<Net> owned;
  if (transport == "udp")
    owned = std::make_unique<UdpNet>(fd, ports, on);
  else
    owned = std::make_unique<DdsNet>(self, partition, on);
  {
    std::lock_guard lock(m);
    net = owned.get();
  }
  for (;;) pause();  // until the benchmark's SIGTERM
}

// --- the simulator's side: the benchmark ---------------------------------------------------------

/// Waits until `word` differs from `seen` or `timeout` passes (a futex: no polling, no spin).
void wait_changed(std::atomic<std::uint32_t>& word, std::uint32_t seen,
                  std::chrono::microseconds timeout) {
  timespec ts{static_cast<time_t>(timeout.count() / 1'000'000),
              static_cast<long>(timeout.count() % 1'000'000) * 1000};
  syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT_PRIVATE, seen, &ts,
          nullptr, 0);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
}

std::string g_self;  // this program's path, for the helpers

void BM_FoldedPattern(benchmark::State& state, const char* transport) {
  const bool udp = std::string(transport) == "udp";
  const std::string partition = jb::dds::own_partition("bench-pattern");
  // UDP: every process's socket made here, so that each knows the others' ports at start.
  std::array<int, kProcesses> fds{};
  std::array<std::uint16_t, kProcesses> ports{};
  if (udp) {
    for (int i = 0; i < kProcesses; ++i) {
      fds[static_cast<std::size_t>(i)] = socket(AF_INET, SOCK_DGRAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      socklen_t len = sizeof a;
      bind(fds[static_cast<std::size_t>(i)], reinterpret_cast<sockaddr*>(&a), sizeof a);
      getsockname(fds[static_cast<std::size_t>(i)], reinterpret_cast<sockaddr*>(&a), &len);
      ports[static_cast<std::size_t>(i)] = ntohs(a.sin_port);
    }
  }
  std::string port_list;
  for (auto p : ports) port_list += (port_list.empty() ? "" : ",") + std::to_string(p);
  std::vector<pid_t> helpers;
  for (int role = kJ1; role < kProcesses; ++role) {
    std::vector<std::string> args = {g_self,
                                     "--pattern-role=" + std::to_string(role),
                                     "--pattern-transport=" + std::string(transport),
                                     "--pattern-partition=" + partition,
                                     "--pattern-fd=" + std::to_string(fds[role]),
                                     "--pattern-ports=" + port_list};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, g_self.c_str(), nullptr, nullptr, argv.data(), environ) == 0)
      helpers.push_back(pid);
  }
  if (udp)
    for (int i = kJ1; i < kProcesses; ++i) close(fds[static_cast<std::size_t>(i)]);

  std::atomic<std::uint32_t> done{0};  // the low bits of the last cycle whose torques are all in
  SimReactor sim;
  std::mutex m;
  auto on = [&](Message in) {
    std::lock_guard lock(m);
    if (sim.receive(in)) {
      done.store(static_cast<std::uint32_t>(in.cycle), std::memory_order_release);
      syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&done), FUTEX_WAKE_PRIVATE, 1, nullptr,
              nullptr, 0);
    }
  };
  std::unique_ptr<Net> net;
  if (udp)
    net = std::make_unique<UdpNet>(fds[kSim], ports, on);
  else
    net = std::make_unique<DdsNet>(kSim, partition, on);

  std::uint64_t k = 0;
  int lost = 0;
  // One cycle: the state and CYCLE out, then wait for the four torques (100 ms: a lost datagram).
  auto cycle = [&]() {
    ++k;
    {
      std::lock_guard lock(m);
      sim.begin(k);
    }
    const auto before = done.load(std::memory_order_acquire);
    net->send({Kind::State, kSim, kJ1, k});
    net->send({Kind::Cycle, kSim, kJ4, k});
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
    while (done.load(std::memory_order_acquire) != static_cast<std::uint32_t>(k)) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= until) return false;
      wait_changed(done, before,
                   std::chrono::duration_cast<std::chrono::microseconds>(until - now));
    }
    return true;
  };
  // Warm-up: discovery, then 500 cycles in a row complete (at most 20 s).
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!net->ready() && std::chrono::steady_clock::now() < give_up)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  for (int in_a_row = 0; in_a_row < 500 && std::chrono::steady_clock::now() < give_up;)
    in_a_row = cycle() ? in_a_row + 1 : 0;

  std::vector<double> us;
  us.reserve(static_cast<std::size_t>(state.max_iterations));
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    const auto a = std::chrono::steady_clock::now();
    if (!cycle()) {
      ++lost;
      continue;
    }
    us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (pid_t pid : helpers) kill(pid, SIGTERM);
  for (pid_t pid : helpers) waitpid(pid, nullptr, 0);
  net.reset();
  if (us.empty()) {
    state.SkipWithError("no cycle completed (the helpers did not start or match)");
    return;
  }
  state.counters["cycle_median_us"] = percentile(us, 0.5);
  state.counters["cycle_p99_us"] = percentile(us, 0.99);
  state.counters["cycles_per_s"] = static_cast<double>(us.size()) / wall;
  state.counters["lost"] = lost;
}
BENCHMARK_CAPTURE(BM_FoldedPattern, fast_dds, "dds")
    ->Iterations(10000)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_FoldedPattern, raw_udp, "udp")
    ->Iterations(10000)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// --- the distributed SCARA itself, in the same run
// ------------------------------------------------

/// `jb demo scara --distributed` (its own six processes) for `seconds`, its summary's lockstep
/// figures as this benchmark's counters: the same three as the pattern's, to compare in one run.
void BM_DistributedScara(benchmark::State& state, bool paced) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("jb_bench_scara_" + std::to_string(getpid()));
  const double seconds = 10;
  nlohmann::json summary;
  for (auto _ : state) {
    const std::string command = std::string(JB_BINARY) +
                                " demo scara --distributed --no-plots --no-compare --duration " +
                                std::to_string(seconds) + (paced ? " --paced" : "") + " --out '" +
                                dir.string() + "' > /dev/null 2>&1";
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError(("failed: " + command).c_str());
      break;
    }
    std::ifstream in(dir / "summary.json");
    summary = nlohmann::json::parse(in, nullptr, false);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  if (summary.is_discarded() || !summary.contains("distributed")) {
    state.SkipWithError("no summary.json");
    return;
  }
  const auto& d = summary["distributed"];
  state.counters["cycle_median_us"] = d["cycle_us"]["median"].get<double>();
  state.counters["cycle_p99_us"] = d["cycle_us"]["p99"].get<double>();
  state.counters["cycles_per_s"] = d["cycles_per_s"].get<double>();
  state.counters["missed"] = d["missed_cycles"].get<double>();
  if (paced && summary["paced_start_late_us"].is_object()) {
    state.counters["start_late_p99_us"] = summary["paced_start_late_us"]["p99"].get<double>();
    state.counters["start_late_max_us"] = summary["paced_start_late_us"]["max"].get<double>();
    state.counters["started_over_1ms_late"] =
        summary["paced_start_late_us"]["over_1ms"].get<double>();
  }
}
BENCHMARK_CAPTURE(BM_DistributedScara, free_running, false)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_DistributedScara, paced, true)
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

std::string arg(int argc, char** argv, const std::string& key) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a.rfind(key + "=", 0) == 0) return a.substr(key.size() + 1);
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (const auto role = arg(argc, argv, "--pattern-role"); !role.empty()) {
    std::array<std::uint16_t, kProcesses> ports{};
    std::string list = arg(argc, argv, "--pattern-ports");
    for (std::size_t i = 0, pos = 0; i < ports.size(); ++i) {
      const auto comma = list.find(',', pos);
      ports[i] = static_cast<std::uint16_t>(std::stoi(list.substr(pos, comma - pos)));
      pos = comma + 1;
    }
    return run_role(std::stoi(role), arg(argc, argv, "--pattern-transport"),
                    arg(argc, argv, "--pattern-partition"),
                    std::stoi(arg(argc, argv, "--pattern-fd")), ports);
  }
  g_self = "/proc/self/exe";
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n > 0) g_self.assign(path, static_cast<std::size_t>(n));
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
