// Tests of the conformance kit: each deliberately broken plugin in broken/ must be reported by
// the check meant to catch its defect, with a message naming the problem, while the validator
// keeps running; the known-good plugin must pass every check; the CLI must exit normally with
// parseable JSON/JUnit; and the reporters and check selection behave as documented.
#include <saccade/conformance.hpp>
#include <saccade/saccade.h>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cstdio>
#include <map>
#include <string>

namespace conf = saccade::conformance;

namespace {

std::string plugin(const std::string& name) {
  return std::string(SACCADE_CONFORMANCE_TEST_PLUGIN_DIR) + "/lib" + name + ".so";
}

// Results of a full run, cached per plugin: several test cases look at the same run.
const std::vector<conf::CheckResult>& validate(const std::string& name) {
  static std::map<std::string, std::vector<conf::CheckResult>> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, conf::run(plugin(name))).first;
  return it->second;
}

const conf::CheckResult& result(const std::vector<conf::CheckResult>& results,
                                const std::string& check) {
  for (const auto& r : results)
    if (r.check == check) return r;
  static conf::CheckResult missing{"(missing)", "", conf::Outcome::passed, "check did not run", 0};
  FAIL("no result for check " << check);
  return missing;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

#define CHECK_OUTCOME(r, expected) \
  CHECK_MESSAGE((r).outcome == (expected), (r).check << ": " << conf::outcome_name((r).outcome) << ": " << (r).message)

struct Command {
  int exit_code;
  std::string out;
};
Command run_command(const std::string& cmd) {
  Command c{-1, ""};
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) c.out.append(buf, n);
  int status = pclose(p);
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return c;
}

}  // namespace

TEST_CASE("the known-good plugin passes every check") {
  const auto& r = validate("conformance_good");
  REQUIRE(r.size() == conf::checks().size());
  for (const auto& x : r) {
    INFO(x.check << ": " << conf::outcome_name(x.outcome) << ": " << x.message);
    if (x.check == "dataflow.steady_state_allocation" && x.outcome == conf::Outcome::skipped)
      CHECK(contains(x.message, "not counted"));  // sanitizer builds cannot count heap calls
    else if (x.check == "extensions.state_train")  // no model: nothing to save or train
      CHECK((x.outcome == conf::Outcome::skipped && contains(x.message, "neither")));
    else if (x.check == "extensions.counters")  // no counters
      CHECK((x.outcome == conf::Outcome::skipped && contains(x.message, "does not offer")));
    else
      CHECK(x.outcome == conf::Outcome::passed);
  }
  CHECK_FALSE(conf::has_failures(r));
  CHECK(contains(result(r, "determinism").message, "byte-identical"));
  CHECK(contains(result(r, "threading.concurrent_instances").message, "identical"));
}

TEST_CASE("the known-good source passes every check, skipping those about inputs") {
  const auto& r = validate("conformance_good_source");
  REQUIRE(r.size() == conf::checks().size());
  for (const auto& x : r) {
    INFO(x.check << ": " << conf::outcome_name(x.outcome) << ": " << x.message);
    const bool about_inputs = x.check == "dataflow.inputs_unmodified" || x.check == "dataflow.odd_sizes" ||
                              x.check == "dataflow.bad_input" || x.check == "lifecycle.destroy_after_error";
    if (about_inputs) {
      CHECK(x.outcome == conf::Outcome::skipped);
      CHECK(contains(x.message, "no inputs"));
    } else if (x.check == "dataflow.steady_state_allocation" && x.outcome == conf::Outcome::skipped) {
      CHECK(contains(x.message, "not counted"));
    } else if (x.check == "extensions.state_train") {
      CHECK((x.outcome == conf::Outcome::skipped && contains(x.message, "neither")));
    } else if (x.check == "extensions.counters") {
      CHECK((x.outcome == conf::Outcome::skipped && contains(x.message, "does not offer")));
    } else {
      CHECK(x.outcome == conf::Outcome::passed);
    }
  }
  CHECK_FALSE(conf::has_failures(r));
}

TEST_CASE("well-formed counters pass extensions.counters; the other checks are unaffected") {
  const auto& r = validate("conformance_good_counters");
  const auto& x = result(r, "extensions.counters");
  CHECK_OUTCOME(x, conf::Outcome::passed);
  CHECK(contains(x.message, "2 counters (frames, bad_crc), the same after 3 process calls"));
  CHECK_OUTCOME(result(r, "determinism"), conf::Outcome::passed);
  CHECK_OUTCOME(result(r, "lifecycle.create_destroy"), conf::Outcome::passed);
}

