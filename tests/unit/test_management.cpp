// The management requests of IEC 61499-1 as a managed device (`jb serve`) answers them: what the
// 4diac IDE sends during a deploy and a monitoring session, with the responses and Reasons FORTE
// gives (its DEV_MGR's layout and EMGMResponse texts; docs/ide.md). Expected texts are written
// from FORTE's source, never from this runtime's output.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/management/managed_device.hpp"
#include "jointblocks/runtime/management_request.hpp"
#include "jointblocks/runtime/test_report.hpp"

namespace jb::management {
namespace {

ManagedDeviceOptions options() {
  ManagedDeviceOptions o;
  o.name = "dev";
  o.registry = &blocks::standard_registry();
  return o;
}

std::string create_fb(int id, const std::string& name, const std::string& type) {
  return "<Request ID=\"" + std::to_string(id) + "\" Action=\"CREATE\"><FB Name=\"" + name +
         "\" Type=\"" + type + "\" /></Request>";
}
std::string connection(int id, const char* action, const std::string& src, const std::string& dst,
                       const std::string& extra = "") {
  return "<Request ID=\"" + std::to_string(id) + "\" Action=\"" + action +
         "\"><Connection Source=\"" + src + "\" Destination=\"" + dst + "\"" + extra +
         " /></Request>";
}
std::string ok(int id) {
  return "<Response ID=\"" + std::to_string(id) + "\" />";
}
std::string refused(int id, const char* reason) {
  return "<Response ID=\"" + std::to_string(id) + "\" Reason=\"" + reason + "\" />";
}

bool wait_for(const std::function<bool()>& done) {
  for (int i = 0; i < 500 && !done(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return done();
}

TEST(ManagedDevice, ADeployAsTheIdeSendsItRunsAndPassesItsCondition) {
  // FORTE's hard_pass_example, request by request (systemtests/hard_pass_example.fboot).
  ManagedDevice d(options());
  EXPECT_EQ(d.execute("", create_fb(1, "R", "EMB_RES")), ok(1));
  EXPECT_EQ(d.execute("R", create_fb(2, "END", "STEST_END")), ok(2));
  EXPECT_EQ(d.execute("R", create_fb(3, "COND", "TEST_CONDITION")), ok(3));
  EXPECT_EQ(d.execute("R", create_fb(4, "B", "BOOL2BOOL")), ok(4));
  EXPECT_EQ(d.execute("R", connection(5, "WRITE", "true", "B.IN")), ok(5));
  EXPECT_EQ(d.execute("R", connection(6, "CREATE", "COND.CNF", "END.REQ")), ok(6));
  EXPECT_EQ(d.execute("R", connection(7, "CREATE", "B.CNF", "COND.REQ")), ok(7));
  EXPECT_EQ(d.execute("R", connection(8, "CREATE", "START.COLD", "B.REQ")), ok(8));
  EXPECT_EQ(d.execute("R", connection(9, "CREATE", "B.OUT", "COND.check")), ok(9));
  EXPECT_EQ(d.execute("R", "<Request ID=\"10\" Action=\"START\"/>"), ok(10));
  rt::TestReport& tests = d.services().test_report();
  ASSERT_TRUE(wait_for([&] { return tests.end_requested.load(); }));
  EXPECT_EQ(tests.passed.load(), 1);
  EXPECT_EQ(tests.failed.load(), 0);
  // Running: a second START, a change and a DELETE are refused; KILL, then DELETE is taken.
  EXPECT_EQ(d.execute("R", "<Request ID=\"11\" Action=\"START\"/>"), refused(11, "INVALID_STATE"));
  EXPECT_EQ(d.execute("R", create_fb(12, "X", "E_SR")), refused(12, "INVALID_STATE"));
  EXPECT_EQ(
      d.execute("", "<Request ID=\"13\" Action=\"DELETE\"><FB Name=\"R\" Type=\"\"/></Request>"),
      refused(13, "INVALID_STATE"));
  EXPECT_EQ(
      d.execute("", "<Request ID=\"14\" Action=\"KILL\"><FB Name=\"R\" Type=\"\"/></Request>"),
      ok(14));
  EXPECT_EQ(
      d.execute("", "<Request ID=\"15\" Action=\"DELETE\"><FB Name=\"R\" Type=\"\"/></Request>"),
      ok(15));
  EXPECT_EQ(
      d.execute("", "<Request ID=\"16\" Action=\"QUERY\"><FB Name=\"*\" Type=\"*\"/></Request>"),
      ok(16));
}

TEST(ManagedDevice, EveryRefusalHasFortesReason) {
  ManagedDevice d(options());
  EXPECT_EQ(d.execute("", create_fb(1, "R", "EMB_RES")), ok(1));
  EXPECT_EQ(d.execute("", create_fb(2, "R", "EMB_RES")), refused(2, "INVALID_STATE"));
  EXPECT_EQ(d.execute("", create_fb(3, "Q", "NO_SUCH_RES")), refused(3, "UNSUPPORTED_TYPE"));
  EXPECT_EQ(d.execute("R", create_fb(4, "A", "NO_SUCH_TYPE")), refused(4, "UNSUPPORTED_TYPE"));
  EXPECT_EQ(d.execute("R", create_fb(5, "A", "E_CTU")), ok(5));
  EXPECT_EQ(d.execute("R", create_fb(6, "A", "E_CTU")), refused(6, "INVALID_STATE"));
  EXPECT_EQ(d.execute("Nowhere", create_fb(7, "B", "E_CTU")), refused(7, "INVALID_DST"));
  EXPECT_EQ(d.execute("R", connection(8, "CREATE", "A.CUO", "A.NOPE")),
            refused(8, "NO_SUCH_OBJECT"));
  EXPECT_EQ(d.execute("R", connection(9, "CREATE", "Z.CUO", "A.CU")), refused(9, "NO_SUCH_OBJECT"));
  EXPECT_EQ(d.execute("R", connection(10, "CREATE", "START.COLD", "A.CU")), ok(10));
  EXPECT_EQ(d.execute("R", connection(11, "CREATE", "START.COLD", "A.CU")),
            refused(11, "INVALID_STATE"));
  EXPECT_EQ(d.execute("R", connection(12, "WRITE", "seven", "A.PV")), refused(12, "BAD_PARAMS"));
  EXPECT_EQ(d.execute("R", connection(13, "WRITE", "70000", "A.PV")),
            refused(13, "BAD_PARAMS"));  // UINT
  EXPECT_EQ(d.execute("R", connection(14, "WRITE", "7", "A.NOPE")), refused(14, "NO_SUCH_OBJECT"));
  EXPECT_EQ(d.execute("R", connection(15, "WRITE", "7", "A.PV")), ok(15));
  EXPECT_EQ(d.execute("R", "<Request ID=\"16\" Action=\"FLY\"/>"), refused(16, "UNSUPPORTED_CMD"));
  EXPECT_EQ(d.execute("R", "not xml at all"), "<Response ID=\"\" Reason=\"UNSUPPORTED_CMD\" />");
  EXPECT_EQ(d.execute("R", "<Request ID=\"17\" Action=\"CREATE\"><Bogus/></Request>"),
            refused(17, "INVALID_OBJECT"));
  EXPECT_EQ(d.execute("R", "<Request ID=\"18\" Action=\"STOP\"/>"), refused(18, "INVALID_STATE"));
  // The ID is an opaque string, echoed (the IDE 3 writes START's with a thousands separator).
  EXPECT_EQ(d.execute("R", "<Request ID=\"1,000\" Action=\"START\"/>"),
            "<Response ID=\"1,000\" />");
}

TEST(ManagedDevice, QueriesAnswerAsFortesDevMgrLaysThemOut) {
  ManagedDevice d(options());
  const std::string query =
      "<Request ID=\"1\" Action=\"QUERY\"><FB Name=\"*\" Type=\"*\"/></Request>";
  EXPECT_EQ(d.execute("", query), ok(1));  // no resource: a short response
  d.execute("", create_fb(2, "R1", "EMB_RES"));
  d.execute("", create_fb(3, "R2", "EMB_RES"));
  EXPECT_EQ(d.execute("", query),
            "<Response ID=\"1\">\n  <FBList>\n    <FB name=\"R1\" type=\"EMB_RES\"/>\n<FB "
            "name=\"R2\" type=\"EMB_RES\"/>\n  </FBList>\n</Response>");
  d.execute("R1", create_fb(4, "C", "E_CTU"));
  d.execute("R1", connection(5, "CREATE", "START.COLD", "C.CU"));
  EXPECT_EQ(d.execute("R1", query),
            "<Response ID=\"1\">\n  <FBList>\n    <FB name=\"START\" type=\"E_RESTART\"/>\n<FB "
            "name=\"C\" type=\"E_CTU\"/>\n  </FBList>\n</Response>");
  EXPECT_EQ(d.execute("R1",
                      "<Request ID=\"6\" Action=\"QUERY\"><Connection Source=\"*\" "
                      "Destination=\"*\"/></Request>"),
            "<Response ID=\"6\">\n  <EndpointList>\n    <Connection Source=\"START.COLD\" "
            "Destination=\"C.CU\"/>\n  </EndpointList>\n</Response>");
  // The FB types: every C++ type of the registry, comma separated in a NameList.
  const std::string types =
      d.execute("", "<Request ID=\"7\" Action=\"QUERY\"><FBType Name=\"*\" /></Request>");
  ASSERT_EQ(types.rfind("<Response ID=\"7\">\n  <NameList>\n    ", 0), 0u) << types;
  std::size_t listed = 0;
  for (const rt::BlockTypeInfo* t : blocks::standard_registry().types()) {
    EXPECT_NE(types.find(t->name), std::string::npos) << t->name;
    ++listed;
  }
  EXPECT_GT(listed, 100u);
  // One type's interface: an FBType the IDE can save as a type file.
  const std::string ctu =
      d.execute("", "<Request ID=\"8\" Action=\"QUERY\"><FBType Name=\"E_CTU\" /></Request>");
  EXPECT_NE(ctu.find("<FBType Name=\"E_CTU\""), std::string::npos) << ctu;
  EXPECT_NE(ctu.find("<VarDeclaration Name=\"PV\" Type=\"UINT\""), std::string::npos) << ctu;
  EXPECT_EQ(d.execute("", "<Request ID=\"9\" Action=\"QUERY\"><FBType Name=\"NOPE\" /></Request>"),
            refused(9, "UNSUPPORTED_TYPE"));
}

TEST(ManagedDevice, WatchesShowValuesAndTriggersRunEvents) {
  // An E_CTU counted up by events the IDE triggers ("$e"), watched as the IDE watches.
  ManagedDevice d(options());
  d.execute("", create_fb(1, "R", "EMB_RES"));
  ASSERT_EQ(d.execute("R", create_fb(2, "C", "E_CTU")), ok(2));
  ASSERT_EQ(d.execute("R", create_fb(30, "U", "UINT2UINT")), ok(30));
  ASSERT_EQ(d.execute("R", connection(31, "WRITE", "2", "U.IN")), ok(31));
  ASSERT_EQ(d.execute("R", connection(32, "CREATE", "START.COLD", "U.REQ")), ok(32));
  ASSERT_EQ(d.execute("R", connection(3, "CREATE", "U.OUT", "C.PV")), ok(3));
  // V copies CV at every CUO: what a connection of CV samples.
  ASSERT_EQ(d.execute("R", create_fb(36, "V", "UINT2UINT")), ok(36));
  ASSERT_EQ(d.execute("R", connection(37, "CREATE", "C.CUO", "V.REQ")), ok(37));
  ASSERT_EQ(d.execute("R", connection(38, "CREATE", "C.CV", "V.IN")), ok(38));
  const std::string watch_cv =
      "<Request ID=\"4\" Action=\"CREATE\"><Watch Source=\"C.CV\" Destination=\"*\" /></Request>";
  EXPECT_EQ(d.execute("R", watch_cv), ok(4));
  EXPECT_EQ(d.execute("R", watch_cv), ok(4));  // a second one is no change
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"5\" Action=\"CREATE\"><Watch Source=\"C.Q\" Destination=\"*\" "
                      "/></Request>"),
            ok(5));
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"6\" Action=\"CREATE\"><Watch Source=\"C.NOPE\" "
                      "Destination=\"*\" /></Request>"),
            refused(6, "NO_SUCH_OBJECT"));
  ASSERT_EQ(d.execute("R", "<Request ID=\"7\" Action=\"START\"/>"), ok(7));
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(d.execute("R", connection(8, "WRITE", "$e", "C.CU")), ok(8));
  const std::string read = "<Request ID=\"9\" Action=\"READ\"><Watches/></Request>";
  const std::string expected =
      "<Response ID=\"9\">\n  <Watches>\n    <Resource name=\"R\"><FB name=\"C\"><Port "
      "name=\"CV\"><Data value=\"3\" forced=\"false\"/></Port><Port name=\"Q\"><Data "
      "value=\"TRUE\" forced=\"false\"/></Port></FB></Resource>\n  </Watches>\n</Response>";
  EXPECT_TRUE(wait_for([&] { return d.execute("", read) == expected; })) << d.execute("", read);
  // A value written while it runs, and read back.
  EXPECT_EQ(d.execute("R", connection(10, "WRITE", "5", "C.PV")), ok(10));
  EXPECT_EQ(
      d.execute("R",
                "<Request ID=\"11\" Action=\"READ\"><Connection Source=\"C.PV\" Destination=\"*\" "
                "/></Request>"),
      "<Response ID=\"11\">\n  <Connection Source=\"C.PV\" Destination=\"5\" />\n</Response>");
  // An event input's count, as FORTE shows it (with the device's time in ms).
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"20\" Action=\"CREATE\"><Watch Source=\"C.CU\" "
                      "Destination=\"*\" /></Request>"),
            ok(20));
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"21\" Action=\"CREATE\"><Watch Source=\"C.CUO\" "
                      "Destination=\"*\" /></Request>"),
            ok(21));  // an output's count: E_CTU emits CUO at every CU
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(d.execute("R", connection(22, "WRITE", "$e", "C.CU")), ok(22));
  EXPECT_TRUE(wait_for([&] {
    const std::string w = d.execute("", read);
    return w.find("<Port name=\"CU\"><Data value=\"2\" time=\"") != std::string::npos &&
           w.find("<Port name=\"CUO\"><Data value=\"2\" time=\"") != std::string::npos;
  })) << d.execute("", read);
  // Its watch deleted, READ shows it no more (test_no_allocation_io checks the wiring).
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"29\" Action=\"DELETE\"><Watch Source=\"C.CUO\" "
                      "Destination=\"*\" /></Request>"),
            ok(29));
  EXPECT_EQ(d.execute("", read).find("name=\"CUO\""), std::string::npos) << d.execute("", read);
  // PV is fed by U (2, sampled at every CU): forced to 10, CU makes CV 6 and Q FALSE; released,
  // the next CU samples 2 again (Q TRUE).
  EXPECT_EQ(d.execute("R", connection(23, "WRITE", "10", "C.PV", " force=\"true\"")), ok(23));
  EXPECT_EQ(d.execute("R", connection(24, "WRITE", "$e", "C.CU")), ok(24));
  EXPECT_TRUE(wait_for([&] {
    const std::string w = d.execute("", read);
    return w.find("<Port name=\"CV\"><Data value=\"6\" forced=\"false\"/>") != std::string::npos &&
           w.find("<Port name=\"Q\"><Data value=\"FALSE\"") != std::string::npos;
  })) << d.execute("", read);
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"25\" Action=\"CREATE\"><Watch Source=\"C.PV\" "
                      "Destination=\"*\" /></Request>"),
            ok(25));
  EXPECT_NE(d.execute("", read).find("<Port name=\"PV\"><Data value=\"10\" forced=\"true\"/>"),
            std::string::npos)
      << d.execute("", read);
  EXPECT_EQ(d.execute("R", connection(26, "WRITE", "*", "C.PV", " force=\"false\"")), ok(26));
  EXPECT_EQ(d.execute("R", connection(27, "WRITE", "$e", "C.CU")), ok(27));
  EXPECT_TRUE(wait_for([&] {
    const std::string w = d.execute("", read);
    return w.find("<Port name=\"PV\"><Data value=\"2\" forced=\"false\"/>") != std::string::npos &&
           w.find("<Port name=\"Q\"><Data value=\"TRUE\"") != std::string::npos;
  })) << d.execute("", read);
  // An output forced: CV shows 1 and stays 1 through a CU; released, the next CU counts on from
  // it (E_CTU's count is its output, as in FORTE, where a forced output is the block's too).
  EXPECT_EQ(d.execute("R", connection(28, "WRITE", "1", "C.CV", " force=\"true\"")), ok(28));
  EXPECT_NE(d.execute("", read).find("<Port name=\"CV\"><Data value=\"1\" forced=\"true\"/>"),
            std::string::npos)
      << d.execute("", read);
  EXPECT_EQ(d.execute("R", connection(33, "WRITE", "$e", "C.CU")), ok(33));
  EXPECT_TRUE(wait_for([&] {
    return d.execute("", read).find("<Port name=\"CU\"><Data value=\"5\" time=\"") !=
           std::string::npos;
  })) << d.execute("", read);
  EXPECT_NE(d.execute("", read).find("<Port name=\"CV\"><Data value=\"1\" forced=\"true\"/>"),
            std::string::npos)
      << d.execute("", read);
  // And what CV's connection carried is the forced value, not the block's 8.
  EXPECT_EQ(
      d.execute("R",
                "<Request ID=\"39\" Action=\"READ\"><Connection Source=\"V.OUT\" Destination=\"*\" "
                "/></Request>"),
      "<Response ID=\"39\">\n  <Connection Source=\"V.OUT\" Destination=\"1\" />\n</Response>");
  EXPECT_EQ(d.execute("R", connection(34, "WRITE", "*", "C.CV", " force=\"false\"")), ok(34));
  EXPECT_EQ(d.execute("R", connection(35, "WRITE", "$e", "C.CU")), ok(35));
  EXPECT_TRUE(wait_for([&] {
    return d.execute("", read).find("<Port name=\"CU\"><Data value=\"6\" time=\"") !=
           std::string::npos;
  })) << d.execute("", read);
  const std::string after = d.execute("", read);
  EXPECT_NE(after.find("<Port name=\"CV\"><Data value=\"2\" forced=\"false\"/>"), std::string::npos)
      << after;
  EXPECT_EQ(after.find("forced=\"true\""), std::string::npos) << after;
  // DELETE of a watch; RESET clears the rest: nothing left to show.
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"12\" Action=\"DELETE\"><Watch Source=\"C.Q\" "
                      "Destination=\"*\" /></Request>"),
            ok(12));
  EXPECT_EQ(d.execute("R",
                      "<Request ID=\"13\" Action=\"DELETE\"><Watch Source=\"C.Q\" "
                      "Destination=\"*\" /></Request>"),
            refused(13, "NO_SUCH_OBJECT"));
  EXPECT_EQ(d.execute("R", "<Request ID=\"14\" Action=\"KILL\"/>"), ok(14));
  EXPECT_EQ(d.execute("R", "<Request ID=\"15\" Action=\"RESET\"/>"), ok(15));
  EXPECT_EQ(d.execute("", "<Request ID=\"16\" Action=\"READ\"><Watches/></Request>"), ok(16));
}

