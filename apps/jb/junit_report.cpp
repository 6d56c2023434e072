#include "junit_report.hpp"

#include <fstream>

#include "jointblocks/common/xml_escape.hpp"

namespace jb::cli {

using rt::SequenceOutcome;

bool write_junit(const std::string& file, const std::vector<CaseResult>& results) {
  std::ofstream out(file);
  if (!out) return false;
  std::size_t failures = 0, skipped = 0;
  for (const auto& r : results) {
    failures += r.outcome.kind == SequenceOutcome::Kind::Failed;
    skipped += r.outcome.kind == SequenceOutcome::Kind::Skipped;
  }
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"jb test\" tests=\""
      << results.size() << "\" failures=\"" << failures << "\" skipped=\"" << skipped << "\">\n";
  std::string suite;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const CaseResult& r = results[k];
    if (k == 0 || r.suite != suite) {
      if (!suite.empty()) out << "  </testsuite>\n";
      suite = r.suite;
      std::size_t n = 0;  // this run of cases of one type (a type in two places is two suites)
      for (std::size_t q = k; q < results.size() && results[q].suite == suite; ++q) ++n;
      out << "  <testsuite name=\"" << xml_escape(suite) << "\" tests=\"" << n << "\">\n";
    }
    out << "    <testcase classname=\"" << xml_escape(r.suite) << "\" name=\"" << xml_escape(r.name)
        << "\" time=\"" << r.seconds << "\"";
    if (r.outcome.kind == SequenceOutcome::Kind::Passed) {
      out << "/>\n";
    } else if (r.outcome.kind == SequenceOutcome::Kind::Failed) {
      out << ">\n      <failure message=\"" << xml_escape(r.outcome.message) << "\"/>\n"
          << "    </testcase>\n";
    } else {
      out << ">\n      <skipped message=\"" << xml_escape(r.outcome.message) << "\"/>\n"
          << "    </testcase>\n";
    }
  }
  if (!results.empty()) out << "  </testsuite>\n";
  out << "</testsuites>\n";
  return static_cast<bool>(out);
}

}  // namespace jb::cli
