// The `saccade run` verb: loads a graph config (with --set overrides), runs it with the Runner in
// replay or live mode, shows a progress line on a terminal, and prints the per-node profile table
// and the nodes' counters (saccade.ext.counters/1) at the end. SIGINT stops the sources, lets
// the frames in flight finish, stops (flushes) every node and still prints the table; the exit
// status is then 0.
#include "common.hpp"
#include "graph_run.hpp"
#include "verbs.hpp"

#include <saccade/host/cli_checks.hpp>

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cinttypes>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace saccade::cli {

namespace {

struct RunVerbOptions {
  std::string config;
  std::vector<std::string> sets;
  uint64_t frames = 0;
  std::string out;
  uint32_t threads = 0;  // 0 = the config's
  std::string mode;      // "" = the config's
  bool quiet = false;
};

// The runner SIGINT stops. A plain pointer read in the handler; set before the handler exists.
std::atomic<host::Runner*> interrupted_runner{nullptr};

extern "C" void on_sigint(int) {
  if (host::Runner* r = interrupted_runner.load()) r->request_stop();
  // A second Ctrl-C ends the program the usual way.
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigaction(SIGINT, &dfl, nullptr);
}

std::string seconds_text(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) / 60) % 60);
  return buf;
}

// "counters: sick.bad_crc 3, sick.reconnects 1" over every node offering counters, graph
// order; "" when none does.
std::string counters_line(const host::RunProfile& profile) {
  std::string line;
  for (const auto& n : profile.nodes)
    for (const auto& c : n.counters)
      line += (line.empty() ? "counters: " : ", ") + n.name + "." + c.name + " " + std::to_string(c.value);
  return line.empty() ? line : line + "\n";
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Shared with bench.cpp (graph_run.hpp)

host::LoadedConfig load_graph(const std::string& config, const std::vector<std::string>& sets) {
  for (const auto& dir : extra_plugin_dirs()) {
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw Error("--plugin-path " + dir.string() + ": no such directory");
  }
  host::LoadOptions options;
  options.set_overrides = sets;
  options.extra_plugin_dirs = extra_plugin_dirs();
  try {
    return host::load_config(config, options);
  } catch (const host::ConfigError& e) {
    for (const auto& d : e.problems()) std::cerr << d.str() << "\n";
    const size_t n = e.problems().size();
    throw Error(config + ": " + std::to_string(n) + (n == 1 ? " problem" : " problems") + ", nothing was run");
  }
}

std::vector<TableRow> table_rows(const host::RunProfile& profile) {
  std::vector<TableRow> rows;
  for (const auto& n : profile.nodes)
    rows.push_back({n.name, n.plugin, n.calls, n.mean_ns * 1e-6, n.p95_ns * 1e-6, n.share * 100, n.drops,
                    n.skipped});
  return rows;
}

std::string format_table(const std::vector<TableRow>& rows, const std::string& mean_header,
                         const std::string& p95_header) {
  size_t node_w = 4, plugin_w = 6;
  for (const auto& r : rows) {
    node_w = std::max(node_w, r.node.size());
    plugin_w = std::max(plugin_w, r.plugin.size());
  }
  std::ostringstream out;
  out << std::left << std::setw(int(node_w)) << "node" << "  " << std::setw(int(plugin_w)) << "plugin" << std::right
      << "  " << std::setw(9) << "calls" << "  " << std::setw(10) << mean_header << "  " << std::setw(10) << p95_header
      << "  " << std::setw(7) << "% time" << "  " << std::setw(8) << "drops" << "  " << std::setw(8) << "skipped"
      << "\n";
  for (const auto& r : rows) {
    out << std::left << std::setw(int(node_w)) << r.node << "  " << std::setw(int(plugin_w)) << r.plugin
        << std::right << "  " << std::setw(9) << r.calls << "  " << std::setw(10) << std::fixed
        << std::setprecision(4) << r.mean_ms << "  " << std::setw(10) << r.p95_ms << "  " << std::setw(7)
        << std::setprecision(1) << r.percent << "  " << std::setw(8) << r.drops << "  " << std::setw(8)
        << r.skipped << "\n";
  }
  return out.str();
}

// ---------------------------------------------------------------------------------------------

void add_run_verb(CLI::App& app) {
  auto opts = std::make_shared<RunVerbOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a graph config");
  cmd->add_option("config", opts->config, "Graph config (YAML)")->required();
  cmd->add_option("-s,--set", opts->sets, "Override a param: NODE.PARAM=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("-n,--frames", opts->frames, "Stop after N source ticks (default: end of stream)")
      ->check(cli_checks::whole_number(1));
  cmd->add_option("-o,--out", opts->out,
                  "Directory for the sinks' outputs: relative path params of sink nodes are taken "
                  "relative to DIR (created if missing) instead of the config's directory");
  cmd->add_option("-j,--threads", opts->threads, "Worker threads (default: the config's 'threads')")
      ->check(cli_checks::whole_number(1, 1024));
  cmd->add_option("--mode", opts->mode, "replay (lossless, deterministic) or live (real time, drops)")
      ->check(CLI::IsMember({"replay", "live"}));
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress line and no profile table");
  cmd->footer(
      "Loads and checks the whole config first (like 'saccade check'); then creates every node, "
      "runs until every source ends, --frames ticks, or Ctrl-C, and stops every node (sinks flush). "
      "On a terminal a progress line on stderr shows frames, fps and, with --frames, the time left. "
      "At the end the per-node profile table goes to stdout: calls, mean and 95th-percentile "
      "process time, share of all process time, packets dropped on the node's input edges (live "
      "mode), and triggers skipped because a required input had nothing; then one line "
      "'counters: NODE.COUNTER VALUE, ...' for the nodes that count events (devices: bad "
      "telegrams, reconnects). Ctrl-C ends the run "
      "cleanly with exit status 0; a second Ctrl-C kills it. A node error stops the run the same "
      "way, names the node, and exits with 1. Scheduling rules: docs/scheduling.md.\n\n"
      "Examples:\n"
      "  saccade run configs/demo.yaml\n"
      "  saccade run graph.yaml --set camera.fps=15 --frames 300 --threads 4 --out results/");
  cmd->callback([opts] {
    host::LoadedConfig loaded = load_graph(opts->config, opts->sets);
    host::RunOptions ro;
    if (opts->threads) ro.threads = opts->threads;
    if (!opts->mode.empty()) ro.mode = opts->mode == "live" ? host::Mode::live : host::Mode::replay;
    ro.max_frames = opts->frames;
    if (!opts->out.empty()) ro.out_dir = opts->out;
    const bool tty = !opts->quiet && ::isatty(STDERR_FILENO);
    double last_shown = -1;
    bool progress_shown = false;
    if (tty) {
      ro.progress = [&](const host::RunProgress& p) {
        if (p.elapsed_s - last_shown < 0.2 && last_shown >= 0) return;  // about 5 times a second
        last_shown = p.elapsed_s;
        const double fps = p.elapsed_s > 0 ? double(p.frames) / p.elapsed_s : 0;
        std::string line = "  frames " + std::to_string(p.frames);
        if (p.total_frames) line += "/" + std::to_string(p.total_frames);
        char buf[64];
        std::snprintf(buf, sizeof buf, "  %.1f fps  %s", fps, seconds_text(p.elapsed_s).c_str());
        line += buf;
        if (p.total_frames && fps > 0 && p.frames <= p.total_frames)
          line += "  ETA " + seconds_text(double(p.total_frames - p.frames) / fps);
        std::fprintf(stderr, "\r%s\033[K", line.c_str());
        std::fflush(stderr);
        progress_shown = true;
      };
    }

    host::Runner runner(std::move(loaded.graph), std::move(ro));
    interrupted_runner = &runner;
    struct sigaction sa {}, previous {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &previous);
    std::string failure;
    try {
      runner.run();
    } catch (const host::NodeError& e) {
      failure = std::string("node ") + e.what();
    } catch (const std::exception& e) {
      failure = e.what();
    }
    sigaction(SIGINT, &previous, nullptr);
    interrupted_runner = nullptr;
    if (progress_shown) std::fprintf(stderr, "\r\033[K");

    const host::RunProfile profile = runner.profile();
    if (!opts->quiet) {
      std::cout << format_table(table_rows(profile));
      char buf[200];
      const double fps = profile.wall_s > 0 ? double(profile.frames) / profile.wall_s : 0;
      std::snprintf(buf, sizeof buf, "%" PRIu64 " frames in %.2f s (%.1f fps), %s mode, %u thread%s%s\n",
                    profile.frames, profile.wall_s, fps,
                    runner.mode() == host::Mode::live ? "live" : "replay", runner.threads(),
                    runner.threads() == 1 ? "" : "s",
                    !failure.empty() ? ", ended by an error"
                    : profile.stopped ? (opts->frames && profile.frames >= opts->frames ? ", --frames reached"
                                                                                        : ", stopped by SIGINT")
                                      : "");
      std::cout << buf << counters_line(profile);
      std::cout.flush();
    }
    if (!failure.empty()) throw Error(failure);
  });
}

}  // namespace saccade::cli
