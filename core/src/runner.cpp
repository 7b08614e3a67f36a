// The graph runner: builds node instances and edges from a GraphSpec, then schedules them.
// Replay mode releases the source packets with the smallest timestamp as one tick and runs
// everything downstream of them (a node after all of its upstream nodes) before the next tick;
// live mode gives each source a thread and every edge a bounded queue. The rules, and why they
// make replay independent of the thread count, are in docs/scheduling.md.
#include "runner_detail.hpp"

#include <saccade/host/runner.hpp>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace saccade::host {

namespace {

using detail::LatencyHistogram;
using detail::PacketRing;

int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

struct RunnerEdge {
  EdgeSpec spec;
  size_t from = 0, to = 0;          // node indices
  uint32_t from_port = 0, to_port = 0;
  bool trigger = false;   // the consumer's trigger input
  bool delayed = false;   // replay: visible only from the next tick (delay, or into a source)
  bool keep_newest_only = false;  // latest: older packets are of no use
  int64_t max_age_ns = -1;
  int64_t span_ns = 0;
  size_t capacity = 0;   // live: queue bound
  PacketRing buffer;     // what the consumer can see
  PacketRing pending;    // replay, delayed edges: pushed this tick
  uint64_t delivered = 0, drops = 0;
};

struct RunnerNode {
  size_t index = 0;  // in Runner::Impl::nodes
  const NodeSpec* spec = nullptr;
  std::unique_ptr<NodeInstance> instance;
  bool is_source = false;
  int trigger = -1;  // input port index
  std::vector<RunnerEdge*> in_edges;               // per input port, nullptr = unconnected
  std::vector<bool> required;                      // per input port
  std::vector<std::vector<RunnerEdge*>> out_edges;  // per output port
  std::vector<std::vector<std::function<void(const PacketRef&)>>> callbacks;  // per output
  std::vector<uint64_t> seq;                       // per output port
  std::vector<size_t> successors;  // distinct nodes fed through non-delayed edges
  uint32_t indegree = 0;           // distinct non-source nodes feeding it without delay
  std::mutex* serial = nullptr;    // SACCADE_NODE_SERIAL_INSTANCES: one per plugin

  // Reused on every call.
  std::vector<std::vector<PacketRef>> inputs;
  std::vector<PacketRef> outputs;

  // Measurements (written only by the thread running the node).
  uint64_t calls = 0, skipped = 0;
  uint64_t timed_calls = 0, timed_ns = 0;  // the calls whose latency was measured
  bool time_every_call = true;
  LatencyHistogram latency;
  // Total time of all calls, estimated from the timed ones.
  uint64_t total_ns() const {
    return timed_calls ? uint64_t(double(timed_ns) * double(calls) / double(timed_calls)) : 0;
  }

  // Replay.
  uint32_t waiting = 0;  // upstream nodes of this tick not yet evaluated
  bool ended = false;    // sources: end of stream
  bool has_next = false;  // sources: a pulled packet set waits in `next`
  int64_t next_ts = 0;
  std::vector<PacketRef> next;

  // Live.
  std::mutex mutex;  // guards in_edges' buffers and `scheduled`
  bool scheduled = false;
};

struct Runner::Impl {
  GraphSpec graph;
  RunOptions options;
  Mode mode = Mode::replay;
  uint32_t threads = 1;
  std::shared_ptr<PacketFactory> packets = std::make_shared<PacketFactory>();
  std::vector<std::unique_ptr<RunnerNode>> nodes;
  std::vector<std::unique_ptr<RunnerEdge>> edges;
  std::vector<size_t> sources, order;  // order: non-source nodes, topological
  std::map<std::string, std::unique_ptr<std::mutex>> serial_mutexes;

  std::atomic<bool> stop_requested{false};
  std::atomic<int64_t> replay_clock{0};
  std::atomic<uint64_t> frames{0};
  uint64_t runs = 0;
  double wall_s = 0;
  bool stopped = false;

  std::mutex error_mutex;
  std::exception_ptr first_error;
  std::atomic<bool> failed{false};

  void fail(std::exception_ptr e) {
    std::lock_guard lock(error_mutex);
    if (!first_error) first_error = e;
    failed = true;
  }
  bool should_stop() const {
    return stop_requested.load(std::memory_order_relaxed) || failed.load(std::memory_order_relaxed) ||
           (options.max_frames && frames.load(std::memory_order_relaxed) >= options.max_frames);
  }

  void build();
  void rebase_sink_paths(NodeSpec& spec) const;

  // Inputs of `n` for a call at time `t` whose trigger packet is `trigger_packet` (none for a
  // source). Returns false when a required input has nothing (the node does not fire).
  bool gather(RunnerNode& n, PacketRef* trigger_packet, int64_t t);
  // Calls process and hands the outputs on. Returns the status.
  saccade_status_t call(RunnerNode& n, int64_t t);
  void deliver(RunnerNode& n);
  void push(RunnerEdge& e, const PacketRef& p);

