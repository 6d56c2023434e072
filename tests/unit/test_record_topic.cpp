// Keyed record topics (real Fast DDS, loopback, two participants of one process): a reader that
// joins late receives the last record of every key and only the last; it sees a key withdrawn,
// and every key of a participant that goes, within the lease.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <thread>

#include "jointblocks/dds/participant.hpp"

namespace jb::dds {
namespace {

using namespace std::chrono_literals;

bool within(std::chrono::milliseconds limit, const std::function<bool()>& done) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return done();
}

std::span<const std::byte> bytes(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

/// What a reader was told, per key: the last text, or "(gone)"; and how many records arrived.
struct Seen {
  std::mutex mutex;
  std::map<std::string, std::string> last;
  int records = 0;
  RecordHandler handler() {
    return [this](const RecordView& r) {
      std::lock_guard lock(mutex);
      ++records;
      last[std::string(r.key)] =
          r.alive ? std::string(reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size())
                  : "(gone)";
    };
  }
  std::string of(const std::string& key) {
    std::lock_guard lock(mutex);
    auto it = last.find(key);
    return it == last.end() ? "" : it->second;
  }
  int count() {
    std::lock_guard lock(mutex);
    return records;
  }
};

TEST(RecordTopic, ALateReaderGetsTheLastRecordOfEachKeyAndSeesKeysGo) {
  DdsOptions o;
  o.partition = "jb-test-records-" + std::to_string(::getpid());
  auto writing = Participant::create(o);
  ASSERT_TRUE(writing) << writing.error().message;
  const auto lease = 500ms;
  auto w = (*writing)->record_writer("jb/test/records", 256, lease);
  ASSERT_TRUE(w) << w.error().message;
  // Written before any reader exists: three of "a" (only the last is kept), one of "b".
  ASSERT_TRUE((*w)->publish("a", bytes("a1")));
  ASSERT_TRUE((*w)->publish("a", bytes("a2")));
  ASSERT_TRUE((*w)->publish("a", bytes("a3")));
  ASSERT_TRUE((*w)->publish("b", bytes("b1")));
  EXPECT_FALSE((*w)->publish(std::string(kMaxRecordKey + 1, 'k'), bytes("x")));
  EXPECT_FALSE((*w)->publish("c", bytes(std::string(257, 'x'))));

  auto reading = Participant::create(o);
  ASSERT_TRUE(reading) << reading.error().message;
  Seen seen;
  auto r = (*reading)->record_reader("jb/test/records", 256, lease, seen.handler());
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_TRUE(within(10s, [&] { return seen.of("a") == "a3" && seen.of("b") == "b1"; }))
      << seen.of("a") << " " << seen.of("b");
  EXPECT_EQ(seen.count(), 2);  // keep-last 1 per key: a1 and a2 never reach a late reader
  // An update, then a withdrawal.
  ASSERT_TRUE((*w)->publish("b", bytes("b2")));
  ASSERT_TRUE(within(5s, [&] { return seen.of("b") == "b2"; }));
  ASSERT_TRUE((*w)->withdraw("a"));
  ASSERT_TRUE(within(5s, [&] { return seen.of("a") == "(gone)"; }));
  // A third participant joining now gets "b" and not the withdrawn "a".
  auto late = Participant::create(o);
  ASSERT_TRUE(late);
  Seen late_seen;
  ASSERT_TRUE((*late)->record_reader("jb/test/records", 256, lease, late_seen.handler()));
  ASSERT_TRUE(within(10s, [&] { return late_seen.of("b") == "b2"; }));
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(late_seen.of("a"), "");
  // The writing participant goes: its keys go, for both readers.
  writing->reset();
  EXPECT_TRUE(within(5s, [&] { return seen.of("b") == "(gone)"; })) << seen.of("b");
  EXPECT_TRUE(within(5s, [&] { return late_seen.of("b") == "(gone)"; })) << late_seen.of("b");
  late->reset();
  reading->reset();
}

/// The writer process of AKeyOfAKilledProcessGoesWithinItsLease (this program again): it
/// publishes one key and waits to be killed.
void be_the_writer_process(const char* partition) {
  DdsOptions o;
  o.partition = partition;
  o.participant_lease = 300ms;  // as the robot participants have theirs (robot_participant)
  auto p = Participant::create(o);
  if (!p) std::exit(3);
  auto w = (*p)->record_writer("jb/test/lease", 64, 300ms);
  if (!w || !(*w)->publish("killed", bytes("here"))) std::exit(3);
  std::this_thread::sleep_for(60s);
  std::exit(4);  // never killed: the test failed
}

TEST(RecordTopic, AKeyOfAKilledProcessGoesWithinItsLease) {
  if (const char* child = std::getenv("JB_RECORD_CHILD")) be_the_writer_process(child);
  const std::string partition = "jb-test-records-lease-" + std::to_string(::getpid());
  // The writer's lease alone is not enough: Fast DDS 2.9 keeps it renewed while any process of
  // the domain has an AUTOMATIC writer alive (eProsima's issue 4373; a test running beside this
  // one has), so the participants' lease is the topic's, as robot_participant makes it.
  DdsOptions o;
  o.partition = partition;
  o.participant_lease = 300ms;
  auto p = Participant::create(o);
  ASSERT_TRUE(p);
  Seen seen;
  ASSERT_TRUE((*p)->record_reader("jb/test/lease", 64, 300ms, seen.handler()));
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string filter = "--gtest_filter=RecordTopic.AKeyOfAKilledProcessGoesWithinItsLease";
  const std::string env = "JB_RECORD_CHILD=" + partition;
  // Its temporary folder is made inside this test's (it cannot remove its own when killed).
  const std::string tmp = "TMPDIR=" + std::filesystem::temp_directory_path().string();
  char* argv[] = {const_cast<char*>(self.c_str()), const_cast<char*>(filter.c_str()), nullptr};
  char* envp[] = {const_cast<char*>(env.c_str()), const_cast<char*>(tmp.c_str()), nullptr};
  pid_t child = 0;
  ASSERT_EQ(posix_spawn(&child, self.c_str(), nullptr, nullptr, argv, envp), 0);
  const bool heard = within(15s, [&] { return seen.of("killed") == "here"; });
  // SIGKILL: the process says nothing; only its lapsed lease (300 ms) tells the reader.
  const auto killed_at = std::chrono::steady_clock::now();
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(heard);
  ASSERT_TRUE(within(5s, [&] { return seen.of("killed") == "(gone)"; }));
  const auto after = std::chrono::steady_clock::now() - killed_at;
  // Within the lease and one announcement period of slack, not the default participant's 2 s.
  EXPECT_LT(after, 1500ms) << std::chrono::duration_cast<std::chrono::milliseconds>(after).count();
  p->reset();
}

}  // namespace
}  // namespace jb::dds
