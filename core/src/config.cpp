// The YAML config loader: parses a graph file (schema in docs/config.md) with yaml-cpp, checks
// every key, plugin id, param and edge against the plugin registry, applies --set overrides,
// resolves relative paths against the config's directory, and runs the structural graph check.
// Problems are collected, never thrown one by one: the ConfigError holds all of them, sorted by
// position, each with file:line:column (yaml-cpp marks are 0-based; we report 1-based).
#include <saccade/host/config.hpp>

#include "graph_check.hpp"

#include <saccade/host/params.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace saccade::host {

namespace {

namespace fs = std::filesystem;
using detail::did_you_mean;

const std::vector<std::string> kTopKeys = {"saccade", "name",        "mode",
                                           "threads", "plugin_path", "nodes"};
const std::vector<std::string> kNodeKeys = {"plugin", "params", "inputs", "trigger"};
const std::vector<std::string> kInputKeys = {"from",    "sync",  "max_age_ms",
                                             "span_ms", "delay", "queue"};

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

bool parse_int(const std::string& text, int64_t& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parse_number(const std::string& text, double& out) {
  std::string t = trim(text);
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(out);
}

// Node names appear in "node.port" references and in Graphviz ids.
bool valid_node_name(const std::string& name) {
  if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
    return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) return false;
  return true;
}

const char* kind_of(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Null: return "nothing";
    default: return "a single value";
  }
}

const saccade_param_desc_t* param_desc(const NodeInfo& info, const std::string& name) {
  const auto& d = *info.descriptor;
  for (uint32_t i = 0; d.params && i < d.param_count; ++i)
    if (d.params[i]->name && name == d.params[i]->name) return d.params[i];
  return nullptr;
}

struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
};

class Loader {
 public:
  Loader(std::string file_name, fs::path base_dir, const LoadOptions& opts)
      : file_(std::move(file_name)), base_dir_(std::move(base_dir)), opts_(opts) {}

  LoadedConfig load(const std::string& text) {
    LoadedConfig result;
    GraphSpec& g = result.graph;
    g.base_dir = base_dir_;
    g.name = fs::path(file_).stem().string();

    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      SourceLocation where{file_, e.mark.is_null() ? 0 : e.mark.line + 1,
                           e.mark.is_null() ? 0 : e.mark.column + 1};
      throw ConfigError({{where, "malformed YAML: " + e.msg}});
    }
    if (!root.IsMap()) {
      error(SourceLocation{file_, 1, 1},
            root.IsNull() ? "the config is empty; it needs at least 'saccade: 1' and 'nodes'"
                          : std::string("the config must be a map of keys (saccade, name, mode, "
                                        "threads, plugin_path, nodes), not ") +
                                kind_of(root));
      throw ConfigError(problems_);
    }

    // std::optional: assigning a YAML::Node that already refers to one rebinds the tree.
    std::optional<YAML::Node> nodes_node;
    bool have_version = false;
    for (const Entry& e : entries(root, "the config")) {
      if (e.key == "saccade") {
        have_version = true;
        int64_t version = 0;
        std::string text_value;
        if (scalar(e.value, "saccade (the schema version)", text_value)) {
          if (!parse_int(text_value, version))
            error(e.value, "saccade: '" + text_value + "' is not a schema version; use 'saccade: 1'");
          else if (version != 1)
            error(e.value, "schema version " + std::to_string(version) +
                               " is not supported (this host reads version 1)");
        }
      } else if (e.key == "name") {
        std::string name;
        if (scalar(e.value, "name", name)) g.name = name;
      } else if (e.key == "mode") {
        std::string mode;
        if (scalar(e.value, "mode", mode)) {
          if (mode == "replay")
            g.mode = Mode::replay;
          else if (mode == "live")
            g.mode = Mode::live;
          else
            error(e.value, "mode '" + mode + "' is not one of: replay, live" +
                               did_you_mean(mode, {"replay", "live"}));
        }
      } else if (e.key == "threads") {
        std::string t;
        int64_t n = 0;
        if (scalar(e.value, "threads", t)) {
          if (!parse_int(t, n) || n < 1 || n > 1024)
            error(e.value, "threads '" + t + "' must be an integer from 1 to 1024");
          else
            g.threads = static_cast<uint32_t>(n);
        }
      } else if (e.key == "plugin_path") {
        read_plugin_path(e.value, g);
      } else if (e.key == "nodes") {
        nodes_node.emplace(e.value);
      } else {
        error(e.key_node, "unknown key '" + e.key + "'" + did_you_mean(e.key, kTopKeys) +
                              "; top-level keys are: saccade, name, mode, threads, "
                              "plugin_path, nodes");
      }
    }
    if (!have_version)
      error(SourceLocation{file_, 1, 1},
            "missing 'saccade: 1' (the schema version) at the top level");

