// Helpers shared by the CLI verbs: the global --plugin-path option, the plugin registry built
// from the search path, resolving an "ID or LIB.so" argument, warnings, and exit codes.
#pragma once

#include <saccade/host/library.hpp>

#include <CLI/CLI.hpp>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::cli {

// A user-facing error: main prints "saccade: error: <what>" and exits with 1.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Ends the program with `code` (after stack unwinding) without printing anything.
[[noreturn]] void exit_with(int code);

// The items separated by `sep`.
std::string joined(const std::vector<std::string>& items, const std::string& sep);

// Prints "saccade: warning: <message>" to stderr.
void warn(const std::string& message);

// Adds the options every verb accepts (--plugin-path DIR, repeatable).
void add_global_options(CLI::App& app);

// Directories given with --plugin-path, in order.
const std::vector<std::filesystem::path>& extra_plugin_dirs();

// The search path: --plugin-path dirs, SACCADE_PLUGIN_PATH, the build tree, the install prefix.
std::vector<std::filesystem::path> search_path();

// A registry of every plugin on the search path. Load problems are printed as warnings when
// `print_problems` is set.
host::Registry load_registry(bool print_problems = true);

// True when the argument names a library file rather than a node id: an existing file, or a
// name ending in ".so" or containing a '/'.
bool looks_like_library(const std::string& arg);

// The nodes an "ID or LIB.so" argument names.
struct Resolved {
  // Set when the argument was a library file.
  std::shared_ptr<host::Library> library;
  std::vector<std::shared_ptr<const host::NodeInfo>> nodes;
};

// Resolves "ID", "LIB.so" (every node of the library) or "LIB.so:ID" (one node of it).
// Throws Error: "unknown plugin 'x' (did you mean 'y'?)", or the library's load refusal.
Resolved resolve_nodes(const std::string& arg);

// Like resolve_nodes but exactly one node: a library with several nodes needs "LIB.so:ID".
std::shared_ptr<const host::NodeInfo> resolve_node(const std::string& arg);

// "source", "filter", "sink" or "unknown".
const char* kind_name(int32_t kind);

}  // namespace saccade::cli
