// The `saccade plugins` verb: lists every node on the plugin search path as a table (id,
// version, kind, library, summary) or as JSON; libraries that failed to load are warnings.
#include "common.hpp"
#include "verbs.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>
#include <memory>

namespace saccade::cli {

namespace {

struct PluginsOptions {
  bool json = false;
};

void run_plugins(const PluginsOptions& options) {
  host::Registry registry = load_registry(/*print_problems=*/true);
  const auto nodes = registry.nodes();
  const auto dirs = search_path();

  if (options.json) {
    nlohmann::json out;
    out["format"] = "saccade.plugins/1";
    out["search_path"] = nlohmann::json::array();
    for (const auto& d : dirs) out["search_path"].push_back(d.string());
    out["plugins"] = nlohmann::json::array();
    for (const auto& n : nodes) {
      const auto& d = *n->descriptor;
      out["plugins"].push_back({{"id", d.id},
                                {"name", d.name},
                                {"version", d.version},
                                {"kind", kind_name(d.kind)},
                                {"summary", d.summary},
                                {"library", n->library->path().string()}});
    }
    out["problems"] = registry.problems();
    std::cout << out.dump(2) << "\n";
    return;
  }

  if (nodes.empty()) {
    std::cout << "No plugins found. Searched:";
    if (dirs.empty()) std::cout << " (nothing)";
    for (const auto& d : dirs) std::cout << "\n  " << d.string();
    std::cout << "\nAdd directories with --plugin-path DIR or SACCADE_PLUGIN_PATH.\n";
    return;
  }
  std::vector<std::vector<std::string>> rows{{"ID", "VERSION", "KIND", "LIBRARY", "SUMMARY"}};
  for (const auto& n : nodes) {
    const auto& d = *n->descriptor;
    rows.push_back({d.id, d.version, kind_name(d.kind), n->library->path().filename().string(),
                    d.summary});
  }
  std::vector<size_t> width(rows[0].size(), 0);
  for (const auto& row : rows)
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  for (const auto& row : rows) {
    std::string line;
    for (size_t c = 0; c < row.size(); ++c) {
      line += row[c];
      if (c + 1 < row.size()) line += std::string(width[c] - row[c].size() + 2, ' ');
    }
    std::cout << line << "\n";
  }
}

}  // namespace

void add_plugins_verb(CLI::App& app) {
  auto options = std::make_shared<PluginsOptions>();
  CLI::App* verb = app.add_subcommand(
      "plugins", "List every node found on the plugin search path (--plugin-path dirs, "
                 "SACCADE_PLUGIN_PATH, the build tree, the install prefix)");
  verb->add_flag("--json", options->json, "Print JSON instead of a table (see docs/cli.md)");
  verb->callback([options] { run_plugins(*options); });
}

}  // namespace saccade::cli
