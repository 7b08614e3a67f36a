// The graph runner: instantiates every node of a GraphSpec on one shared PacketFactory, wires
// the edges, and schedules the nodes in replay mode (sources stepped in timestamp order,
// lossless, outputs independent of the thread count) or live mode (one thread per source,
// bounded queues dropping the oldest packet). Measures every node. The rules are in
// docs/scheduling.md. This is also the embedding API: build or load a GraphSpec, register
// on_output callbacks, run().
#pragma once

#include <saccade/host/graph.hpp>
#include <saccade/host/runtime.hpp>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace saccade::host {

// Where a run stands; given to RunOptions::progress about 10 times a second.
struct RunProgress {
  uint64_t frames = 0;        // source ticks released so far
  uint64_t total_frames = 0;  // RunOptions::max_frames, 0 = unknown
  double elapsed_s = 0;
};

struct RunOptions {
  std::optional<uint32_t> threads;  // overrides GraphSpec::threads; at least 1
  std::optional<Mode> mode;         // overrides GraphSpec::mode
  // Stop after this many source ticks (packets released by sources, all sources together);
  // 0 = until every source ends or request_stop().
  uint64_t max_frames = 0;
  // When set, the relative path params of sink nodes are taken relative to this directory
  // (created if missing) instead of the config file's directory.
  std::filesystem::path out_dir;
  std::function<void(const RunProgress&)> progress;  // called from the thread inside run()
  LogSink log;                                        // node log lines; default: stderr
};

// The measurements of one run.
struct NodeProfile {
  std::string name, plugin;
  uint64_t calls = 0;     // process calls
  uint64_t skipped = 0;   // triggers ignored because a required input had nothing
  double mean_ns = 0;     // mean process latency
  double p95_ns = 0;      // 95th percentile, to about 5%
  double share = 0;       // this node's part of the time all nodes spent in process, 0..1
  uint64_t drops = 0;     // packets dropped on this node's input edges
  uint64_t total_ns = 0;  // time spent in process (fast nodes: estimated from sampled calls)
  // The node's saccade.ext.counters/1 values when profile() was called (empty without them).
  std::vector<NodeInstance::CounterValue> counters;
};

struct EdgeProfile {
  std::string from, to;  // "node.port"
  uint64_t delivered = 0;  // packets pushed onto the edge
  uint64_t drops = 0;      // live mode: oldest packets evicted from a full queue, never seen
};

struct RunProfile {
  std::vector<NodeProfile> nodes;  // graph order
  std::vector<EdgeProfile> edges;  // graph order
  uint64_t frames = 0;             // source ticks
  double wall_s = 0;               // duration of run()
  bool stopped = false;            // ended by request_stop() (or max_frames), not end of stream
};

// Thrown by the Runner's constructor when the graph cannot be run (unknown node, port, bad
// trigger, ...); what() names the node and port.
class GraphError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Building a graph in code. add_node checks every param value against the descriptor (throws
// GraphError with the param's message, or "unknown plugin" with suggestions); add_edge takes
// "node.port" names (checked when the Runner is built) and returns the edge for its sync
// settings.
NodeSpec& add_node(GraphSpec& graph, const Registry& registry, const std::string& name,
                   const std::string& plugin, const std::map<std::string, std::string>& params = {});
EdgeSpec& add_edge(GraphSpec& graph, const std::string& from, const std::string& to);

class Runner {
 public:
  // Creates every node instance (create is called here; a failure throws NodeError naming the
  // node). Throws GraphError for a graph that cannot be scheduled.
  Runner(GraphSpec graph, RunOptions options = {});
  ~Runner();
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  // Calls `callback` with every packet the output "node.port" produces, on the thread that ran
  // the node, right after its process call. Call before run(). Throws GraphError for an unknown
  // node or port.
  void on_output(const std::string& node_port, std::function<void(const PacketRef&)> callback);

  // Starts every node, runs until every source has ended, max_frames or request_stop(), then
  // lets the frames in flight finish and stops every node (sinks flush in stop). A node error
  // ends the run the same way and is rethrown afterwards (NodeError, "<node>: ... failed: ...").
  // May be called again for another run of the same instances (they are reset first).
  void run();

  // Asks run() to end: sources are no longer stepped, frames in flight finish. Only sets a
  // lock-free atomic flag: safe from a signal handler and from any thread.
  void request_stop() noexcept;

  // Measurements of the last (or current) run.
  RunProfile profile() const;

  // The pools every node allocates from (counters for tests).
  const PacketFactory& packets() const;

  Mode mode() const;
  uint32_t threads() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace saccade::host
