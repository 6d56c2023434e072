// Devices in different processes, without the processes: each device's System runs the whole
// network's shape and only its own blocks, linked through an in-memory transport (the DDS
// transport and real processes are tested in test_processes). What crosses must be what an
// in-process run computes, and a broken message must be refused and counted.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "jointblocks/runtime/remote_links.hpp"
#include "jointblocks/runtime/system.hpp"
#include "memory_transport.hpp"
#include "standard_options.hpp"

namespace jb::rt {
namespace {

namespace fs = std::filesystem;

template <class T>
T output(const System& s, const char* block, const char* port) {
  const Block* b = s.find(block);
  EXPECT_NE(b, nullptr) << block;
  return *static_cast<const T*>(b->data_output_storage(b->interface().find_data_output(port)));
}

/// `device` of `file`, its links on `t`, on a manual clock; `foreign` as --foreign-device.
Result<std::unique_ptr<System>> try_load_device(const fs::path& file, const char* device,
                                                Transport& t,
                                                std::vector<std::string> foreign = {}) {
  SystemOptions o = jb::test::standard_options();
  o.device = device;
  o.transport = &t;
  o.manual_clock = true;
  o.foreign_devices = std::move(foreign);
  return System::load(file, o);
}

std::unique_ptr<System> load_device(const fs::path& file, const char* device, Transport& t) {
  auto s = try_load_device(file, device, t);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return s ? std::move(*s) : nullptr;
}

/// Runs every system until none has anything left to do.
void run_all(const std::vector<System*>& systems) {
  for (int round = 0; round < 1000; ++round) {
    for (System* s : systems) s->run_until_idle();
  }
}

TEST(Distribution, TwoDevicesInTwoSystemsComputeWhatOneProcessComputes) {
  const fs::path file = fs::path(JB_TESTS_DIR) / "data" / "two_devices.sys";
  // The reference: both devices in one process.
  SystemOptions one = jb::test::standard_options();
  one.manual_clock = true;
  auto whole = System::load(file, one);
  ASSERT_TRUE(whole) << whole.error().message;
  (*whole)->start_manual();
  // The same file as two devices, two systems, one transport between them.
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto a = load_device(file, "PC1", ta);
  auto b = load_device(file, "PC2", tb);
  ASSERT_TRUE(a && b);
  EXPECT_TRUE(a->links()->all_connected());
  EXPECT_TRUE(b->links()->all_connected());
  a->start_manual();
  b->start_manual();
  run_all({a.get(), b.get()});
  for (const char* block : {"App.Src", "App.Hits"})
    EXPECT_EQ(output<std::uint16_t>(*a, block, "CV"), output<std::uint16_t>(**whole, block, "CV"))
        << block;
  EXPECT_EQ(output<std::uint16_t>(*b, "App.Far", "CV"),
            output<std::uint16_t>(**whole, "App.Far", "CV"));
  EXPECT_EQ(output<std::uint16_t>(*b, "App.Far", "CV"), 10);
  // Only Src's CUO crosses: ten messages, all applied.
  EXPECT_EQ(a->links()->counters().sent.load(), 10u);
  EXPECT_EQ(b->links()->counters().received.load(), 10u);
  EXPECT_EQ(b->links()->counters().rejected(), 0u);
}

/// Two devices: A converts 1.5 (LREAL2LREAL) at start and sends it, with its event, to B's
/// converter.
fs::path lreal_system() {
  const fs::path file =
      fs::temp_directory_path() / ("jb_distribution_lreal_" + std::to_string(::getpid()) + ".sys");
  std::ofstream(file)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"Src\" Type=\"LREAL2LREAL\"><Parameter Name=\"IN\" Value=\"1.5\"/></FB>"
         "<FB Name=\"Dst\" Type=\"LREAL2LREAL\"/>"
         "<EventConnections><Connection Source=\"Src.CNF\" Destination=\"Dst.REQ\"/>"
         "</EventConnections><DataConnections><Connection Source=\"Src.OUT\" "
         "Destination=\"Dst.IN\"/></DataConnections></SubAppNetwork></Application>"
         "<Device Name=\"A\"><Resource Name=\"R\" Type=\"EMB_RES\"><FBNetwork><EventConnections>"
         "<Connection Source=\"START.COLD\" Destination=\"Src.REQ\"/></EventConnections>"
         "</FBNetwork></Resource></Device><Device Name=\"B\"><Resource Name=\"R\" "
         "Type=\"EMB_RES\"/></Device><Mapping From=\"App.Src\" To=\"A.R.Src\"/>"
         "<Mapping From=\"App.Dst\" To=\"B.R.Dst\"/></System>";
  return file;
}

TEST(Distribution, ValuesTravelWithTheirEvent) {
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto a = load_device(lreal_system(), "A", ta);
  auto b = load_device(lreal_system(), "B", tb);
  ASSERT_TRUE(a && b);
  a->start_manual();
  b->start_manual();
  run_all({a.get(), b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.5);
  EXPECT_EQ(b->links()->counters().received.load(), 1u);
  const auto describe = a->links()->describe();
  ASSERT_EQ(describe.size(), 1u);
  EXPECT_EQ(describe[0], "App.Src.CNF -> B (event; OUT)");
}

TEST(Distribution, ADeviceThatTalksByAddressHasEveryDeviceButForeignOnesAsPeers) {
  // A's PUBLISH names a port, not a device: A cannot tell whom it reaches, so B and C are its
  // peers; C named a foreign device (a FORTE, without presence) is not. B's bare ID stays on
  // the bus: no peer of its own.
  const fs::path file =
      fs::temp_directory_path() / ("jb_distribution_fbdk_" + std::to_string(::getpid()) + ".sys");
  std::ofstream(file)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"P\" Type=\"PUBLISH_1\"><Parameter Name=\"ID\" "
         "Value=\"fbdk[].ip[127.0.0.1:61603]\"/></FB>"
         "<FB Name=\"Q\" Type=\"PUBLISH_1\"><Parameter Name=\"ID\" Value=\"bare\"/></FB>"
         "<FB Name=\"R\" Type=\"E_SR\"/></SubAppNetwork></Application>"
         "<Device Name=\"A\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
         "<Device Name=\"B\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
         "<Device Name=\"C\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
         "<Mapping From=\"App.P\" To=\"A.R.P\"/><Mapping From=\"App.Q\" To=\"B.R.Q\"/>"
         "<Mapping From=\"App.R\" To=\"C.R.R\"/></System>";
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto a = load_device(file, "A", ta);
  auto b = load_device(file, "B", tb);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->links()->peers(), (std::vector<std::string>{"B", "C"}));
  EXPECT_TRUE(b->links()->peers().empty());
  auto with_forte = try_load_device(file, "A", ta, {"C"});
  ASSERT_TRUE(with_forte) << with_forte.error().message;
  EXPECT_EQ((*with_forte)->links()->peers(), (std::vector<std::string>{"B"}));
  auto unknown = try_load_device(file, "A", ta, {"D"});
  ASSERT_FALSE(unknown);
  EXPECT_NE(unknown.error().message.find("'D' is no device"), std::string::npos);
  fs::remove(file);
}

TEST(Distribution, ABrokenMessageIsRefusedAndCounted) {
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto a = load_device(lreal_system(), "A", ta);
  auto b = load_device(lreal_system(), "B", tb);
  ASSERT_TRUE(a && b);
  a->start_manual();
  b->start_manual();
  run_all({a.get(), b.get()});
  ASSERT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.5);
  const LinkCounters& c = b->links()->counters();
  auto message = [](std::uint32_t link, double value) {
    std::vector<std::byte> m(12);
    std::memcpy(m.data(), &link, 4);
    std::memcpy(m.data() + 4, &value, 8);
    return m;
  };
  // A NaN: refused before any block sees it.
  net.inject("A", "B", message(0, std::numeric_limits<double>::quiet_NaN()), 0);
  run_all({b.get()});
  EXPECT_EQ(c.not_a_number.load(), 1u);
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.5);
  // An old sequence number (a duplicate): refused.
  net.inject("A", "B", message(0, 2.5), 0, /*sequence=*/1);
  run_all({b.get()});
  EXPECT_EQ(c.stale.load(), 1u);
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.5);
  // No such link; too short: refused.
  net.inject("A", "B", message(7, 2.5), 0);
  net.inject("A", "B", std::vector<std::byte>(6), 0);
  run_all({b.get()});
  EXPECT_EQ(c.malformed.load(), 2u);
  // A good one after all that is used.
  net.inject("A", "B", message(0, 2.5), 0);
  run_all({b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 2.5);
  EXPECT_EQ(c.received.load(), 2u);
}

