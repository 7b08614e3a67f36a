// The conformance kit behind `saccade validate`: runs every check of a plugin library, each in
// its own child process with a timeout, and reports the results as text, JSON or JUnit XML.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace saccade::conformance {

enum class Outcome { passed, warning, skipped, failed, crashed, timeout };

// "passed", "warning", ...
const char* outcome_name(Outcome outcome);

struct CheckResult {
  std::string check;    // e.g. "dataflow.inputs_unmodified"
  std::string node;     // node id; empty for checks of the whole library
  Outcome outcome = Outcome::passed;
  std::string message;  // why it failed, was skipped, or what was verified
  double duration_s = 0;
};

struct Options {
  double timeout_s = 10;       // per check (one child process); exceeded = `timeout`
  std::string pattern;         // glob on check names ("dataflow.*"); a plain word is a prefix
  std::string node;            // only this node id ("" = every node of the library)
  // Param values (name, text as in a config) set on every instance the checks create, over the
  // defaults: for nodes that cannot be created without them (a rule base, a model). Only with
  // `node`; a value the host refuses fails the checks that create instances, naming it.
  std::vector<std::pair<std::string, std::string>> params;
  // Input files (port name, path) read for those ports, with the host's file codecs, instead of
  // the packets the validator would synthesize: for inputs it cannot make up (a camera geometry
  // vector, a model's feature layout). Only with `node`; every call gets a fresh read of the
  // file, with the call's timestamp. The other ports stay synthesized, and the checks that vary
  // input sizes vary only those.
  std::vector<std::pair<std::string, std::string>> inputs;
};

// Names of every check, in the order they run, with a one-line description.
struct CheckInfo {
  std::string name;
  bool per_node;
  std::string summary;
};
const std::vector<CheckInfo>& checks();

// True if `check` is selected by `pattern` (see Options::pattern).
bool matches(const std::string& pattern, const std::string& check);

// Runs the selected checks on one plugin library. Never throws for anything the plugin does:
// crashes, hangs and exceptions become results.
std::vector<CheckResult> run(const std::filesystem::path& library, const Options& options = {});

// True if any result is failed, crashed or timeout.
bool has_failures(const std::vector<CheckResult>& results);

// One line per check, then "N passed, N warnings, N skipped, N failed, N crashed, N timeout".
std::string report_text(const std::filesystem::path& library,
                        const std::vector<CheckResult>& results);
std::string report_json(const std::filesystem::path& library,
                        const std::vector<CheckResult>& results);
std::string report_junit(const std::filesystem::path& library,
                         const std::vector<CheckResult>& results);

}  // namespace saccade::conformance