TEST_CASE("a counter name used twice fails extensions.counters, naming it") {
  const auto& x = result(validate("broken_counters_duplicate"), "extensions.counters");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "counter 2: name 'drops' is used twice"));
}

TEST_CASE("get answering past count fails extensions.counters") {
  const auto& x = result(validate("broken_counters_out_of_range"), "extensions.counters");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "get(2) returned true with count 2"));
}

TEST_CASE("NaN in a GRAY32F output fails dataflow.outputs_well_formed with its position") {
  const auto& r = validate("broken_nan_source");
  const auto& x = result(r, "dataflow.outputs_well_formed");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "output 'map'"));
  CHECK(contains(x.message, "NaN at element 3 of row 2"));
}

TEST_CASE("a node flagged deterministic that is not fails determinism") {
  const auto& r = validate("broken_nondeterministic");
  const auto& x = result(r, "determinism");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "output 'map': outputs differ"));
  CHECK_OUTCOME(result(r, "dataflow.outputs_well_formed"), conf::Outcome::passed);
}

TEST_CASE("a segfault in process is reported as crashed with the signal") {
  const auto& r = validate("broken_crash_process");
  const auto& x = result(r, "dataflow.outputs_well_formed");
  CHECK_OUTCOME(x, conf::Outcome::crashed);
  // "SIGSEGV (Segmentation fault)"; under the sanitizers, UBSan's verdict on the NULL load.
  CHECK((contains(x.message, "SIGSEGV") || contains(x.message, "null pointer")));
  // Checks that never call process are unaffected: the crash is attributed precisely.
  CHECK_OUTCOME(result(r, "library.loads"), conf::Outcome::passed);
  CHECK_OUTCOME(result(r, "descriptor.params"), conf::Outcome::passed);
  CHECK_OUTCOME(result(r, "lifecycle.create_destroy"), conf::Outcome::passed);
}

TEST_CASE("a crash in create with a legal boundary value is attributed to that value") {
  const auto& r = validate("broken_crash_on_boundary");
  const auto& x = result(r, "params.out_of_range");
  CHECK_OUTCOME(x, conf::Outcome::crashed);
  CHECK(contains(x.message, "while: create with gain = 2 (the max value)"));
  CHECK_OUTCOME(result(r, "lifecycle.create_destroy"), conf::Outcome::passed);
}

TEST_CASE("a crash or hang names the call it happened in") {
  const auto& x = result(validate("broken_crash_process"), "dataflow.odd_sizes");
  CHECK(contains(x.message, "while: process on 1x1 GRAY8 image"));
}

TEST_CASE("a default outside its range fails descriptor.params naming the param") {
  const auto& r = validate("broken_bad_default");
  const auto& x = result(r, "descriptor.params");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "gain"));
  CHECK_OUTCOME(result(r, "descriptor.fields"), conf::Outcome::passed);
  // The host refuses such a library, so the behaviour checks cannot run: skipped, not failed.
  CHECK_OUTCOME(result(r, "dataflow.outputs_well_formed"), conf::Outcome::skipped);
}

TEST_CASE("a wrong ABI major fails library.abi_version naming both versions") {
  const auto& r = validate("broken_wrong_abi");
  const auto& x = result(r, "library.abi_version");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "2." + std::to_string(SACCADE_ABI_MINOR)));  // built for major 2
  CHECK(contains(x.message, "1."));
  CHECK_OUTCOME(result(r, "library.exports"), conf::Outcome::passed);
}

TEST_CASE("a second exported symbol fails library.exports naming it") {
  const auto& r = validate("broken_extra_export");
  const auto& x = result(r, "library.exports");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "broken_helper_exported"));
  CHECK_OUTCOME(result(validate("conformance_good"), "library.exports"), conf::Outcome::passed);
}

TEST_CASE("writing into an input fails dataflow.inputs_unmodified") {
  const auto& r = validate("broken_writes_input");
  const auto& x = result(r, "dataflow.inputs_unmodified");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "modified its input 'image'"));
  CHECK(contains(x.message, "the first at row 0, column "));  // the plugin zeroes row 0
  CHECK_OUTCOME(result(r, "dataflow.outputs_well_formed"), conf::Outcome::passed);
}

TEST_CASE("an exception escaping the C ABI is reported, and the validator survives") {
  const auto& r = validate("broken_throws");
  const auto& x = result(r, "dataflow.outputs_well_formed");
  CHECK_MESSAGE((x.outcome == conf::Outcome::failed || x.outcome == conf::Outcome::crashed),
                conf::outcome_name(x.outcome) << ": " << x.message);
  CHECK(contains(x.message, "exception"));
  CHECK_OUTCOME(result(r, "lifecycle.create_destroy"), conf::Outcome::passed);
}