TEST(ManagementRequest, TheIdesTextIsReadAsFortesParserReadsIt) {
  // The IDE escapes quotes and angle brackets in a value, not '&'.
  const auto p = rt::parse_request(
      "<Request ID=\"3\" Action=\"WRITE\"><Connection Source=\"&apos;a&b &quot;c&quot;&apos;\" "
      "Destination=\"F.IN\"/></Request>");
  ASSERT_EQ(p.error, rt::MgmReason::Ready) << p.message;
  EXPECT_EQ(p.request.source, "'a&b \"c\"'");
  EXPECT_EQ(p.request.destination, "F.IN");
  const auto forced = rt::parse_request(
      "<Request ID=\"4\" Action=\"WRITE\"><Connection Source=\"*\" Destination=\"F.IN\" "
      "force=\"false\" /></Request>");
  ASSERT_TRUE(forced.request.force.has_value());
  EXPECT_FALSE(*forced.request.force);
  EXPECT_EQ(rt::parse_request("<Request ID=\"5\" Action=\"KILL\"></Request>").error,
            rt::MgmReason::Ready);
  EXPECT_EQ(rt::parse_request("<Req ID=\"5\"/>").error, rt::MgmReason::UnsupportedCmd);
  // FORTE's reason texts, in EMGMResponse's order.
  EXPECT_STREQ(rt::reason_text(rt::MgmReason::InvalidDst), "INVALID_DST");
  EXPECT_STREQ(rt::reason_text(rt::MgmReason::NoSuchObject), "NO_SUCH_OBJECT");
}

}  // namespace
}  // namespace jb::management
