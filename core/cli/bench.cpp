// The `saccade bench` verb: replays a graph config R + 1 times on the same node instances (the
// first run warms caches and pools and is discarded) and reports, per node, the median over the
// repetitions of its mean and 95th-percentile process time, and the median frame rate.
#include "common.hpp"
#include "graph_run.hpp"
#include "verbs.hpp"

#include <saccade/host/cli_checks.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace saccade::cli {

namespace {

struct BenchOptions {
  std::string config;
  std::vector<std::string> sets;
  uint64_t frames = 200;
  uint32_t repeat = 5;
  uint32_t threads = 0;
  std::string out;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

void add_bench_verb(CLI::App& app) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Time every node of a graph on replayed inputs");
  cmd->add_option("config", opts->config, "Graph config (YAML)")->required();
  cmd->add_option("-s,--set", opts->sets, "Override a param: NODE.PARAM=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("-n,--frames", opts->frames, "Source ticks per repetition (fewer if the sources end)")
      ->capture_default_str()
      ->check(cli_checks::whole_number(1));
  cmd->add_option("-r,--repeat", opts->repeat, "Timed repetitions, after one discarded warm-up run")
      ->capture_default_str()
      ->check(cli_checks::whole_number(1, UINT32_MAX));
  cmd->add_option("-j,--threads", opts->threads, "Worker threads (default: the config's 'threads')")
      ->check(cli_checks::whole_number(1, 1024));
  cmd->add_option("-o,--out", opts->out, "Directory for the sinks' outputs (as for 'saccade run')");
  cmd->footer(
      "Always replay mode. The node instances are created once; before each repetition they are "
      "reset. The table shows, per node, the median over the repetitions of the mean and of the "
      "95th-percentile process time, and each node's share of all process time; the last line "
      "the median frame rate (source ticks per second of wall time).\n\n"
      "Example:\n"
      "  saccade bench configs/demo.yaml --frames 500 --repeat 7");
  cmd->callback([opts] {
    host::LoadedConfig loaded = load_graph(opts->config, opts->sets);
    host::RunOptions ro;
    ro.mode = host::Mode::replay;
    if (opts->threads) ro.threads = opts->threads;
    ro.max_frames = opts->frames;
    if (!opts->out.empty()) ro.out_dir = opts->out;
    host::Runner runner(std::move(loaded.graph), std::move(ro));

    std::vector<host::RunProfile> timed;
    for (uint32_t r = 0; r <= opts->repeat; ++r) {
      try {
        runner.run();
      } catch (const host::NodeError& e) {
        throw Error(std::string("node ") + e.what());
      }
      if (r > 0) timed.push_back(runner.profile());  // run 0 is the warm-up
    }
    std::vector<TableRow> rows = table_rows(timed.front());
    std::vector<double> fps;
    for (const auto& p : timed) fps.push_back(p.wall_s > 0 ? double(p.frames) / p.wall_s : 0);
    for (size_t i = 0; i < rows.size(); ++i) {
      std::vector<double> mean, p95, share;
      for (const auto& p : timed) {
        mean.push_back(p.nodes[i].mean_ns * 1e-6);
        p95.push_back(p.nodes[i].p95_ns * 1e-6);
        share.push_back(p.nodes[i].share * 100);
      }
      rows[i].mean_ms = median(mean);
      rows[i].p95_ms = median(p95);
      rows[i].percent = median(share);
    }
    std::cout << format_table(rows, "median ms", "p95 ms");
    char buf[160];
    std::snprintf(buf, sizeof buf, "%llu frames x %u repetitions (after 1 warm-up): median %.1f fps, %u thread%s\n",
                  static_cast<unsigned long long>(timed.front().frames), opts->repeat, median(fps),
                  runner.threads(), runner.threads() == 1 ? "" : "s");
    std::cout << buf;
  });
}

}  // namespace saccade::cli