  // Replay.
  void run_replay();
  void pull(RunnerNode& source);
  void evaluate(RunnerNode& n);
  void run_tick_serial();
  void run_tick_parallel();
  void commit_delayed();

  // Parallel replay tick state.
  std::mutex tick_mutex;
  std::condition_variable tick_cv, tick_done_cv;
  std::vector<size_t> ready;  // stack, capacity = node count
  size_t evaluated = 0;
  uint64_t tick_id = 0;
  bool pool_quit = false;
  std::vector<std::thread> workers;
  void replay_worker();
  bool take_ready(size_t& index);
  void finish_evaluation(size_t index);

  // Live.
  void run_live();
  void live_source(RunnerNode& n);
  void live_worker();
  void schedule(RunnerNode& n);
  std::mutex live_mutex;
  std::condition_variable live_cv, live_idle_cv;
  std::vector<size_t> live_ready;  // ring of node indices
  size_t live_head = 0, live_size = 0;
  size_t busy = 0;                 // nodes scheduled or running
  size_t sources_running = 0;
  bool live_quit = false;

  void progress_tick(int64_t start_ns, int64_t& last_report_ns, bool force = false);
};

// ---------------------------------------------------------------------------------------------
// Construction

void Runner::Impl::rebase_sink_paths(NodeSpec& spec) const {
  const saccade_node_descriptor_t& d = *spec.info->descriptor;
  if (d.kind != SACCADE_KIND_SINK || options.out_dir.empty()) return;
  namespace fs = std::filesystem;
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const saccade_param_desc_t& p = *d.params[i];
    if (p.type != SACCADE_PARAM_PATH || !spec.params.is_set(p.name)) continue;
    const saccade_value_t* v = spec.params.get(p.name);
    if (!v || !v->s || !*v->s) continue;
    fs::path path(v->s);
    fs::path relative;
    if (path.is_relative()) {
      relative = path;
    } else if (!graph.base_dir.empty()) {
      // The loader has already joined relative paths to the config's directory.
      const fs::path rel = path.lexically_normal().lexically_relative(graph.base_dir.lexically_normal());
      if (rel.empty() || *rel.begin() == "..") continue;
      relative = rel;
    } else {
      continue;
    }
    const fs::path rebased = (options.out_dir / relative).lexically_normal();
    std::error_code ec;
    fs::create_directories(rebased.parent_path(), ec);
    const std::string problem = spec.params.set(p.name, rebased.string());
    if (!problem.empty()) throw GraphError("node '" + spec.name + "': --out: " + problem);
  }
}