    // The registry: given, or scanned from the command line's dirs, the config's plugin_path,
    // SACCADE_PLUGIN_PATH, the build tree and the install prefix.
    if (opts_.registry) {
      registry_ = opts_.registry;
    } else {
      registry_ = std::make_shared<Registry>();
      std::vector<fs::path> dirs = opts_.extra_plugin_dirs;
      dirs.insert(dirs.end(), g.plugin_path.begin(), g.plugin_path.end());
      registry_->scan(Registry::default_search_path(dirs));
    }
    result.registry = registry_;

    if (!nodes_node) {
      error(SourceLocation{file_, 1, 1}, "missing 'nodes' (the map of node name to node)");
    } else if (nodes_node->IsNull() || (nodes_node->IsMap() && nodes_node->size() == 0)) {
      error(*nodes_node, "'nodes' is empty; a graph needs at least one node");
    } else if (!nodes_node->IsMap()) {
      error(*nodes_node, std::string("'nodes' must be a map of node name to node, not ") +
                             kind_of(*nodes_node));
    } else {
      for (const Entry& e : entries(*nodes_node, "nodes")) read_node(e, g);
    }

    apply_overrides(g);
    for (NodeSpec& n : g.nodes) {
      if (!n.info) continue;
      for (const std::string& missing : n.params.missing_required()) {
        const saccade_param_desc_t* p = param_desc(*n.info, missing);
        error(n.where, "node '" + n.name + "' (" + n.plugin + "): missing required param '" +
                           missing + "' (" + ParamValues::type_name(p ? p->type : 0) + ")");
      }
      n.params.resolve_paths(base_dir_);
    }