TEST_CASE("an error without a message fails dataflow.bad_input") {
  const auto& r = validate("broken_no_message");
  const auto& x = result(r, "dataflow.bad_input");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "without a message"));
  CHECK(contains(x.message, "input 'image'"));
  CHECK_OUTCOME(result(r, "dataflow.outputs_well_formed"), conf::Outcome::passed);
}

TEST_CASE("retaining every input fails dataflow.steady_state_allocation") {
  const auto& r = validate("broken_leaks");
  const auto& x = result(r, "dataflow.steady_state_allocation");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "retains packets"));
  CHECK(contains(x.message, "40 more packets alive"));
}

TEST_CASE("a malloc on every frame fails dataflow.steady_state_allocation") {
  const auto& r = validate("broken_mallocs");
  const auto& x = result(r, "dataflow.steady_state_allocation");
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  CHECK_OUTCOME(x, conf::Outcome::skipped);
  CHECK(contains(x.message, "not counted"));
#else
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "40 heap allocations"));
  CHECK(contains(x.message, "libbroken_mallocs.so"));
#endif
}

TEST_CASE("two nodes with one id fail descriptor.unique_ids") {
  const auto& r = validate("broken_duplicate_ids");
  const auto& x = result(r, "descriptor.unique_ids");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "org.saccade_tests.broken"));
  CHECK(contains(x.message, "0, 1"));
}

TEST_CASE("a hanging process is killed and reported as timeout") {
  conf::Options o;
  o.timeout_s = 1;
  o.pattern = "dataflow.outputs_well_formed";
  auto r = conf::run(plugin("broken_hangs"), o);
  const auto& x = result(r, "dataflow.outputs_well_formed");
  CHECK_OUTCOME(x, conf::Outcome::timeout);
  CHECK(contains(x.message, "within 1 s"));
  CHECK(contains(x.message, "while: process on 64x48 GRAY8 image"));
  CHECK(conf::has_failures(r));
}

TEST_CASE("writing to stdout is caught and quoted") {
  conf::Options o;
  o.pattern = "dataflow.outputs_well_formed";
  auto r = conf::run(plugin("broken_writes_stdout"), o);
  const auto& x = result(r, "dataflow.outputs_well_formed");
  CHECK_OUTCOME(x, conf::Outcome::failed);
  CHECK(contains(x.message, "stdout"));
  CHECK(contains(x.message, "processing a frame"));
}

TEST_CASE("saccade validate exits normally with JSON and JUnit for a crashing plugin") {
  const std::string exe = SACCADE_EXECUTABLE;
  auto json_run = run_command(exe + " validate --json " + plugin("broken_crash_process") + " 2>/dev/null");
  CHECK(json_run.exit_code == 1);
  auto j = nlohmann::json::parse(json_run.out);
  CHECK(j["ok"] == false);
  CHECK(j["summary"]["crashed"].get<int>() >= 1);
  bool found = false;
  for (const auto& x : j["results"])
    if (x["check"] == "dataflow.outputs_well_formed")
      found = x["outcome"] == "crashed" && x["node"] == "org.saccade_tests.broken";
  CHECK(found);

  auto junit = run_command(exe + " validate --junit --check library " + plugin("broken_extra_export") + " 2>/dev/null");
  CHECK(junit.exit_code == 1);
  CHECK(contains(junit.out, "<testsuites"));
  CHECK(contains(junit.out, "<failure message=\"exports 1 symbol(s)"));

  auto good = run_command(exe + " validate " + plugin("conformance_good") + " 2>/dev/null");
  CHECK(good.exit_code == 0);
  CHECK(contains(good.out, "0 failed, 0 crashed, 0 timeout"));

  auto missing = run_command(exe + " validate /nonexistent/libnothing.so 2>&1");
  CHECK(missing.exit_code == 1);
  CHECK(contains(missing.out, "/nonexistent/libnothing.so"));
}

