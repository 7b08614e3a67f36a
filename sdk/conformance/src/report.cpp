// Reporters for conformance results: human-readable text, JSON and JUnit XML.
#include <saccade/conformance.hpp>

#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <sstream>

namespace saccade::conformance {

namespace {

std::string seconds(double s) {
  char buf[32];
  snprintf(buf, sizeof buf, "%.3f", s);
  return buf;
}

std::map<Outcome, int> tally(const std::vector<CheckResult>& results) {
  std::map<Outcome, int> n;
  for (const auto& r : results) ++n[r.outcome];
  return n;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters, even escaped.
        if (c < 0x20 && c != '\n' && c != '\t' && c != '\r') out += '?';
        else out += char(c);
    }
  }
  return out;
}

std::string summary_line(const std::vector<CheckResult>& results) {
  auto n = tally(results);
  std::ostringstream s;
  s << n[Outcome::passed] << " passed, " << n[Outcome::warning] << " warnings, "
    << n[Outcome::skipped] << " skipped, " << n[Outcome::failed] << " failed, "
    << n[Outcome::crashed] << " crashed, " << n[Outcome::timeout] << " timeout";
  return s.str();
}

}  // namespace

std::string report_text(const std::filesystem::path& library,
                        const std::vector<CheckResult>& results) {
  std::ostringstream s;
  s << "Validating " << library.string() << "\n";
  for (const auto& r : results) {
    char tag[16];
    snprintf(tag, sizeof tag, "%-8s", outcome_name(r.outcome));
    s << "  " << tag << " " << r.check;
    if (!r.node.empty()) s << " [" << r.node << "]";
    if (!r.message.empty()) s << ": " << r.message;
    s << "\n";
  }
  s << summary_line(results) << "\n";
  return s.str();
}

std::string report_json(const std::filesystem::path& library,
                        const std::vector<CheckResult>& results) {
  nlohmann::json j;
  j["library"] = library.string();
  auto& arr = j["results"] = nlohmann::json::array();
  for (const auto& r : results)
    arr.push_back({{"check", r.check},
                   {"node", r.node},
                   {"outcome", outcome_name(r.outcome)},
                   {"message", r.message},
                   {"duration_s", r.duration_s}});
  auto n = tally(results);
  nlohmann::json summary;
  for (Outcome o : {Outcome::passed, Outcome::warning, Outcome::skipped, Outcome::failed,
                    Outcome::crashed, Outcome::timeout})
    summary[outcome_name(o)] = n[o];
  j["summary"] = summary;
  j["ok"] = !has_failures(results);
  // Messages may contain bytes a plugin wrote; never throw on invalid UTF-8.
  return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string report_junit(const std::filesystem::path& library,
                         const std::vector<CheckResult>& results) {
  auto n = tally(results);
  double total = 0;
  for (const auto& r : results) total += r.duration_s;
  std::ostringstream s;
  s << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  s << "<testsuites name=\"saccade validate\" tests=\"" << results.size() << "\" failures=\""
    << n[Outcome::failed] << "\" errors=\"" << n[Outcome::crashed] + n[Outcome::timeout]
    << "\" skipped=\"" << n[Outcome::skipped] << "\" time=\"" << seconds(total) << "\">\n";
  s << "  <testsuite name=\"" << xml_escape(library.string()) << "\" tests=\"" << results.size()
    << "\" failures=\"" << n[Outcome::failed] << "\" errors=\""
    << n[Outcome::crashed] + n[Outcome::timeout] << "\" skipped=\"" << n[Outcome::skipped]
    << "\" time=\"" << seconds(total) << "\">\n";
  for (const auto& r : results) {
    s << "    <testcase classname=\"" << xml_escape(r.node.empty() ? "library" : r.node)
      << "\" name=\"" << xml_escape(r.check) << "\" time=\"" << seconds(r.duration_s) << "\"";
    const std::string msg = xml_escape(r.message);
    switch (r.outcome) {
      case Outcome::passed:
        s << "/>\n";
        break;
      case Outcome::warning:
        s << ">\n      <system-out>warning: " << msg << "</system-out>\n    </testcase>\n";
        break;
      case Outcome::skipped:
        s << ">\n      <skipped message=\"" << msg << "\"/>\n    </testcase>\n";
        break;
      case Outcome::failed:
        s << ">\n      <failure message=\"" << msg << "\" type=\"failed\"/>\n    </testcase>\n";
        break;
      case Outcome::crashed:
      case Outcome::timeout:
        s << ">\n      <error message=\"" << msg << "\" type=\"" << outcome_name(r.outcome)
          << "\"/>\n    </testcase>\n";
        break;
    }
  }
  s << "  </testsuite>\n</testsuites>\n";
  return s.str();
}

}  // namespace saccade::conformance
