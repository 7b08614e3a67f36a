// Helpers shared by the CLI verbs: the global --plugin-path option, the registry built from the
// search path, resolution of "ID or LIB.so" arguments with "did you mean", warnings.
#include "common.hpp"

#include <iostream>
#include <system_error>

namespace saccade::cli {

namespace fs = std::filesystem;

namespace {

std::vector<fs::path>& plugin_dirs() {
  static std::vector<fs::path> dirs;
  return dirs;
}

std::shared_ptr<const host::NodeInfo> info_of(const std::shared_ptr<host::Library>& lib,
                                              const saccade_node_descriptor_t* d) {
  return std::make_shared<const host::NodeInfo>(host::NodeInfo{d, lib});
}

}  // namespace

std::string joined(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}


void exit_with(int code) { throw CLI::RuntimeError(code); }

void warn(const std::string& message) { std::cerr << "saccade: warning: " << message << "\n"; }

void add_global_options(CLI::App& app) {
  app.add_option_function<std::vector<std::string>>(
         "--plugin-path",
         [](const std::vector<std::string>& dirs) {
           for (const auto& d : dirs) plugin_dirs().emplace_back(d);
         },
         "Also search DIR for plugin libraries (before SACCADE_PLUGIN_PATH); repeatable")
      ->type_name("DIR")
      ->allow_extra_args(false);
}

const std::vector<fs::path>& extra_plugin_dirs() { return plugin_dirs(); }

std::vector<fs::path> search_path() { return host::Registry::default_search_path(plugin_dirs()); }

host::Registry load_registry(bool print_problems) {
  for (const auto& dir : plugin_dirs()) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error("--plugin-path " + dir.string() + ": no such directory");
  }
  host::Registry registry;
  registry.scan(search_path());
  if (print_problems)
    for (const auto& problem : registry.problems()) warn(problem);
  return registry;
}

bool looks_like_library(const std::string& arg) {
  std::error_code ec;
  if (fs::is_regular_file(arg, ec)) return true;
  const bool ends_so = arg.size() > 3 && arg.compare(arg.size() - 3, 3, ".so") == 0;
  return ends_so || arg.find('/') != std::string::npos || arg.find(".so:") != std::string::npos;
}

Resolved resolve_nodes(const std::string& arg) {
  Resolved out;
  if (arg.empty()) throw Error("no plugin given (expected a node id or a library file)");
  if (looks_like_library(arg)) {
    std::string file = arg, id;
    std::error_code ec;
    if (auto colon = arg.rfind(".so:"); colon != std::string::npos && !fs::exists(arg, ec)) {
      file = arg.substr(0, colon + 3);
      id = arg.substr(colon + 4);
    }
    try {
      out.library = host::Library::open(file);
    } catch (const host::LoadError& e) {
      throw Error(e.what());
    }
    for (const auto* d : out.library->descriptors())
      if (id.empty() || id == d->id) out.nodes.push_back(info_of(out.library, d));
    if (out.nodes.empty()) {
      std::vector<std::string> ids;
      for (const auto* d : out.library->descriptors()) ids.push_back(d->id);
      throw Error(file + ": has no node '" + id + "'; it provides " + joined(ids, ", "));
    }
    return out;
  }

  host::Registry registry = load_registry(false);
  if (auto info = registry.find(arg)) {
    // A duplicate of this id elsewhere matters to the user; other load problems do not.
    for (const auto& problem : registry.problems())
      if (problem.find("'" + arg + "'") != std::string::npos) warn(problem);
    out.library = nullptr;
    out.nodes.push_back(info);
    return out;
  }
  std::string message = "unknown plugin '" + arg + "'";
  auto suggestions = registry.suggest(arg);
  // Without a likely typo, a library that failed to load may be the one meant: show why.
  if (suggestions.empty())
    for (const auto& problem : registry.problems()) warn(problem);
  if (!suggestions.empty()) {
    message += " (did you mean '" + joined(suggestions, "', '") + "'?)";
  } else {
    std::vector<std::string> dirs;
    for (const auto& d : search_path()) dirs.push_back(d.string());
    message += "; searched " + (dirs.empty() ? std::string("no directories") : joined(dirs, ":")) +
               " (see 'saccade plugins', --plugin-path, SACCADE_PLUGIN_PATH)";
  }
  throw Error(message);
}

std::shared_ptr<const host::NodeInfo> resolve_node(const std::string& arg) {
  Resolved r = resolve_nodes(arg);
  if (r.nodes.size() > 1) {
    std::vector<std::string> ids;
    for (const auto& n : r.nodes) ids.push_back(n->descriptor->id);
    throw Error(arg + " provides " + std::to_string(ids.size()) + " nodes (" + joined(ids, ", ") +
                "); choose one with " + arg + ":ID");
  }
  return r.nodes.front();
}

const char* kind_name(int32_t kind) {
  switch (kind) {
    case SACCADE_KIND_SOURCE: return "source";
    case SACCADE_KIND_FILTER: return "filter";
    case SACCADE_KIND_SINK: return "sink";
    default: return "unknown";
  }
}

}  // namespace saccade::cli