TEST_CASE("reporters: summary line, JSON fields, JUnit counts and escaping") {
  std::vector<conf::CheckResult> r = {
      {"library.loads", "", conf::Outcome::passed, "", 0.01},
      {"dataflow.bad_input", "org.x.y", conf::Outcome::failed, "a <GRAY16> image & \"more\"", 0.02},
      {"determinism", "org.x.y", conf::Outcome::skipped, "not flagged", 0.0},
      {"dataflow.odd_sizes", "org.x.y", conf::Outcome::crashed, "SIGSEGV", 0.0},
  };
  auto text = conf::report_text("lib.so", r);
  CHECK(contains(text, "1 passed, 0 warnings, 1 skipped, 1 failed, 1 crashed, 0 timeout"));
  CHECK(contains(text, "failed   dataflow.bad_input [org.x.y]: a <GRAY16> image"));
  auto j = nlohmann::json::parse(conf::report_json("lib.so", r));
  CHECK(j["results"].size() == 4);
  CHECK(j["results"][1]["outcome"] == "failed");
  CHECK(j["summary"]["crashed"] == 1);
  auto x = conf::report_junit("lib.so", r);
  CHECK(contains(x, "tests=\"4\" failures=\"1\" errors=\"1\" skipped=\"1\""));
  CHECK(contains(x, "a &lt;GRAY16&gt; image &amp; &quot;more&quot;"));
  CHECK(conf::has_failures(r));
  r.erase(r.begin() + 1);
  r.erase(r.begin() + 2);
  CHECK_FALSE(conf::has_failures(r));
}

TEST_CASE("param values: a node that needs them is checked with them, and a bad one is named") {
  conf::Options o;
  o.node = "org.saccade_tests.good_needs_param";
  // The defaults: create refuses them, so every check that needs an instance is skipped.
  const auto without = conf::run(plugin("conformance_good_needs_param"), o);
  const auto& skipped = result(without, "lifecycle.create_destroy");
  CHECK_OUTCOME(skipped, conf::Outcome::skipped);
  CHECK(contains(skipped.message, "at least 1.5"));
  CHECK(contains(skipped.message, "--param NAME=VALUE"));
  CHECK_FALSE(conf::has_failures(without));

  o.params = {{"gain", "1.5"}};
  const auto with = conf::run(plugin("conformance_good_needs_param"), o);
  for (const char* check : {"lifecycle.create_destroy", "lifecycle.start_stop_reset",
                            "dataflow.outputs_well_formed", "dataflow.inputs_unmodified",
                            "dataflow.odd_sizes", "dataflow.bad_input", "determinism",
                            "threading.concurrent_instances"})
    CHECK_OUTCOME(result(with, check), conf::Outcome::passed);
  CHECK_FALSE(conf::has_failures(with));

  o.params = {{"gain", "7"}};  // outside the param's range [0, 2]
  const auto out_of_range = conf::run(plugin("conformance_good_needs_param"), o);
  const auto& refused = result(out_of_range, "lifecycle.create_destroy");
  CHECK_OUTCOME(refused, conf::Outcome::failed);
  CHECK(contains(refused.message, "--param gain=7"));
  CHECK(contains(refused.message, "out of range"));

  o.node.clear();  // values for every node of a library are refused: they are one node's
  CHECK_THROWS_AS(conf::run(plugin("conformance_good_needs_param"), o), std::invalid_argument);

  const std::string exe = SACCADE_EXECUTABLE;
  const std::string target = plugin("conformance_good_needs_param") + ":org.saccade_tests.good_needs_param";
  auto good = run_command(exe + " validate " + target + " --param gain=1.5 2>&1");
  CHECK(good.exit_code == 0);
  CHECK(contains(good.out, "0 failed, 0 crashed, 0 timeout"));
  auto malformed = run_command(exe + " validate " + target + " --param gain 2>&1");
  CHECK(malformed.exit_code == 1);
  CHECK(contains(malformed.out, "expected NAME=VALUE"));
  auto whole_library = run_command(exe + " validate " + plugin("conformance_good_needs_param") +
                                   " --param gain=1.5 2>&1");
  CHECK(whole_library.exit_code == 1);
  CHECK(contains(whole_library.out, "one node"));
}

TEST_CASE("check selection by glob or prefix") {
  CHECK(conf::matches("", "determinism"));
  CHECK(conf::matches("dataflow", "dataflow.odd_sizes"));
  CHECK(conf::matches("dataflow.*", "dataflow.bad_input"));
  CHECK_FALSE(conf::matches("dataflow.*", "determinism"));
  CHECK(conf::matches("*unique*", "descriptor.unique_ids"));
  CHECK_FALSE(conf::matches("library.exports", "library.loads"));
  conf::Options o;
  o.pattern = "library.exports";
  auto r = conf::run(plugin("conformance_good"), o);
  REQUIRE(r.size() == 1);
  CHECK(r[0].check == "library.exports");
}