void Runner::Impl::build() {
  mode = options.mode.value_or(graph.mode);
  threads = std::max<uint32_t>(1, options.threads.value_or(graph.threads));
  if (!options.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(options.out_dir, ec);
    if (ec)
      throw GraphError("cannot create the output directory '" + options.out_dir.string() +
                       "': " + ec.message());
  }

  std::map<std::string, size_t> index;
  for (NodeSpec& spec : graph.nodes) {
    if (!spec.info || !spec.info->descriptor)
      throw GraphError("node '" + spec.name + "': no plugin loaded for '" + spec.plugin + "'");
    if (!index.emplace(spec.name, nodes.size()).second)
      throw GraphError("node '" + spec.name + "' is defined twice");
    rebase_sink_paths(spec);
    auto n = std::make_unique<RunnerNode>();
    n->spec = &spec;
    n->index = nodes.size();
    nodes.push_back(std::move(n));
  }

  // Instances; node order, so a failing create names the first node it happens to.
  for (auto& n : nodes) {
    InstanceOptions io;
    io.name = n->spec->name;
    io.base_dir = graph.base_dir.string();
    io.log = options.log;
    io.threads = threads;
    if (mode == Mode::replay) io.clock = [this] { return replay_clock.load(std::memory_order_relaxed); };
    n->instance = std::make_unique<NodeInstance>(n->spec->info, n->spec->params.c_values(), packets,
                                                 std::move(io));
    const saccade_node_descriptor_t& d = n->instance->descriptor();
    const size_t ins = n->instance->inputs().size(), outs = n->instance->outputs().size();
    n->in_edges.assign(ins, nullptr);
    n->required.resize(ins);
    for (size_t i = 0; i < ins; ++i)
      n->required[i] = !(n->instance->inputs()[i]->flags & SACCADE_PORT_OPTIONAL);
    n->out_edges.resize(outs);
    n->callbacks.resize(outs);
    n->seq.assign(outs, 0);
    n->inputs.resize(ins);
    n->outputs.resize(outs);
    if (d.flags & SACCADE_NODE_SERIAL_INSTANCES) {
      auto& m = serial_mutexes[d.id];
      if (!m) m = std::make_unique<std::mutex>();
      n->serial = m.get();
    }
  }

  auto port_index = [](const std::vector<const saccade_port_desc_t*>& ports, const std::string& name) {
    for (size_t i = 0; i < ports.size(); ++i)
      if (name == ports[i]->name) return int(i);
    return -1;
  };
  auto port_names = [](const std::vector<const saccade_port_desc_t*>& ports) {
    std::string s;
    for (const auto* p : ports) s += (s.empty() ? "" : ", ") + std::string(p->name);
    return s.empty() ? std::string("none") : s;
  };

  // A source is a node of kind source, one whose every connected input comes through a delay
  // edge (a driver steered by feedback), or a node flagged SACCADE_NODE_STEPPED with no input
  // connected without delay: the runner steps it rather than triggers it.
  for (auto& n : nodes) {
    bool delayed_input = false, undelayed_input = false;
    for (const EdgeSpec& spec : graph.edges)
      if (spec.to_node == n->spec->name) (spec.delay == 0 ? undelayed_input : delayed_input) = true;
    const saccade_node_descriptor_t& d = n->instance->descriptor();
    n->is_source = d.kind == SACCADE_KIND_SOURCE || (delayed_input && !undelayed_input) ||
                   ((d.flags & SACCADE_NODE_STEPPED) && !undelayed_input);
  }

  for (const EdgeSpec& spec : graph.edges) {
    const std::string what = "edge " + spec.from_node + "." + spec.from_port + " -> " + spec.to_node +
                             "." + spec.to_port + ": ";
    auto from = index.find(spec.from_node), to = index.find(spec.to_node);
    if (from == index.end()) throw GraphError(what + "no node '" + spec.from_node + "'");
    if (to == index.end()) throw GraphError(what + "no node '" + spec.to_node + "'");
    RunnerNode& producer = *nodes[from->second];
    RunnerNode& consumer = *nodes[to->second];
    const int out = port_index(producer.instance->outputs(), spec.from_port);
    const int in = port_index(consumer.instance->inputs(), spec.to_port);
    if (out < 0)
      throw GraphError(what + "'" + spec.from_node + "' has no output '" + spec.from_port +
                       "' (outputs: " + port_names(producer.instance->outputs()) + ")");
    if (in < 0)
      throw GraphError(what + "'" + spec.to_node + "' has no input '" + spec.to_port +
                       "' (inputs: " + port_names(consumer.instance->inputs()) + ")");
    if (std::strcmp(producer.instance->outputs()[out]->type, consumer.instance->inputs()[in]->type) != 0)
      throw GraphError(what + "type " + producer.instance->outputs()[out]->type + " into an input of type " +
                       consumer.instance->inputs()[in]->type);
    if (consumer.in_edges[in]) throw GraphError(what + "input '" + spec.to_port + "' already has an edge");
    if (spec.delay < 0 || spec.delay > 1) throw GraphError(what + "delay must be 0 or 1");
    if (spec.sync == SyncPolicy::window && !(spec.span_ms > 0))
      throw GraphError(what + "sync window needs span_ms > 0");
    auto e = std::make_unique<RunnerEdge>();
    e->spec = spec;
    e->from = from->second;
    e->to = to->second;
    e->from_port = uint32_t(out);
    e->to_port = uint32_t(in);
    e->delayed = spec.delay > 0 || consumer.is_source;
    e->max_age_ns = spec.max_age_ms ? int64_t(*spec.max_age_ms * 1e6) : -1;
    e->span_ns = int64_t(spec.span_ms * 1e6);
    e->capacity = std::max<uint32_t>(1, spec.queue);
    consumer.in_edges[in] = e.get();
    producer.out_edges[out].push_back(e.get());
    edges.push_back(std::move(e));
  }

  // Triggers, and inputs that cannot be satisfied.
  for (auto& n : nodes) {
    const std::string& name = n->spec->name;
    const auto& ins = n->instance->inputs();
    for (size_t i = 0; i < ins.size(); ++i)
      if (n->required[i] && !n->in_edges[i])
        throw GraphError("node '" + name + "': required input '" + ins[i]->name + "' is not connected");
    if (n->is_source) {
      if (!n->spec->trigger.empty())
        throw GraphError("node '" + name + "': a source is stepped by the runner, it has no trigger");
      for (size_t i = 0; i < ins.size(); ++i)
        if (n->in_edges[i] && n->required[i])
          throw GraphError("node '" + name + "' is stepped like a source (its inputs all come through "
                           "delay edges), so input '" + ins[i]->name + "' must be optional");
      continue;
    }
    if (!n->spec->trigger.empty()) {
      n->trigger = port_index(ins, n->spec->trigger);
      if (n->trigger < 0)
        throw GraphError("node '" + name + "': trigger '" + n->spec->trigger + "' is not an input (inputs: " +
                         port_names(ins) + ")");
      if (!n->in_edges[n->trigger])
        throw GraphError("node '" + name + "': trigger '" + n->spec->trigger + "' is not connected");
      if (n->in_edges[n->trigger]->delayed)
        throw GraphError("node '" + name + "': trigger '" + n->spec->trigger +
                         "' comes through a delay edge, which cannot fire a node");
    } else {
      // The first required input without a delay, else the first connected one without.
      for (int pass = 0; pass < 2 && n->trigger < 0; ++pass)
        for (size_t i = 0; i < ins.size() && n->trigger < 0; ++i)
          if (n->in_edges[i] && !n->in_edges[i]->delayed && (pass == 1 || n->required[i])) n->trigger = int(i);
      if (n->trigger < 0)
        throw GraphError("node '" + name + "' has no connected input without a delay to fire it");
    }
    RunnerEdge* t = n->in_edges[n->trigger];
    t->trigger = true;
  }
  for (auto& e : edges) {
    e->keep_newest_only = !e->trigger && e->spec.sync == SyncPolicy::latest;
    e->buffer.reserve(mode == Mode::live ? e->capacity : 4);
    e->pending.reserve(4);
  }

  // Dependencies: non-delayed edges between non-source consumers; topological order.
  for (size_t i = 0; i < nodes.size(); ++i) {
    std::set<size_t> succ;
    for (const auto& list : nodes[i]->out_edges)
      for (const RunnerEdge* e : list)
        if (!e->delayed) succ.insert(e->to);
    nodes[i]->successors.assign(succ.begin(), succ.end());
    if (nodes[i]->is_source) sources.push_back(i);
  }
  for (auto& n : nodes)
    if (!n->is_source)
      for (size_t s : n->successors) ++nodes[s]->indegree;
  std::vector<uint32_t> waiting(nodes.size());
  std::vector<size_t> stack;
  for (size_t i = 0; i < nodes.size(); ++i) {
    waiting[i] = nodes[i]->indegree;
    if (!nodes[i]->is_source && waiting[i] == 0) stack.push_back(i);
  }
  std::reverse(stack.begin(), stack.end());
  while (!stack.empty()) {
    const size_t i = stack.back();
    stack.pop_back();
    order.push_back(i);
    for (size_t s : nodes[i]->successors)
      if (--waiting[s] == 0) stack.push_back(s);
  }
  size_t non_sources = 0;
  for (auto& n : nodes) non_sources += n->is_source ? 0 : 1;
  if (order.size() != non_sources) {
    std::string cycle;
    for (size_t i = 0; i < nodes.size(); ++i)
      if (!nodes[i]->is_source && waiting[i] > 0) cycle += (cycle.empty() ? "" : ", ") + nodes[i]->spec->name;
    throw GraphError("the graph has a cycle without a 'delay: 1' edge through: " + cycle);
  }
  if (sources.empty()) throw GraphError("the graph has no source node");
  ready.reserve(nodes.size());
  live_ready.assign(nodes.size(), 0);
}

