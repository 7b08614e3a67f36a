// Registration of the `saccade` verbs: each verb lives in its own file (plugins.cpp,
// inspect.cpp, validate.cpp, node.cpp, train.cpp, ...) and adds its subcommand to the app. A
// verb reports failure by throwing (std::exception: main prints "saccade: error: <what>" and
// exits 1) or by calling saccade::cli::exit_with(code) for a non-zero exit without a message.
#pragma once

#include <CLI/CLI.hpp>

namespace saccade::cli {

void add_plugins_verb(CLI::App& app);
void add_inspect_verb(CLI::App& app);
void add_validate_verb(CLI::App& app);
void add_node_verb(CLI::App& app);
void add_check_verb(CLI::App& app);
void add_graph_verb(CLI::App& app);
void add_run_verb(CLI::App& app);
void add_bench_verb(CLI::App& app);
void add_train_verb(CLI::App& app);
void add_emulate_verb(CLI::App& app);

}  // namespace saccade::cli
