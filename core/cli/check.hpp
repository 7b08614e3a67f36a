// Shared by `saccade check` and `saccade graph`: loads a config with the --set overrides and
// the --plugin-path dirs, printing every problem as "file:line:column: error: message".
#pragma once

#include <saccade/host/config.hpp>

#include <string>
#include <vector>

namespace saccade::cli {

// Loads and checks `config`. On problems, prints each on stderr, then "N problems", and exits
// with 1 (exit_with).
host::LoadedConfig load_checked_config(const std::string& config,
                                       const std::vector<std::string>& sets);

}  // namespace saccade::cli
