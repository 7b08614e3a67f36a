// The YAML graph configuration (schema in docs/config.md): loading a config file into a checked
// GraphSpec with the plugin registry it was resolved against. Validation runs completely before
// anything is created and reports every problem at once, each with file:line:column.
#pragma once

#include <saccade/host/graph.hpp>
#include <saccade/host/library.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace saccade::host {

struct LoadOptions {
  // "node.param=value" (the command line's --set), applied after the file's params and checked
  // the same way. A relative path value is relative to the current directory.
  std::vector<std::string> set_overrides;
  // Plugin directories searched before the config's own plugin_path.
  std::vector<std::filesystem::path> extra_plugin_dirs;
  // When set, plugins are looked up here and nothing is scanned (tests, embedding hosts that
  // already have a registry); plugin_path and extra_plugin_dirs are then ignored.
  std::shared_ptr<Registry> registry;
};

struct LoadedConfig {
  GraphSpec graph;
  // The registry the plugin ids were resolved in; its problems() are load warnings.
  std::shared_ptr<Registry> registry;
};

// Reads and checks `file`. Relative paths (plugin_path, path params) resolve against the file's
// directory. Throws ConfigError holding every problem found.
LoadedConfig load_config(const std::filesystem::path& file, const LoadOptions& opts = {});

// The same for YAML text: `file_name` is what diagnostics name, `base_dir` where relative paths
// resolve.
LoadedConfig load_config_string(const std::string& yaml, const std::string& file_name,
                                const std::filesystem::path& base_dir,
                                const LoadOptions& opts = {});

}  // namespace saccade::host
