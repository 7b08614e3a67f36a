// The `saccade validate ID|LIB.so[:ID] [--json|--junit] [--timeout SEC] [--check PATTERN]
// [--param NAME=VALUE ...]` verb:
// runs the conformance checks (sdk/conformance) on a plugin library, each check in its own child
// process, and prints the results as text, JSON or JUnit XML. Exits 1 if any check failed,
// crashed or timed out. The checks are described in docs/conformance.md.
#include "common.hpp"
#include "verbs.hpp"

#include <saccade/conformance.hpp>
#include <saccade/host/io.hpp>
#include <saccade/host/runtime.hpp>

#include <filesystem>
#include <iostream>
#include <memory>

namespace saccade::cli {

namespace {

namespace fs = std::filesystem;

struct ValidateOptions {
  std::string target;
  bool json = false;
  bool junit = false;
  bool list = false;
  double timeout_s = 10;
  std::string pattern;
  std::vector<std::string> params;  // NAME=VALUE
  std::vector<std::string> inputs;  // PORT=FILE
};

void run_validate(const ValidateOptions& o) {
  namespace conf = saccade::conformance;
  if (o.list) {
    for (const auto& c : conf::checks())
      std::cout << c.name << (c.per_node ? "  (per node)  " : "  (library)   ") << c.summary << "\n";
    return;
  }
  if (o.target.empty()) throw Error("validate: give a node id or a plugin library (LIB.so)");
  if (o.json && o.junit) throw Error("validate: --json and --junit are exclusive");
  if (!(o.timeout_s > 0)) throw Error("validate: --timeout must be positive, got " + std::to_string(o.timeout_s));

  conf::Options options;
  options.timeout_s = o.timeout_s;
  options.pattern = o.pattern;
  for (const auto& text : o.params) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("validate: --param '" + text + "': expected NAME=VALUE (e.g. --param rules=engine.fll)");
    options.params.emplace_back(text.substr(0, eq), text.substr(eq + 1));
  }
  for (const auto& text : o.inputs) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
      throw Error("validate: --input '" + text + "': expected PORT=FILE (e.g. --input camera=camera.json)");
    const fs::path file = text.substr(eq + 1);
    if (!fs::is_regular_file(file)) throw Error("validate: --input " + text + ": no such file");
    options.inputs.emplace_back(text.substr(0, eq), fs::absolute(file).string());
  }
  fs::path library;
  if (looks_like_library(o.target)) {
    // The library is never loaded here: only the check processes touch plugin code.
    std::string file = o.target;
    auto colon = file.rfind(':');
    if (colon != std::string::npos && !fs::exists(file) && fs::exists(file.substr(0, colon))) {
      options.node = file.substr(colon + 1);
      file = file.substr(0, colon);
    }
    if (!fs::exists(file)) throw Error("validate: " + file + ": no such file");
    library = file;
    if (!options.params.empty() && options.node.empty())
      throw Error("validate: --param sets the params of one node: give LIB.so:ID or the node id");
    if (!options.inputs.empty() && options.node.empty())
      throw Error("validate: --input feeds one node: give LIB.so:ID or the node id");
  } else {
    auto resolved = resolve_nodes(o.target);
    if (resolved.nodes.empty()) throw Error("validate: unknown plugin '" + o.target + "'");
    library = resolved.nodes.front()->library->path();
    options.node = o.target;
    // The descriptor is already loaded here: refuse a bad value before any check runs.
    host::ParamValues values(*resolved.nodes.front()->descriptor);
    for (const auto& [name, text] : options.params)
      if (auto error = values.set(name, text); !error.empty())
        throw Error("validate: --param " + name + "=" + text + ": " + error + " (saccade inspect " +
                    o.target + " lists the params)");
    // And a file that cannot feed its port: read it once, as the checks will.
    const saccade_node_descriptor_t& d = *resolved.nodes.front()->descriptor;
    for (const auto& [port, file] : options.inputs) {
      const saccade_port_desc_t* input = nullptr;
      std::string names, closest;
      size_t closest_distance = std::max<size_t>(2, port.size() / 3) + 1;
      for (uint32_t i = 0; i < d.port_count; ++i) {
        if (d.ports[i]->direction != SACCADE_PORT_INPUT) continue;
        names += std::string(names.empty() ? "" : ", ") + d.ports[i]->name;
        if (port == d.ports[i]->name) input = d.ports[i];
        if (const size_t distance = host::edit_distance(port, d.ports[i]->name);
            distance < closest_distance) {
          closest_distance = distance;
          closest = d.ports[i]->name;
        }
      }
      if (!input)
        throw Error("validate: --input " + port + "=" + file + ": " + o.target + " has no input '" +
                    port + "'" + (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
                    "; its inputs: " + (names.empty() ? "none" : names));
      try {
        host::PacketFactory packets;
        host::read_packet(packets, 1, *input, file);
      } catch (const std::exception& e) {
        throw Error("validate: --input " + port + "=" + file + ": " + e.what());
      }
    }
  }
  bool matched = false;
  for (const auto& c : conf::checks()) matched |= conf::matches(o.pattern, c.name);
  if (!matched)
    throw Error("validate: --check '" + o.pattern +
                "' matches no check (saccade validate --list-checks shows them)");

  const auto results = conf::run(library, options);
  if (o.json) std::cout << conf::report_json(library, results);
  else if (o.junit) std::cout << conf::report_junit(library, results);
  else std::cout << conf::report_text(library, results);
  std::cout.flush();
  if (conf::has_failures(results)) exit_with(1);
}

}  // namespace

void add_validate_verb(CLI::App& app) {
  auto o = std::make_shared<ValidateOptions>();
  CLI::App* verb = app.add_subcommand(
      "validate", "Check a plugin against the Saccade conformance suite (each check in a child process)");
  verb->add_option("target", o->target, "Node id, plugin library (LIB.so), or LIB.so:ID for one node");
  verb->add_flag("--json", o->json, "Print the results as JSON");
  verb->add_flag("--junit", o->junit, "Print the results as JUnit XML");
  verb->add_option("--timeout", o->timeout_s, "Seconds each check may take before it is killed")
      ->capture_default_str();
  verb->add_option("--check", o->pattern,
                   "Run only the checks matching this glob (e.g. 'dataflow.*'); a plain word is a prefix");
  verb->add_option("--param", o->params,
                   "NAME=VALUE: a param of the node for every instance the checks create (repeatable; "
                   "for nodes that need e.g. a model or a rule base)");
  verb->add_option("--input", o->inputs,
                   "PORT=FILE: read this input port from FILE (the formats of `saccade node`) instead "
                   "of synthesizing it (repeatable; for inputs such as a camera geometry vector)");
  verb->add_flag("--list-checks", o->list, "List the checks and exit");
  verb->callback([o] { run_validate(*o); });
}

}  // namespace saccade::cli