// ---------------------------------------------------------------------------------------------
// Calling a node

bool Runner::Impl::gather(RunnerNode& n, PacketRef* trigger_packet, int64_t t) {
  bool ok = true;
  for (size_t i = 0; i < n.in_edges.size(); ++i) {
    std::vector<PacketRef>& in = n.inputs[i];
    in.clear();
    RunnerEdge* e = n.in_edges[i];
    if (!e) continue;
    if (int(i) == n.trigger) {
      in.push_back(std::move(*trigger_packet));
      continue;
    }
    PacketRing& b = e->buffer;
    switch (e->spec.sync) {
      case SyncPolicy::latest:
        if (!b.empty() && (e->max_age_ns < 0 || t - b.back()->timestamp_ns <= e->max_age_ns))
          in.push_back(b.back());
        break;
      case SyncPolicy::exact:
        for (size_t k = b.size(); k-- > 0;)
          if (b.at(k)->timestamp_ns == t) {
            in.push_back(b.at(k));
            break;
          }
        // Nothing older than this call can match a later one.
        while (!b.empty() && b.front()->timestamp_ns < t) b.pop_front();
        break;
      case SyncPolicy::window:
        for (size_t k = 0; k < b.size(); ++k) {
          const int64_t ts = b.at(k)->timestamp_ns;
          if (ts > t - e->span_ns && ts <= t) in.push_back(b.at(k));
        }
        while (!b.empty() && b.front()->timestamp_ns <= t - e->span_ns) b.pop_front();
        break;
    }
    if (in.empty() && n.required[i]) ok = false;
  }
  return ok;
}

