// The `saccade` command line: sets up the app and its global options, registers every verb
// (one file per verb, see verbs.hpp) and turns every failure into one line on stderr and a
// non-zero exit.
#include "common.hpp"
#include "verbs.hpp"

#include <iostream>
#include <string>

#ifndef SACCADE_VERSION
#define SACCADE_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"Saccade: a plugin-based perception framework. Loads node plugins through a "
               "stable C ABI and runs them alone or as a dataflow graph.",
               "saccade"};
  app.set_version_flag("--version",
                       std::string("saccade ") + SACCADE_VERSION + " (plugin ABI " +
                           std::to_string(SACCADE_ABI_MAJOR) + "." +
                           std::to_string(SACCADE_ABI_MINOR) + "." +
                           std::to_string(SACCADE_ABI_PATCH) + ")");
  app.require_subcommand(1);
  // Global options may also follow the verb: `saccade plugins --plugin-path DIR`.
  app.fallthrough();
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("saccade: error: ") + e.what() + " (see 'saccade --help')\n";
  });
  saccade::cli::add_global_options(app);
  saccade::cli::add_plugins_verb(app);
  saccade::cli::add_inspect_verb(app);
  saccade::cli::add_validate_verb(app);
  saccade::cli::add_node_verb(app);
  saccade::cli::add_check_verb(app);
  saccade::cli::add_graph_verb(app);
  saccade::cli::add_run_verb(app);
  saccade::cli::add_bench_verb(app);
  saccade::cli::add_train_verb(app);
  saccade::cli::add_emulate_verb(app);

  // An unknown verb would otherwise be reported as "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    const std::string verb = argv[1];
    std::string known, best;
    size_t best_distance = 3;
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (sub->get_name() == verb) {
        known.clear();
        break;
      }
      known += (known.empty() ? "" : ", ") + sub->get_name();
      size_t d = saccade::host::edit_distance(verb, sub->get_name());
      if (d < best_distance) {
        best_distance = d;
        best = sub->get_name();
      }
    }
    if (!known.empty()) {
      std::cerr << "saccade: error: unknown verb '" << verb << "'"
                << (best.empty() ? "; verbs: " + known : " (did you mean '" + best + "'?)")
                << "\n";
      return 2;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // --help, --version, usage errors, exit_with()
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "saccade: error: " << e.what() << "\n";
    return 1;
  } catch (...) {
    std::cout.flush();
    std::cerr << "saccade: error: unexpected failure\n";
    return 1;
  }
  return 0;
}
