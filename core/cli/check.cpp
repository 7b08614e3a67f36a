// The `saccade check` verb: loads and validates a graph config without creating any node.
// Prints every problem, one per line ("file:line:column: error: message"), then their count,
// and exits 1; a correct config gives a one-line summary and exit 0.
#include "check.hpp"

#include "common.hpp"
#include "verbs.hpp"

#include <iostream>
#include <memory>
#include <system_error>

namespace saccade::cli {

namespace fs = std::filesystem;

host::LoadedConfig load_checked_config(const std::string& config,
                                       const std::vector<std::string>& sets) {
  for (const auto& dir : extra_plugin_dirs()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw Error("--plugin-path " + dir.string() + ": no such directory");
  }
  host::LoadOptions opts;
  opts.set_overrides = sets;
  opts.extra_plugin_dirs = extra_plugin_dirs();
  try {
    return host::load_config(config, opts);
  } catch (const host::ConfigError& e) {
    std::cout.flush();
    for (const auto& p : e.problems()) {
      const std::string where = p.where.prefix();
      std::cerr << (where.empty() ? "saccade: " : where) << "error: " << p.message << "\n";
    }
    const size_t n = e.problems().size();
    std::cerr << n << (n == 1 ? " problem" : " problems") << "\n";
    exit_with(1);
  }
}

namespace {

struct CheckOptions {
  std::string config;
  std::vector<std::string> sets;
};

void run_check(const CheckOptions& opts) {
  const host::LoadedConfig loaded = load_checked_config(opts.config, opts.sets);
  const host::GraphSpec& g = loaded.graph;
  std::cout << opts.config << ": OK: graph '" << g.name << "', " << g.nodes.size()
            << (g.nodes.size() == 1 ? " node, " : " nodes, ") << g.edges.size()
            << (g.edges.size() == 1 ? " edge" : " edges") << ", "
            << (g.mode == host::Mode::replay ? "replay" : "live") << " mode, " << g.threads
            << (g.threads == 1 ? " thread" : " threads") << "\n";
}

}  // namespace

void add_check_verb(CLI::App& app) {
  auto opts = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check", "Validate a graph config (keys, plugins, params, ports, edges, cycles) without "
               "running it; print every problem");
  cmd->add_option("config", opts->config, "The graph config (YAML)")->required();
  cmd->add_option("--set", opts->sets, "Override a param: NODE.PARAM=VALUE (repeatable)")
      ->type_name("NODE.PARAM=VALUE")
      ->allow_extra_args(false);
  cmd->callback([opts] { run_check(*opts); });
}

}  // namespace saccade::cli