void Runner::Impl::push(RunnerEdge& e, const PacketRef& p) {
  ++e.delivered;
  if (mode == Mode::replay) {
    if (e.delayed) {
      e.pending.push_back(p);
      return;
    }
    PacketRing& b = e.buffer;
    if (e.keep_newest_only) b.clear();
    b.push_back(p);
    if (!e.trigger) {
      // Later triggers are no older than this tick: prune what none of them can use.
      const int64_t now = replay_clock.load(std::memory_order_relaxed);
      if (e.spec.sync == SyncPolicy::exact)
        while (b.size() > 1 && b.front()->timestamp_ns < now) b.pop_front();
      else if (e.spec.sync == SyncPolicy::window)
        while (b.size() > 1 && b.front()->timestamp_ns <= now - e.span_ns) b.pop_front();
    }
    return;
  }
  // Live: a bounded queue dropping its oldest packet; the consumer's mutex guards it.
  RunnerNode& consumer = *nodes[e.to];
  bool wake = false;
  {
    std::lock_guard lock(consumer.mutex);
    PacketRing& b = e.buffer;
    if (e.keep_newest_only) {
      b.clear();
    } else if (b.size() >= e.capacity) {
      b.pop_front();
      ++e.drops;
    }
    b.push_back(p);
    if (e.trigger && !consumer.scheduled) {
      consumer.scheduled = true;
      wake = true;
    }
  }
  if (wake) schedule(consumer);
}

void Runner::Impl::deliver(RunnerNode& n) {
  for (size_t o = 0; o < n.outputs.size(); ++o) {
    PacketRef& p = n.outputs[o];
    if (!p) continue;
    // Sequence numbers for fresh packets only: a forwarded input belongs to its producer.
    bool forwarded = false;
    for (const auto& in : n.inputs)
      for (const PacketRef& q : in)
        if (q.get() == p.get()) forwarded = true;
    if (!forwarded) p->seq = n.seq[o]++;
    for (RunnerEdge* e : n.out_edges[o]) push(*e, p);
    for (auto& cb : n.callbacks[o]) cb(p);
    p = PacketRef();
  }
}

saccade_status_t Runner::Impl::call(RunnerNode& n, int64_t t) {
  // Reading the clock costs 30-70 ns on virtual machines, as much as dispatching a fast node.
  // So a node whose calls average under 20 us is timed on one call in 16 after its first 64:
  // the mean and p95 stay unbiased estimates and the dispatch cost drops below 100 ns.
  const bool timed = n.time_every_call || (n.calls & 15) == 0;
  const int64_t begin = timed ? steady_ns() : 0;
  saccade_status_t status;
  if (n.serial) {
    std::lock_guard lock(*n.serial);
    status = n.instance->process_into(n.inputs, t, n.outputs);
  } else {
    status = n.instance->process_into(n.inputs, t, n.outputs);
  }
  ++n.calls;
  if (timed) {
    const uint64_t spent = uint64_t(std::max<int64_t>(0, steady_ns() - begin));
    ++n.timed_calls;
    n.timed_ns += spent;
    n.latency.add(spent);
    n.time_every_call = n.timed_calls < 64 || n.timed_ns > 20000 * n.timed_calls;
  }
  return status;
}

// ---------------------------------------------------------------------------------------------
// Replay

