// A graph as the host runs it: nodes with checked params, and edges declared at the consumer with
// their sync policy. Produced by the config loader (config.hpp) or built in code; consumed by the
// Runner (runner.hpp). Every element remembers where in the config file it came from, so any
// later problem can still be reported as file:line:column.
// Members are only ever added (to_where, plugin_where, trigger_where, trigger_of); none has been
// renamed or removed.
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::host {

struct SourceLocation {
  std::string file;  // "" when built in code
  int line = 0;      // 1-based; 0 = unknown
  int column = 0;    // 1-based; 0 = unknown
  // "file:line:column: ", or "" when unknown.
  std::string prefix() const;
};

// One problem found in a config; message says what and, where one exists, "did you mean".
struct Diagnostic {
  SourceLocation where;
  std::string message;
  std::string str() const { return where.prefix() + message; }
};

// Thrown when a config has problems: holds every one of them.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<Diagnostic> problems);
  const std::vector<Diagnostic>& problems() const { return problems_; }

 private:
  std::vector<Diagnostic> problems_;
};

enum class Mode { replay, live };

enum class SyncPolicy {
  exact,   // a packet with the trigger's timestamp
  latest,  // the newest packet, optionally no older than max_age_ms
  window   // every packet in (trigger - span_ms, trigger]
};

struct EdgeSpec {
  std::string from_node, from_port;  // producer output
  std::string to_node, to_port;      // consumer input
  SyncPolicy sync = SyncPolicy::latest;  // ignored for the consumer's trigger input
  std::optional<double> max_age_ms;      // latest only
  double span_ms = 0;                    // window only
  int delay = 0;  // 1 = feedback edge: the consumer sees the packet on its next trigger
  // Live mode: most packets held on this edge before the oldest is dropped.
  uint32_t queue = 4;
  SourceLocation where;     // the producer reference ("node.port" text or its `from:`)
  SourceLocation to_where;  // the consumer's input port name (line 0 = same as `where`)
};

struct NodeSpec {
  std::string name;    // instance name, unique in the graph
  std::string plugin;  // node id
  std::shared_ptr<const NodeInfo> info;
  ParamValues params;  // checked, defaults filled, paths resolved
  std::string trigger;  // input port that fires the node; "" = first required input
  SourceLocation where;          // the node's name
  SourceLocation plugin_where;   // its `plugin:` value (line 0 = same as `where`)
  SourceLocation trigger_where;  // its `trigger:` value (line 0 = same as `where`)
};

struct GraphSpec {
  std::string name;
  Mode mode = Mode::replay;
  uint32_t threads = 1;
  std::filesystem::path file;      // the config file, if any
  std::filesystem::path base_dir;  // relative paths resolve here
  std::vector<std::filesystem::path> plugin_path;
  std::vector<NodeSpec> nodes;
  std::vector<EdgeSpec> edges;

  const NodeSpec* node(const std::string& name) const;
};

// Structural checks of a graph (also run by the config loader): every edge's nodes and ports
// exist with the right direction, types match, image formats overlap, required inputs are
// connected, each input has at most one edge, triggers are valid inputs, and every cycle passes
// through an edge with delay >= 1. Returns every problem found.
std::vector<Diagnostic> check_graph(const GraphSpec& graph);

// The input port that fires `node`: its `trigger` if set, else its first required input, else
// its first connected input (declaration order); "" for a node without inputs.
std::string trigger_of(const GraphSpec& graph, const NodeSpec& node);

}  // namespace saccade::host
