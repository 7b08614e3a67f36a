// Helpers shared by `saccade run` and `saccade bench`: loading a config with --set overrides
// (every problem printed with its file:line:column) and the per-node profile table.
#pragma once

#include <saccade/host/config.hpp>
#include <saccade/host/runner.hpp>

#include <string>
#include <vector>

namespace saccade::cli {

// Loads and checks CONFIG with the --plugin-path dirs and the --set overrides. On problems,
// prints each on stderr ("file:line:column: message") and throws Error with their count.
host::LoadedConfig load_graph(const std::string& config, const std::vector<std::string>& sets);

// One row per node: node, plugin, calls, mean ms, p95 ms, % of time, drops, skipped.
struct TableRow {
  std::string node, plugin;
  uint64_t calls = 0;
  double mean_ms = 0, p95_ms = 0, percent = 0;
  uint64_t drops = 0, skipped = 0;
};
std::vector<TableRow> table_rows(const host::RunProfile& profile);
// The rows as an aligned text table, with a header line.
std::string format_table(const std::vector<TableRow>& rows, const std::string& mean_header = "mean ms",
                         const std::string& p95_header = "p95 ms");

}  // namespace saccade::cli