void Runner::Impl::pull(RunnerNode& s) {
  s.has_next = false;
  while (!s.ended && !s.has_next && !stop_requested.load(std::memory_order_relaxed)) {
    const int64_t t = replay_clock.load(std::memory_order_relaxed);
    gather(s, nullptr, t);  // a source's inputs are all optional or delayed: absence is fine
    const saccade_status_t status = call(s, t);
    for (auto& in : s.inputs) in.clear();
    bool any = false;
    int64_t ts = 0;
    for (const PacketRef& p : s.outputs)
      if (p) {
        ts = any ? std::min(ts, p->timestamp_ns) : p->timestamp_ns;
        any = true;
      }
    if (any) {
      std::swap(s.next, s.outputs);
      s.next_ts = ts;
      s.has_next = true;
    }
    if (status == SACCADE_END_OF_STREAM) s.ended = true;
    if (status == SACCADE_TRY_AGAIN && !any) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void Runner::Impl::evaluate(RunnerNode& n) {
  RunnerEdge& t = *n.in_edges[n.trigger];
  while (!t.buffer.empty()) {
    PacketRef trigger = t.buffer.pop_front();
    const int64_t ts = trigger->timestamp_ns;
    if (failed.load(std::memory_order_relaxed)) continue;
    if (!gather(n, &trigger, ts)) {
      ++n.skipped;
      for (auto& in : n.inputs) in.clear();
      continue;
    }
    call(n, ts);
    deliver(n);
    for (auto& in : n.inputs) in.clear();
  }
}

void Runner::Impl::commit_delayed() {
  for (auto& e : edges) {
    if (!e->delayed) continue;
    while (!e->pending.empty()) {
      if (e->keep_newest_only) e->buffer.clear();
      e->buffer.push_back(e->pending.pop_front());
    }
  }
}

void Runner::Impl::run_tick_serial() {
  for (size_t i : order) {
    try {
      evaluate(*nodes[i]);
    } catch (...) {
      fail(std::current_exception());
    }
  }
}

bool Runner::Impl::take_ready(size_t& index) {
  if (ready.empty()) return false;
  index = ready.back();
  ready.pop_back();
  return true;
}

void Runner::Impl::finish_evaluation(size_t index) {
  // Called with tick_mutex held.
  for (size_t s : nodes[index]->successors)
    if (--nodes[s]->waiting == 0) ready.push_back(s);
  if (++evaluated == order.size()) tick_done_cv.notify_all();
  if (!ready.empty()) tick_cv.notify_all();
}

void Runner::Impl::replay_worker() {
  std::unique_lock lock(tick_mutex);
  for (;;) {
    size_t i;
    tick_cv.wait(lock, [&] { return pool_quit || !ready.empty(); });
    if (pool_quit) return;
    if (!take_ready(i)) continue;
    lock.unlock();
    try {
      evaluate(*nodes[i]);
    } catch (...) {
      fail(std::current_exception());
    }
    lock.lock();
    finish_evaluation(i);
  }
}

void Runner::Impl::run_tick_parallel() {
  std::unique_lock lock(tick_mutex);
  evaluated = 0;
  ready.clear();
  for (size_t i : order) {
    nodes[i]->waiting = nodes[i]->indegree;
    if (nodes[i]->indegree == 0) ready.push_back(i);
  }
  tick_cv.notify_all();
  // The calling thread works too.
  while (evaluated < order.size()) {
    size_t i;
    if (take_ready(i)) {
      lock.unlock();
      try {
        evaluate(*nodes[i]);
      } catch (...) {
        fail(std::current_exception());
      }
      lock.lock();
      finish_evaluation(i);
    } else {
      tick_done_cv.wait(lock, [&] { return evaluated == order.size() || !ready.empty(); });
    }
  }
}

void Runner::Impl::progress_tick(int64_t start_ns, int64_t& last_report_ns, bool force) {
  if (!options.progress) return;
  const int64_t now = steady_ns();
  if (!force && now - last_report_ns < 100'000'000) return;
  last_report_ns = now;
  RunProgress p;
  p.frames = frames.load();
  p.total_frames = options.max_frames;
  p.elapsed_s = double(now - start_ns) * 1e-9;
  options.progress(p);
}

void Runner::Impl::run_replay() {
  const int64_t start = steady_ns();
  int64_t last_report = start;
  replay_clock = 0;
  const bool parallel = threads > 1 && order.size() > 1;
  if (parallel) {
    pool_quit = false;
    for (uint32_t k = 1; k < threads; ++k) workers.emplace_back([this] { replay_worker(); });
  }
  try {
    for (size_t s : sources) {
      try {
        pull(*nodes[s]);
      } catch (...) {
        fail(std::current_exception());
      }
    }
    while (!should_stop()) {
      bool any = false;
      int64_t t = 0;
      for (size_t s : sources) {
        const RunnerNode& n = *nodes[s];
        if (n.has_next && (!any || n.next_ts < t)) {
          t = n.next_ts;
          any = true;
        }
      }
      if (!any) break;  // every source has ended
      replay_clock = t;
      // Every source whose next packets carry the smallest timestamp is released in this tick.
      for (size_t s : sources) {
        RunnerNode& n = *nodes[s];
        if (!n.has_next || n.next_ts != t) continue;
        std::swap(n.outputs, n.next);
        deliver(n);
      }
      frames.fetch_add(1, std::memory_order_relaxed);
      if (parallel) run_tick_parallel(); else run_tick_serial();
      commit_delayed();
      progress_tick(start, last_report);
      if (should_stop()) break;
      for (size_t s : sources) {
        RunnerNode& n = *nodes[s];
        if (!n.has_next || n.next_ts != t) continue;
        try {
          pull(n);
        } catch (...) {
          fail(std::current_exception());
        }
      }
    }
  } catch (...) {
    fail(std::current_exception());
  }
  if (parallel) {
    {
      std::lock_guard lock(tick_mutex);
      pool_quit = true;
    }
    tick_cv.notify_all();
    for (auto& w : workers) w.join();
    workers.clear();
  }
  progress_tick(start, last_report, true);
}

// ---------------------------------------------------------------------------------------------
// Live

void Runner::Impl::schedule(RunnerNode& n) {
  std::lock_guard lock(live_mutex);
  live_ready[(live_head + live_size) % live_ready.size()] = n.index;
  ++live_size;
  ++busy;
  live_cv.notify_one();
}

void Runner::Impl::live_worker() {
  std::unique_lock lock(live_mutex);
  for (;;) {
    live_cv.wait(lock, [&] { return live_quit || live_size > 0; });
    if (live_size == 0 && live_quit) return;
    const size_t i = live_ready[live_head];
    live_head = (live_head + 1) % live_ready.size();
    --live_size;
    lock.unlock();
    RunnerNode& n = *nodes[i];
    RunnerEdge& t = *n.in_edges[n.trigger];
    for (;;) {
      PacketRef trigger;
      bool fire;
      int64_t ts;
      {
        std::lock_guard node_lock(n.mutex);
        if (t.buffer.empty()) {
          n.scheduled = false;
          break;
        }
        trigger = t.buffer.pop_front();
        ts = trigger->timestamp_ns;
        fire = !failed.load(std::memory_order_relaxed) && gather(n, &trigger, ts);
        if (!fire && !failed.load(std::memory_order_relaxed)) ++n.skipped;
      }
      if (fire) {
        try {
          call(n, ts);
          deliver(n);
        } catch (...) {
          fail(std::current_exception());
          stop_requested = true;
        }
      }
      for (auto& in : n.inputs) in.clear();
    }
    lock.lock();
    if (--busy == 0) live_idle_cv.notify_all();
  }
}

void Runner::Impl::live_source(RunnerNode& n) {
  try {
    while (!should_stop()) {
      const int64_t t = steady_ns();
      {
        std::lock_guard lock(n.mutex);
        gather(n, nullptr, t);
      }
      const saccade_status_t status = call(n, t);
      for (auto& in : n.inputs) in.clear();
      bool any = false;
      for (const PacketRef& p : n.outputs) any = any || bool(p);
      if (any) {
        // Counted before delivery so that max_frames stops every source at once.
        const uint64_t f = frames.fetch_add(1) + 1;
        if (options.max_frames && f > options.max_frames) {
          for (auto& p : n.outputs) p = PacketRef();
          break;
        }
        deliver(n);
      }
      if (status == SACCADE_END_OF_STREAM) break;
      if (status == SACCADE_TRY_AGAIN && !any) std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  } catch (...) {
    fail(std::current_exception());
  }
  std::lock_guard lock(live_mutex);
  --sources_running;
  live_idle_cv.notify_all();
}

void Runner::Impl::run_live() {
  const int64_t start = steady_ns();
  int64_t last_report = start;
  live_quit = false;
  live_head = live_size = busy = 0;
  sources_running = sources.size();
  for (uint32_t k = 0; k < threads; ++k) workers.emplace_back([this] { live_worker(); });
  std::vector<std::thread> source_threads;
  for (size_t s : sources) source_threads.emplace_back([this, s] { live_source(*nodes[s]); });
  {
    std::unique_lock lock(live_mutex);
    while (sources_running > 0 || busy > 0) {
      live_idle_cv.wait_for(lock, std::chrono::milliseconds(100));
      lock.unlock();
      progress_tick(start, last_report);
      lock.lock();
    }
    live_quit = true;
  }
  live_cv.notify_all();
  for (auto& th : source_threads) th.join();
  for (auto& w : workers) w.join();
  workers.clear();
  if (options.max_frames && frames > options.max_frames) frames = options.max_frames;
  progress_tick(start, last_report, true);
}

// ---------------------------------------------------------------------------------------------
// Building in code

NodeSpec& add_node(GraphSpec& graph, const Registry& registry, const std::string& name,
                   const std::string& plugin, const std::map<std::string, std::string>& params) {
  auto info = registry.find(plugin);
  if (!info) {
    const auto close = registry.suggest(plugin);
    throw GraphError("node '" + name + "': unknown plugin '" + plugin + "'" +
                     (close.empty() ? "" : " (did you mean '" + close.front() + "'?)"));
  }
  ParamValues values(*info->descriptor);
  for (const auto& [key, text] : params) {
    const std::string problem = values.set(key, text);
    if (!problem.empty()) throw GraphError("node '" + name + "': " + problem);
  }
  const auto missing = values.missing_required();
  if (!missing.empty()) throw GraphError("node '" + name + "': required param '" + missing.front() + "' is not set");
  if (!graph.base_dir.empty()) values.resolve_paths(graph.base_dir);
  // Locations stay empty: the node was not read from a file.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
  graph.nodes.push_back(NodeSpec{.name = name, .plugin = plugin, .info = info, .params = std::move(values)});
#pragma GCC diagnostic pop
  return graph.nodes.back();
}

EdgeSpec& add_edge(GraphSpec& graph, const std::string& from, const std::string& to) {
  auto split = [](const std::string& s, std::string& node, std::string& port) {
    const size_t dot = s.rfind('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == s.size())
      throw GraphError("edge end '" + s + "': expected node.port");
    node = s.substr(0, dot);
    port = s.substr(dot + 1);
  };
  EdgeSpec e;
  split(from, e.from_node, e.from_port);
  split(to, e.to_node, e.to_port);
  graph.edges.push_back(std::move(e));
  return graph.edges.back();
}

// ---------------------------------------------------------------------------------------------
// Runner

Runner::Runner(GraphSpec graph, RunOptions options) : impl_(std::make_unique<Impl>()) {
  impl_->graph = std::move(graph);
  impl_->options = std::move(options);
  impl_->build();
}

Runner::~Runner() = default;

void Runner::on_output(const std::string& node_port, std::function<void(const PacketRef&)> callback) {
  const size_t dot = node_port.rfind('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == node_port.size())
    throw GraphError("on_output '" + node_port + "': expected node.port");
  const std::string node = node_port.substr(0, dot), port = node_port.substr(dot + 1);
  for (auto& n : impl_->nodes) {
    if (n->spec->name != node) continue;
    const auto& outs = n->instance->outputs();
    for (size_t o = 0; o < outs.size(); ++o)
      if (port == outs[o]->name) {
        n->callbacks[o].push_back(std::move(callback));
        return;
      }
    throw GraphError("on_output '" + node_port + "': node '" + node + "' has no output '" + port + "'");
  }
  throw GraphError("on_output '" + node_port + "': no node '" + node + "'");
}

void Runner::run() {
  Impl& m = *impl_;
  const int64_t begin = steady_ns();
  m.stop_requested = false;
  m.failed = false;
  m.first_error = nullptr;
  m.frames = 0;
  m.stopped = false;
  for (auto& n : m.nodes) {
    n->calls = n->skipped = n->timed_calls = n->timed_ns = 0;
    n->time_every_call = true;
    n->latency.clear();
    n->ended = n->has_next = false;
    n->scheduled = false;
    for (auto& p : n->next) p = PacketRef();
    if (m.runs > 0) n->instance->reset();
  }
  for (auto& e : m.edges) {
    e->buffer.clear();
    e->pending.clear();
    e->delivered = e->drops = 0;
  }
  ++m.runs;

  size_t started = 0;
  try {
    for (; started < m.nodes.size(); ++started) m.nodes[started]->instance->start();
  } catch (...) {
    for (size_t i = started; i-- > 0;) {
      try {
        m.nodes[i]->instance->stop();
      } catch (...) {
      }
    }
    throw;
  }

  if (m.mode == Mode::replay) m.run_replay(); else m.run_live();
  m.stopped = m.stop_requested.load() || (m.options.max_frames && m.frames >= m.options.max_frames);

  // Everything produced is delivered; now every node stops (sinks flush here).
  for (auto& e : m.edges) {
    e->buffer.clear();
    e->pending.clear();
  }
  for (auto& n : m.nodes) {
    for (auto& p : n->next) p = PacketRef();
    try {
      n->instance->stop();
    } catch (...) {
      m.fail(std::current_exception());
    }
  }
  m.wall_s = double(steady_ns() - begin) * 1e-9;
  if (m.first_error) std::rethrow_exception(m.first_error);
}

void Runner::request_stop() noexcept { impl_->stop_requested.store(true, std::memory_order_relaxed); }

RunProfile Runner::profile() const {
  const Impl& m = *impl_;
  RunProfile r;
  r.frames = m.frames.load();
  r.wall_s = m.wall_s;
  r.stopped = m.stopped;
  uint64_t all_ns = 0;
  for (const auto& n : m.nodes) all_ns += n->total_ns();
  for (const auto& n : m.nodes) {
    NodeProfile p;
    p.name = n->spec->name;
    p.plugin = n->spec->plugin.empty() ? n->instance->descriptor().id : n->spec->plugin;
    p.calls = n->calls;
    p.skipped = n->skipped;
    p.total_ns = n->total_ns();
    p.mean_ns = n->timed_calls ? double(n->timed_ns) / double(n->timed_calls) : 0;
    p.p95_ns = n->latency.percentile(0.95);
    p.share = all_ns ? double(p.total_ns) / double(all_ns) : 0;
    for (const RunnerEdge* e : n->in_edges)
      if (e) p.drops += e->drops;
    p.counters = n->instance->counters();
    r.nodes.push_back(std::move(p));
  }
  for (const auto& e : m.edges) {
    EdgeProfile p;
    p.from = e->spec.from_node + "." + e->spec.from_port;
    p.to = e->spec.to_node + "." + e->spec.to_port;
    p.delivered = e->delivered;
    p.drops = e->drops;
    r.edges.push_back(std::move(p));
  }
  return r;
}

const PacketFactory& Runner::packets() const { return *impl_->packets; }
Mode Runner::mode() const { return impl_->mode; }
uint32_t Runner::threads() const { return impl_->threads; }

}  // namespace saccade::host