    for (Diagnostic& d : detail::check_graph_impl(g, false)) problems_.push_back(std::move(d));
    if (!problems_.empty()) {
      std::stable_sort(problems_.begin(), problems_.end(),
                       [](const Diagnostic& a, const Diagnostic& b) {
                         const int la = a.where.line > 0 ? a.where.line : 1 << 30;
                         const int lb = b.where.line > 0 ? b.where.line : 1 << 30;
                         if (la != lb) return la < lb;
                         return a.where.column < b.where.column;
                       });
      throw ConfigError(problems_);
    }
    return result;
  }

 private:
  SourceLocation at(const YAML::Node& n) const {
    const YAML::Mark m = n.Mark();
    if (m.is_null()) return {file_, 0, 0};
    return {file_, m.line + 1, m.column + 1};
  }
  void error(const SourceLocation& where, std::string message) {
    problems_.push_back({where, std::move(message)});
  }
  void error(const YAML::Node& where, std::string message) { error(at(where), std::move(message)); }

  // The entries of a map in file order; duplicate and non-scalar keys are reported and dropped
  // (yaml-cpp keeps duplicates, and a lookup would silently see only the first).
  std::vector<Entry> entries(const YAML::Node& map, const std::string& what) {
    std::vector<Entry> out;
    std::map<std::string, YAML::Node> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;
      if (!key.IsScalar()) {
        error(key, "a key in " + what + " must be a name, not " + kind_of(key));
        continue;
      }
      const std::string name = key.Scalar();
      auto [first, inserted] = seen.emplace(name, key);
      if (!inserted) {
        error(key, "duplicate key '" + name + "' in " + what + " (first given at line " +
                       std::to_string(at(first->second).line) + ")");
        continue;
      }
      out.push_back({name, key, it->second});
    }
    return out;
  }

  // The text of a scalar; reports and returns false for a list, map or nothing.
  bool scalar(const YAML::Node& n, const std::string& what, std::string& out) {
    if (n.IsScalar()) {
      out = n.Scalar();
      return true;
    }
    if (n.IsNull())
      error(n, what + " has no value");
    else
      error(n, what + " must be a single value, not " + kind_of(n));
    return false;
  }

  void read_plugin_path(const YAML::Node& v, GraphSpec& g) {
    if (v.IsNull()) return;
    if (!v.IsSequence()) {
      error(v, std::string("plugin_path must be a list of directories, not ") + kind_of(v));
      return;
    }
    for (const YAML::Node& item : v) {
      std::string dir;
      if (!scalar(item, "a plugin_path entry", dir)) continue;
      fs::path p(dir);
      if (p.is_relative()) p = (base_dir_ / p).lexically_normal();
      std::error_code ec;
      if (!fs::is_directory(p, ec))
        error(item, "plugin_path: '" + dir + "' is not a directory (looked for " + p.string() +
                        ")");
      else
        g.plugin_path.push_back(p);
    }
  }

  void read_node(const Entry& entry, GraphSpec& g) {
    NodeSpec n;
    n.name = entry.key;
    n.where = at(entry.key_node);
    if (!valid_node_name(n.name)) {
      error(entry.key_node, "node name '" + n.name +
                                "' must start with a letter or '_' and contain only letters, "
                                "digits, '_' and '-'");
      return;
    }
    if (entry.value.IsNull()) {
      error(entry.key_node, "node '" + n.name + "' is empty; it needs at least 'plugin: ID'");
      return;
    }
    if (!entry.value.IsMap()) {
      error(entry.value, "node '" + n.name + "' must be a map (plugin, params, inputs, trigger), not " +
                             kind_of(entry.value));
      return;
    }
    const std::vector<Entry> keys = entries(entry.value, "node '" + n.name + "'");
    bool have_plugin = false;
    for (const Entry& e : keys) {
      if (e.key == "plugin") {
        have_plugin = true;
        n.plugin_where = at(e.value);
        if (!scalar(e.value, "node '" + n.name + "': plugin", n.plugin)) continue;
        n.info = registry_->find(n.plugin);
        if (!n.info) {
          const auto close = registry_->suggest(n.plugin);
          std::string message = "node '" + n.name + "': unknown plugin '" + n.plugin + "'" +
                                (close.empty() ? "; see 'saccade plugins' for the known ones"
                                               : " (did you mean '" + close.front() + "'?)");
          // A library refused by the loader (another ABI, a bad descriptor) looks like an
          // unknown plugin from here.
          if (const size_t refused = registry_->problems().size(); refused > 0)
            message += "; " + std::to_string(refused) + " problem" + (refused == 1 ? "" : "s") +
                       " loading plugin libraries (see 'saccade plugins')";
          error(e.value, message);
        } else {
          n.params = ParamValues(*n.info->descriptor);
        }
      } else if (e.key == "trigger") {
        n.trigger_where = at(e.value);
        scalar(e.value, "node '" + n.name + "': trigger", n.trigger);
      } else if (e.key == "params" || e.key == "inputs") {
        // Read once the plugin is known (any key order).
      } else {
        error(e.key_node, "node '" + n.name + "': unknown key '" + e.key + "'" +
                              did_you_mean(e.key, kNodeKeys) +
                              "; node keys are: plugin, params, inputs, trigger");
      }
    }
    if (!have_plugin) error(entry.key_node, "node '" + n.name + "' has no 'plugin: ID'");
    for (const Entry& e : keys) {
      if (e.key == "params") read_params(e.value, n);
      if (e.key == "inputs") read_inputs(e.value, n, g);
    }
    g.nodes.push_back(std::move(n));
  }

  void read_params(const YAML::Node& v, NodeSpec& n) {
    const std::string who = "node '" + n.name + "': ";
    if (v.IsNull()) return;
    if (!v.IsMap()) {
      error(v, who + "params must be a map of param name to value, not " + kind_of(v));
      return;
    }
    for (const Entry& e : entries(v, "params of node '" + n.name + "'")) {
      if (!n.info) continue;  // unknown plugin: already reported, nothing to check against
      const saccade_param_desc_t* p = param_desc(*n.info, e.key);
      if (!p) {
        error(e.key_node, who + n.params.set(e.key, ""));  // "unknown param ... did you mean"
        continue;
      }
      std::string text;
      if (e.value.IsSequence()) {
        if (p->type != SACCADE_PARAM_FLOAT_LIST) {
          error(e.value, who + "param '" + e.key + "' is a " +
                             ParamValues::type_name(p->type) + ", not a list");
          continue;
        }
        bool ok = true;
        for (const YAML::Node& item : e.value) {
          if (!item.IsScalar()) {
            error(item, who + "param '" + e.key + "': list elements must be numbers, not " +
                            kind_of(item));
            ok = false;
            break;
          }
          if (item.Scalar().find(',') != std::string::npos) {
            error(item, who + "param '" + e.key + "': '" + item.Scalar() + "' is not a number");
            ok = false;
            break;
          }
          text += (text.empty() ? "" : ", ") + item.Scalar();
        }
        if (!ok) continue;
        text = "[" + text + "]";
      } else if (e.value.IsNull()) {
        error(e.key_node, who + "param '" + e.key + "' has no value");
        continue;
      } else if (!e.value.IsScalar()) {
        error(e.value, who + "param '" + e.key + "' is a " + ParamValues::type_name(p->type) +
                           ", not " + kind_of(e.value));
        continue;
      } else {
        text = e.value.Scalar();
      }
      if (std::string why = n.params.set(e.key, text); !why.empty()) error(e.value, who + why);
    }
  }

  void read_inputs(const YAML::Node& v, NodeSpec& n, GraphSpec& g) {
    const std::string who = "node '" + n.name + "': ";
    if (v.IsNull()) return;
    if (!v.IsMap()) {
      error(v, who + "inputs must be a map of input port to 'node.port', not " + kind_of(v));
      return;
    }
    for (const Entry& e : entries(v, "inputs of node '" + n.name + "'")) {
      const std::string in = who + "input '" + e.key + "': ";
      EdgeSpec edge;
      edge.to_node = n.name;
      edge.to_port = e.key;
      edge.to_where = at(e.key_node);
      std::optional<YAML::Node> from, sync_node, max_age_node, span_node;
      if (e.value.IsMap()) {
        bool sync_given = false;
        for (const Entry& o : entries(e.value, "input '" + e.key + "' of node '" + n.name + "'")) {
          std::string t;
          if (o.key == "from") {
            from.emplace(o.value);
          } else if (o.key == "sync") {
            if (!scalar(o.value, in + "sync", t)) continue;
            sync_node.emplace(o.value);
            sync_given = true;
            if (t == "exact") edge.sync = SyncPolicy::exact;
            else if (t == "latest") edge.sync = SyncPolicy::latest;
            else if (t == "window") edge.sync = SyncPolicy::window;
            else {
              error(o.value, in + "sync '" + t + "' is not one of: exact, latest, window" +
                                 did_you_mean(t, {"exact", "latest", "window"}));
              sync_given = false;
            }
          } else if (o.key == "max_age_ms" || o.key == "span_ms") {
            if (!scalar(o.value, in + o.key, t)) continue;
            double ms = 0;
            if (!parse_number(t, ms) || ms <= 0) {
              error(o.value, in + o.key + " '" + t + "' must be a positive number of milliseconds");
              continue;
            }
            if (o.key == "max_age_ms") {
              edge.max_age_ms = ms;
              max_age_node.emplace(o.key_node);
            } else {
              edge.span_ms = ms;
              span_node.emplace(o.key_node);
            }
          } else if (o.key == "delay") {
            int64_t d = 0;
            if (!scalar(o.value, in + "delay", t)) continue;
            if (!parse_int(t, d) || d < 0 || d > 1)
              error(o.value, in + "delay '" + t + "' must be 0 or 1 (1 = the previous tick's packet)");
            else
              edge.delay = static_cast<int>(d);
          } else if (o.key == "queue") {
            int64_t q = 0;
            if (!scalar(o.value, in + "queue", t)) continue;
            if (!parse_int(t, q) || q < 1 || q > 65536)
              error(o.value, in + "queue '" + t + "' must be an integer from 1 to 65536");
            else
              edge.queue = static_cast<uint32_t>(q);
          } else {
            error(o.key_node, in + "unknown key '" + o.key + "'" + did_you_mean(o.key, kInputKeys) +
                                  "; input keys are: from, sync, max_age_ms, span_ms, delay, queue");
          }
        }
        // Options that do not fit the policy are reported here, where their position is known,
        // and dropped so that the graph check does not report them again.
        const char* policy = edge.sync == SyncPolicy::exact    ? "exact"
                             : edge.sync == SyncPolicy::latest ? "latest"
                                                               : "window";
        if (edge.max_age_ms && edge.sync != SyncPolicy::latest) {
          error(*max_age_node, in + "max_age_ms applies only to sync: latest (this input has sync: " +
                                  policy + ")");
          edge.max_age_ms.reset();
        }
        if (span_node && edge.sync != SyncPolicy::window) {
          error(*span_node, in + "span_ms applies only to sync: window (this input has sync: " +
                               policy + (sync_given ? "" : " by default") + ")");
          edge.span_ms = 0;
        }
        if (edge.sync == SyncPolicy::window && edge.span_ms <= 0) {
          error(*sync_node, in + "sync: window needs span_ms (the window length in ms)");
          edge.sync = SyncPolicy::latest;
        }
        if (!from) {
          error(e.key_node, in + "needs 'from: node.port'");
          continue;
        }
      } else {
        from.emplace(e.value);
      }
      std::string ref;
      if (!scalar(*from, in + "the producer ('node.port')", ref)) continue;
      edge.where = at(*from);
      const size_t dot = ref.find('.');
      if (dot == std::string::npos || dot == 0 || dot + 1 == ref.size()) {
        error(*from, in + "'" + ref + "' is not 'node.port' (an output of another node)");
        continue;
      }
      edge.from_node = ref.substr(0, dot);
      edge.from_port = ref.substr(dot + 1);
      g.edges.push_back(std::move(edge));
    }
  }

  void apply_overrides(GraphSpec& g) {
    std::vector<std::string> names;
    for (const auto& n : g.nodes) names.push_back(n.name);
    for (const std::string& arg : opts_.set_overrides) {
      const std::string who = "--set '" + arg + "': ";
      const size_t eq = arg.find('=');
      const size_t dot = arg.find('.');
      if (eq == std::string::npos || dot == std::string::npos || dot > eq || dot == 0 ||
          dot + 1 == eq) {
        error(SourceLocation{}, who + "expected node.param=value");
        continue;
      }
      const std::string node = arg.substr(0, dot);
      const std::string param = arg.substr(dot + 1, eq - dot - 1);
      std::string value = arg.substr(eq + 1);
      NodeSpec* target = nullptr;
      for (auto& n : g.nodes)
        if (n.name == node) target = &n;
      if (!target) {
        error(SourceLocation{}, who + "unknown node '" + node + "'" + did_you_mean(node, names));
        continue;
      }
      if (!target->info) continue;  // unknown plugin: already reported
      // A path typed on the command line is relative to where the command runs.
      const saccade_param_desc_t* p = param_desc(*target->info, param);
      if (p && p->type == SACCADE_PARAM_PATH && !value.empty() && fs::path(value).is_relative())
        value = fs::absolute(value).lexically_normal().string();
      if (std::string why = target->params.set(param, value); !why.empty())
        error(SourceLocation{}, who + "node '" + node + "': " + why);
    }
  }

  std::string file_;
  fs::path base_dir_;
  const LoadOptions& opts_;
  std::shared_ptr<Registry> registry_;
  std::vector<Diagnostic> problems_;
};

}  // namespace

LoadedConfig load_config_string(const std::string& yaml, const std::string& file_name,
                                const fs::path& base_dir, const LoadOptions& opts) {
  return Loader(file_name, base_dir, opts).load(yaml);
}

LoadedConfig load_config(const fs::path& file, const LoadOptions& opts) {
  std::error_code dir_ec;
  if (fs::is_directory(file, dir_ec))  // an ifstream opens a directory and reads nothing
    throw ConfigError({{SourceLocation{file.string(), 0, 0},
                        "is a directory; give the config file (a .yaml) inside it"}});
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::error_code ec;
    const bool exists = fs::exists(file, ec);
    throw ConfigError({{SourceLocation{file.string(), 0, 0},
                        exists ? "cannot read the config file" : "no such config file"}});
  }
  std::ostringstream text;
  text << in.rdbuf();
  std::error_code ec;
  fs::path absolute = fs::absolute(file, ec);
  if (ec) absolute = file;
  LoadedConfig loaded =
      load_config_string(text.str(), file.string(), absolute.lexically_normal().parent_path(), opts);
  loaded.graph.file = absolute.lexically_normal();
  return loaded;
}

}  // namespace saccade::host