TEST(Distribution, MessagesOfAnOldOrASkippedCycleAreRefused) {
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto a = load_device(lreal_system(), "A", ta);
  auto b = load_device(lreal_system(), "B", tb);
  ASSERT_TRUE(a && b);
  b->start_manual();
  auto message = [](double value) {
    std::vector<std::byte> m(12);
    const std::uint32_t link = 0;
    std::memcpy(m.data(), &link, 4);
    std::memcpy(m.data() + 4, &value, 8);
    return m;
  };
  net.inject("A", "B", message(1.0), 5);  // cycle 5: B follows
  run_all({b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.0);
  net.inject("A", "B", message(2.0), 4);  // an old cycle
  net.inject("A", "B", message(3.0), 7);  // cycle 6 was skipped
  run_all({b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.0);
  EXPECT_EQ(b->links()->counters().old_cycle.load(), 1u);
  EXPECT_EQ(b->links()->counters().skipped_cycle.load(), 1u);
  net.inject("A", "B", message(4.0), 6);  // the next cycle
  run_all({b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 4.0);
}

/// Two devices: on A, START.COLD runs Src, whose CNF runs Src2 (in the same burst); each one's
/// CNF goes, with its OUT, to a converter on B.
fs::path two_links_system() {
  const fs::path file = fs::temp_directory_path() /
                        ("jb_distribution_two_links_" + std::to_string(::getpid()) + ".sys");
  std::ofstream(file)
      << "<System Name=\"S\"><Application Name=\"App\"><SubAppNetwork>"
         "<FB Name=\"Src\" Type=\"LREAL2LREAL\"><Parameter Name=\"IN\" Value=\"1.5\"/></FB>"
         "<FB Name=\"Src2\" Type=\"LREAL2LREAL\"><Parameter Name=\"IN\" Value=\"2.5\"/></FB>"
         "<FB Name=\"Dst\" Type=\"LREAL2LREAL\"/><FB Name=\"Dst2\" Type=\"LREAL2LREAL\"/>"
         "<EventConnections><Connection Source=\"Src.CNF\" Destination=\"Src2.REQ\"/>"
         "<Connection Source=\"Src.CNF\" Destination=\"Dst.REQ\"/>"
         "<Connection Source=\"Src2.CNF\" Destination=\"Dst2.REQ\"/></EventConnections>"
         "<DataConnections><Connection Source=\"Src.OUT\" Destination=\"Dst.IN\"/>"
         "<Connection Source=\"Src2.OUT\" Destination=\"Dst2.IN\"/></DataConnections>"
         "</SubAppNetwork></Application>"
         "<Device Name=\"A\"><Resource Name=\"R\" Type=\"EMB_RES\"><FBNetwork><EventConnections>"
         "<Connection Source=\"START.COLD\" Destination=\"Src.REQ\"/></EventConnections>"
         "</FBNetwork></Resource></Device><Device Name=\"B\"><Resource Name=\"R\" "
         "Type=\"EMB_RES\"/></Device><Mapping From=\"App.Src\" To=\"A.R.Src\"/>"
         "<Mapping From=\"App.Src2\" To=\"A.R.Src2\"/><Mapping From=\"App.Dst\" "
         "To=\"B.R.Dst\"/><Mapping From=\"App.Dst2\" To=\"B.R.Dst2\"/></System>";
  return file;
}

TEST(Distribution, WhatOneBurstSendsADeviceTravelsAsOneMessage) {
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto a = load_device(two_links_system(), "A", ta);
  auto b = load_device(two_links_system(), "B", tb);
  ASSERT_TRUE(a && b);
  a->start_manual();
  b->start_manual();
  run_all({a.get(), b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 1.5);
  EXPECT_EQ(output<double>(*b, "App.Dst2", "OUT"), 2.5);
  // Two links' messages in one transport message, both applied.
  EXPECT_EQ(a->links()->counters().link_messages.load(), 2u);
  EXPECT_EQ(a->links()->counters().sent.load(), 1u);
  EXPECT_EQ(b->links()->counters().received.load(), 2u);
  EXPECT_EQ(b->links()->counters().rejected(), 0u);
}

TEST(Distribution, ANaNInOneLinksMessageLeavesTheNextOneOfTheSameMessageUsable) {
  test::MemoryNetwork net;
  test::MemoryTransport ta(net), tb(net);
  auto b = load_device(two_links_system(), "B", tb);
  ASSERT_TRUE(b);
  b->start_manual();
  auto part = [](std::vector<std::byte>& m, std::uint32_t link, double value) {
    const std::size_t at = m.size();
    m.resize(at + 12);
    std::memcpy(m.data() + at, &link, 4);
    std::memcpy(m.data() + at + 4, &value, 8);
  };
  // Links are numbered by source path: App.Src is 0, App.Src2 is 1.
  std::vector<std::byte> m;
  part(m, 0, std::numeric_limits<double>::quiet_NaN());
  part(m, 1, 4.5);
  net.inject("A", "B", m, 0);
  run_all({b.get()});
  const LinkCounters& c = b->links()->counters();
  EXPECT_EQ(c.not_a_number.load(), 1u);
  EXPECT_EQ(c.received.load(), 1u);
  EXPECT_EQ(output<double>(*b, "App.Dst2", "OUT"), 4.5);
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 0.0);  // never written
  // A message cut inside its second part: the first is used, the rest refused.
  std::vector<std::byte> cut;
  part(cut, 1, 5.5);
  part(cut, 0, 6.5);
  cut.resize(cut.size() - 3);
  net.inject("A", "B", cut, 0);
  run_all({b.get()});
  EXPECT_EQ(output<double>(*b, "App.Dst2", "OUT"), 5.5);
  EXPECT_EQ(output<double>(*b, "App.Dst", "OUT"), 0.0);
  EXPECT_EQ(c.malformed.load(), 1u);
}

}  // namespace
}  // namespace jb::rt
