// Tests of the graph runner on graphs built in code from the test nodes of tests/plugins_graph:
// sync policies against hand-computed expectations, feedback through a delay edge, cycles
// refused, thread-count independence of replay, pooled packets after warm-up, live drops with a
// slow sink, node errors and stopping early; node counters (saccade.ext.counters/1).
#include <saccade/host/params.hpp>
#include <saccade/host/runner.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

using namespace saccade::host;

namespace {

const Registry& graph_registry() {
  static Registry registry = [] {
    Registry r;
    r.add_library(std::filesystem::path(SACCADE_TEST_PLUGIN_DIR) / ".." / "plugins_graph" / "libtest_graph.so");
    return r;
  }();
  return registry;
}

// Every packet an output produced: (timestamp, first values).
struct Recorded {
  int64_t t;
  std::vector<float> v;
  bool operator==(const Recorded&) const = default;
};

std::vector<Recorded>& record(Runner& runner, const std::string& output,
                              std::map<std::string, std::vector<Recorded>>& into) {
  auto& list = into[output];
  runner.on_output(output, [&list](const PacketRef& p) {
    const saccade_vector_t* v = p.vector();
    list.push_back({p->timestamp_ns, std::vector<float>(v->data, v->data + v->count)});
  });
  return list;
}

const NodeProfile& node_profile(const RunProfile& p, const std::string& name) {
  for (const auto& n : p.nodes)
    if (n.name == name) return n;
  FAIL("no node " << name);
  return p.nodes.front();
}

constexpr int64_t kMs = 1'000'000;

RunOptions threads(uint32_t n) {
  RunOptions o;
  o.threads = n;
  return o;
}

RunOptions max_frames(uint64_t n) {
  RunOptions o;
  o.max_frames = n;
  return o;
}

}  // namespace

TEST_CASE("runner: a chain delivers every packet with its source timestamp, in order") {
  GraphSpec g;
  add_node(g, graph_registry(), "count", "test.graph.counter", {{"count", "5"}, {"rate_hz", "10"}});
  add_node(g, graph_registry(), "double", "test.graph.passthrough", {{"gain", "2"}});
  add_edge(g, "count.value", "double.in");
  Runner runner(std::move(g));
  std::map<std::string, std::vector<Recorded>> out;
  auto& doubled = record(runner, "double.out", out);
  runner.run();
  REQUIRE(doubled.size() == 5);
  for (int i = 0; i < 5; ++i) {
    CHECK(doubled[i].t == i * 100 * kMs);
    CHECK(doubled[i].v == std::vector<float>{float(2 * i)});
  }
  const RunProfile p = runner.profile();
  CHECK(p.frames == 5);
  CHECK(node_profile(p, "double").calls == 5);
  CHECK(node_profile(p, "count").calls == 6);  // the sixth call reports end of stream
  CHECK_FALSE(p.stopped);
}

TEST_CASE("runner: window sync gives every packet in (t - span, t]") {
  GraphSpec g;
  add_node(g, graph_registry(), "video", "test.graph.counter", {{"count", "5"}, {"rate_hz", "10"}});
  add_node(g, graph_registry(), "audio", "test.graph.counter", {{"count", "20"}, {"rate_hz", "30"}});
  add_node(g, graph_registry(), "add", "test.graph.adder");
  add_edge(g, "video.value", "add.a");
  EdgeSpec& e = add_edge(g, "audio.value", "add.b");
  e.sync = SyncPolicy::window;
  e.span_ms = 100;
  Runner runner(std::move(g), threads(2));
  std::map<std::string, std::vector<Recorded>> out;
  auto& sums = record(runner, "add.sum", out);
  runner.run();
  // Expected by the rule itself: audio j has ts j * floor(1e9/30) ns and value j.
  const int64_t audio_period = int64_t(1e9 / 30);
  REQUIRE(sums.size() == 5);
  for (int i = 0; i < 5; ++i) {
    const int64_t t = i * 100 * kMs;
    float sum = float(i), count = 0;
    for (int j = 0; j < 20; ++j) {
      const int64_t ts = j * audio_period;
      if (ts > t - 100 * kMs && ts <= t) {
        sum += float(j);
        ++count;
      }
    }
    CAPTURE(i);
    CHECK(sums[i].v == std::vector<float>{sum, count});
  }
  // Hand-checked: at 100 ms the window holds audio 1, 2, 3 (33.3, 66.7, 100.0 ms).
  CHECK(sums[1].v == std::vector<float>{1 + 1 + 2 + 3, 3});
}

TEST_CASE("runner: exact sync matches equal timestamps only") {
  GraphSpec g;
  add_node(g, graph_registry(), "a", "test.graph.counter", {{"count", "4"}, {"rate_hz", "10"}});
  add_node(g, graph_registry(), "b", "test.graph.counter", {{"count", "8"}, {"rate_hz", "20"}, {"start_ns", "0"}});
  add_node(g, graph_registry(), "c", "test.graph.counter", {{"count", "8"}, {"rate_hz", "20"}, {"start_ns", "1"}});
  add_node(g, graph_registry(), "ab", "test.graph.adder");
  add_node(g, graph_registry(), "ac", "test.graph.adder");
  add_edge(g, "a.value", "ab.a");
  add_edge(g, "b.value", "ab.b").sync = SyncPolicy::exact;
  add_edge(g, "a.value", "ac.a");
  add_edge(g, "c.value", "ac.b").sync = SyncPolicy::exact;
  Runner runner(std::move(g));
  std::map<std::string, std::vector<Recorded>> out;
  auto& ab = record(runner, "ab.sum", out);
  auto& ac = record(runner, "ac.sum", out);
  runner.run();
  REQUIRE(ab.size() == 4);
  REQUIRE(ac.size() == 4);
  for (int i = 0; i < 4; ++i) {
    CHECK(ab[i].v == std::vector<float>{float(i + 2 * i), 1});  // b[2i] has a[i]'s timestamp
    CHECK(ac[i].v == std::vector<float>{float(i), 0});          // c is 1 ns off: never matches
  }
}

TEST_CASE("runner: latest with max_age, and a required input left empty skips the node") {
  GraphSpec g;
  add_node(g, graph_registry(), "slow", "test.graph.counter", {{"count", "2"}, {"rate_hz", "1"}});
  add_node(g, graph_registry(), "fast", "test.graph.counter", {{"count", "12"}, {"rate_hz", "10"}});
  add_node(g, graph_registry(), "add", "test.graph.adder").trigger = "b";
  add_edge(g, "fast.value", "add.b");
  EdgeSpec& e = add_edge(g, "slow.value", "add.a");
  e.sync = SyncPolicy::latest;
  e.max_age_ms = 250;
  Runner runner(std::move(g));
  std::map<std::string, std::vector<Recorded>> out;
  auto& sums = record(runner, "add.sum", out);
  runner.run();
  // fast ticks at 0, 100, ..., 1100 ms; slow at 0 and 1000 ms. a is fresh enough at 0-200 ms
  // (slow 0) and 1000-1100 ms (slow 1, released in the same tick as fast 10).
  std::vector<Recorded> expected;
  for (int j = 0; j < 12; ++j) {
    const int slow = j >= 10 ? 1 : 0;
    const int64_t age = j * 100 - slow * 1000;
    if (age <= 250) expected.push_back({j * 100 * kMs, {float(slow + j), 1}});
  }
  CHECK(sums == expected);
  CHECK(node_profile(runner.profile(), "add").skipped == 12 - expected.size());
}

TEST_CASE("runner: a delay edge feeds back the previous tick; without it the cycle is refused") {
  GraphSpec g;
  add_node(g, graph_registry(), "ptu", "test.graph.feedback_source", {{"count", "5"}});
  add_node(g, graph_registry(), "controller", "test.graph.passthrough", {{"offset", "1"}});
  add_edge(g, "ptu.value", "controller.in");
  add_edge(g, "controller.out", "ptu.command").delay = 1;
  {
    Runner runner(std::move(g));
    std::map<std::string, std::vector<Recorded>> out;
    auto& values = record(runner, "ptu.value", out);
    runner.run();
    // value_i = 10 i + (value_{i-1} + 1), value_0 = -1 (no command yet).
    std::vector<float> got;
    for (const auto& r : values) got.push_back(r.v[0]);
    CHECK(got == std::vector<float>{-1, 10, 31, 62, 103});
  }
  // A filter loop without a delay.
  GraphSpec loop;
  add_node(loop, graph_registry(), "src", "test.graph.counter");
  add_node(loop, graph_registry(), "x", "test.graph.adder");
  add_node(loop, graph_registry(), "y", "test.graph.passthrough");
  add_edge(loop, "src.value", "x.a");
  add_edge(loop, "x.sum", "y.in");
  add_edge(loop, "y.out", "x.b");
  try {
    Runner runner(std::move(loop));
    FAIL("a cycle without delay was accepted");
  } catch (const GraphError& e) {
    CHECK(std::string(e.what()) == "the graph has a cycle without a 'delay: 1' edge through: x, y");
  }
}

TEST_CASE("runner: replay outputs are identical for 1 and 4 threads") {
  auto run_with = [](uint32_t n) {
    GraphSpec g;
    add_node(g, graph_registry(), "src", "test.graph.counter", {{"count", "200"}, {"rate_hz", "30"}});
    add_node(g, graph_registry(), "aux", "test.graph.counter", {{"count", "90"}, {"rate_hz", "13"}});
    for (int b = 0; b < 4; ++b) {
      const std::string n = "branch" + std::to_string(b);
      add_node(g, graph_registry(), n, "test.graph.passthrough", {{"gain", std::to_string(b + 1)}});
      add_node(g, graph_registry(), n + "_mix", "test.graph.adder");
      add_edge(g, "src.value", n + ".in");
      add_edge(g, n + ".out", n + "_mix.a");
      EdgeSpec& e = add_edge(g, "aux.value", n + "_mix.b");
      e.sync = b % 2 ? SyncPolicy::latest : SyncPolicy::window;
      e.span_ms = 200;
    }
    add_node(g, graph_registry(), "join", "test.graph.adder");
    add_edge(g, "branch0_mix.sum", "join.a");
    add_edge(g, "branch3_mix.sum", "join.b").sync = SyncPolicy::exact;
    Runner runner(std::move(g), threads(n));
    std::map<std::string, std::vector<Recorded>> out;
    for (int b = 0; b < 4; ++b) record(runner, "branch" + std::to_string(b) + "_mix.sum", out);
    record(runner, "join.sum", out);
    runner.run();
    return out;
  };
  const auto one = run_with(1);
  const auto four = run_with(4);
  CHECK(one.at("join.sum").size() == 200);
  CHECK(one == four);
}

TEST_CASE("runner: after warm-up, more frames need no more pool buffers") {
  auto heap_after = [](int frames) {
    GraphSpec g;
    add_node(g, graph_registry(), "src", "test.graph.counter",
             {{"count", std::to_string(frames)}, {"width", "64"}, {"height", "48"}});
    add_node(g, graph_registry(), "fwd", "test.graph.image_forward");
    add_node(g, graph_registry(), "pass", "test.graph.passthrough");
    add_node(g, graph_registry(), "add", "test.graph.adder");
    add_edge(g, "src.image", "fwd.image");
    add_edge(g, "src.value", "pass.in");
    add_edge(g, "pass.out", "add.a");
    add_edge(g, "src.value", "add.b").sync = SyncPolicy::exact;
    Runner runner(std::move(g), threads(2));
    runner.run();
    const PoolStats s = runner.packets().total_stats();
    CHECK(s.live == 0);
    return s.heap_allocations;
  };
  const uint64_t few = heap_after(20), many = heap_after(500);
  CHECK(few > 0);
  CHECK(few == many);
}

TEST_CASE("runner: live mode drops the oldest packets for a slow sink, memory stays bounded") {
  GraphSpec g;
  g.mode = Mode::live;
  add_node(g, graph_registry(), "src", "test.graph.counter",
           {{"count", "100"}, {"rate_hz", "1000"}, {"realtime", "true"}});
  add_node(g, graph_registry(), "sink", "test.graph.slow_sink", {{"sleep_ms", "20"}});
  add_edge(g, "src.value", "sink.in").queue = 2;
  Runner runner(std::move(g));
  uint64_t most_live = 0;
  runner.on_output("src.value", [&](const PacketRef&) {
    most_live = std::max(most_live, runner.packets().total_stats().live);
  });
  runner.run();
  const RunProfile p = runner.profile();
  const NodeProfile& sink = node_profile(p, "sink");
  REQUIRE(p.edges.size() == 1);
  CHECK(p.edges[0].delivered == 100);
  CHECK(p.edges[0].drops > 0);
  CHECK(sink.drops == p.edges[0].drops);
  CHECK(sink.calls + sink.drops == 100);  // every packet either processed or dropped
  // Queue of 2, one in the sink, the one being delivered, and the image output's packet.
  CHECK(most_live <= 5);
  CHECK(runner.packets().total_stats().heap_allocations <= 8);
}

TEST_CASE("runner: a node error stops the run, names the node, keeps what was written") {
  const auto dir = std::filesystem::temp_directory_path() / "saccade_runner_test";
  std::filesystem::create_directories(dir);
  const auto file = dir / "error.jsonl";
  GraphSpec g;
  add_node(g, graph_registry(), "src", "test.graph.counter", {{"count", "10"}});
  add_node(g, graph_registry(), "boom", "test.graph.fail_at", {{"fail_at", "3"}});
  add_node(g, graph_registry(), "rec", "test.graph.jsonl_sink", {{"path", file.string()}});
  add_edge(g, "src.value", "boom.in");
  add_edge(g, "boom.out", "rec.in");
  Runner runner(std::move(g));
  try {
    runner.run();
    FAIL("the planted failure did not surface");
  } catch (const NodeError& e) {
    CHECK(std::string(e.what()) == "boom: process failed: planted failure on frame 3");
  }
  std::ifstream in(file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  REQUIRE(lines.size() == 3);
  CHECK(lines[2] == "{\"t\": 66666666, \"seq\": 2, \"v\": [2], \"n\": 1}");
}

TEST_CASE("runner: max_frames and request_stop end the run early and cleanly") {
  GraphSpec g;
  add_node(g, graph_registry(), "src", "test.graph.counter", {{"count", "0"}});
  add_node(g, graph_registry(), "pass", "test.graph.passthrough");
  add_edge(g, "src.value", "pass.in");
  {
    Runner runner(g, max_frames(7));
    std::map<std::string, std::vector<Recorded>> out;
    auto& got = record(runner, "pass.out", out);
    runner.run();
    CHECK(got.size() == 7);
    CHECK(runner.profile().stopped);
  }
  {
    Runner runner(g);
    int seen = 0;
    runner.on_output("pass.out", [&](const PacketRef&) {
      if (++seen == 4) runner.request_stop();
    });
    runner.run();
    CHECK(seen == 4);  // the tick in flight finishes, no new one starts
  }
}

TEST_CASE("runner: graphs that cannot run are refused with the node and port named") {
  auto refused = [](GraphSpec g) -> std::string {
    try {
      Runner runner(std::move(g));
    } catch (const GraphError& e) {
      return e.what();
    }
    return "accepted";
  };
  GraphSpec g;
  add_node(g, graph_registry(), "src", "test.graph.counter");
  add_node(g, graph_registry(), "pass", "test.graph.passthrough");
  GraphSpec bad_port = g;
  add_edge(bad_port, "src.valu", "pass.in");
  CHECK(refused(bad_port) == "edge src.valu -> pass.in: 'src' has no output 'valu' (outputs: value, image)");
  GraphSpec unconnected = g;
  CHECK(refused(unconnected) == "node 'pass': required input 'in' is not connected");
  GraphSpec wrong_type = g;
  add_edge(wrong_type, "src.image", "pass.in");
  CHECK(refused(wrong_type) == "edge src.image -> pass.in: type saccade.image into an input of type saccade.vector");
  CHECK_THROWS_WITH_AS(add_node(g, graph_registry(), "x", "test.graph.countr"),
                       "node 'x': unknown plugin 'test.graph.countr' (did you mean 'test.graph.counter'?)",
                       GraphError);
  CHECK_THROWS_WITH_AS(add_node(g, graph_registry(), "x", "test.graph.counter", {{"rate_hz", "0"}}),
                       doctest::Contains("node 'x': param 'rate_hz'"), GraphError);
}

TEST_CASE("counters: saccade.ext.counters/1 through the C ABI (test.graph.tally)") {
  auto packets = std::make_shared<PacketFactory>();
  auto tally_info = graph_registry().find("test.graph.tally");
  REQUIRE(tally_info);
  ParamValues values(*tally_info->descriptor);
  REQUIRE(values.set("every", "3") == "");
  InstanceOptions options;
  options.name = "tally";
  NodeInstance tally(tally_info, values.c_values(), packets, options);

  const saccade_ext_counters_t* ext = tally.counters_extension();
  REQUIRE(ext);
  CHECK(ext->struct_size >= sizeof(saccade_ext_counters_t));
  REQUIRE(ext->count(tally.raw()) == 2);
  saccade_counter_t c;
  std::memset(&c, 0x5a, sizeof c);
  REQUIRE(ext->get(tally.raw(), 0, &c));
  CHECK(std::string(c.name) == "seen");
  CHECK(c.value == 0);
  CHECK(std::string(c.doc) == "packets forwarded since create");
  // Out of range and NULL: false, `out` untouched.
  std::memset(&c, 0x5a, sizeof c);
  CHECK_FALSE(ext->get(tally.raw(), 2, &c));
  CHECK(c.value == 0x5a5a5a5a5a5a5a5aull);
  CHECK_FALSE(ext->get(tally.raw(), 0, nullptr));

  // Frames 0..4: seen 5; multiples of 3 among them: 0 and 3.
  tally.start();
  for (int i = 0; i < 5; ++i) {
    PacketRef p = packets->vector(1, 1, false);
    p.vector()->data[0] = float(i);
    std::vector<std::vector<PacketRef>> in(1);
    in[0].push_back(p);
    tally.process(in, i * kMs);
  }
  tally.stop();
  const auto counted = tally.counters();
  REQUIRE(counted.size() == 2);
  CHECK(counted[0].name == "seen");
  CHECK(counted[0].value == 5);
  CHECK(counted[1].name == "multiples");
  CHECK(counted[1].value == 2);
  CHECK(counted[1].doc == "packets whose first value is a multiple of 'every'");

  // A node that does not override counters() does not offer the extension.
  auto pass_info = graph_registry().find("test.graph.passthrough");
  REQUIRE(pass_info);
  ParamValues pass_values(*pass_info->descriptor);
  NodeInstance pass(pass_info, pass_values.c_values(), packets, options);
  CHECK(pass.counters_extension() == nullptr);
  CHECK(pass.raw()->get_extension(pass.raw(), SACCADE_EXT_COUNTERS) == nullptr);
  CHECK(pass.counters().empty());
}

TEST_CASE("counters: read from another thread while process runs ([any-thread])") {
  auto packets = std::make_shared<PacketFactory>();
  auto tally_info = graph_registry().find("test.graph.tally");
  REQUIRE(tally_info);
  ParamValues values(*tally_info->descriptor);
  InstanceOptions options;
  options.name = "tally";
  NodeInstance tally(tally_info, values.c_values(), packets, options);
  tally.start();
  constexpr int kFrames = 2000;
  std::atomic<bool> done{false};
  std::thread worker([&] {
    std::vector<std::vector<PacketRef>> in(1);
    for (int i = 0; i < kFrames; ++i) {
      PacketRef p = packets->vector(1, 1, false);
      p.vector()->data[0] = float(i);
      in[0].assign(1, p);
      tally.process(in, i * kMs);
    }
    done = true;
  });
  // The reader sees the same two names every time and values that never go down. (Not that
  // multiples <= seen: the two values are read one after the other while process runs.)
  uint64_t last_seen = 0, last_multiples = 0, reads = 0;
  bool consistent = true;
  do {
    const auto now = tally.counters();
    consistent = consistent && now.size() == 2 && now[0].name == "seen" && now[1].name == "multiples" &&
                 now[0].value >= last_seen && now[1].value >= last_multiples;
    if (now.size() == 2) {
      last_seen = now[0].value;
      last_multiples = now[1].value;
    }
    ++reads;
  } while (!done);
  worker.join();
  tally.stop();
  CHECK(consistent);
  CHECK(reads > 0);
  const auto final_counts = tally.counters();
  REQUIRE(final_counts.size() == 2);
  CHECK(final_counts[0].value == kFrames);
  CHECK(final_counts[1].value == (kFrames + 2) / 3);  // 0, 3, ..., 1998: 667 multiples of 3
}

TEST_CASE("counters: the run profile carries them, replay and live, counted since create") {
  for (const Mode mode : {Mode::replay, Mode::live}) {
    CAPTURE(int(mode));
    GraphSpec g;
    g.mode = mode;
    add_node(g, graph_registry(), "src", "test.graph.counter", {{"count", "10"}, {"rate_hz", "1000"}});
    add_node(g, graph_registry(), "tally", "test.graph.tally", {{"every", "3"}});
    add_edge(g, "src.value", "tally.in");
    Runner runner(std::move(g));
    runner.run();
    RunProfile p = runner.profile();
    CHECK(node_profile(p, "src").counters.empty());
    const NodeProfile& tally = node_profile(p, "tally");
    REQUIRE(tally.counters.size() == 2);
    CHECK(tally.counters[0].name == "seen");
    CHECK(tally.counters[0].value == tally.calls);
    if (mode == Mode::replay) {
      CHECK(tally.counters[0].value == 10);
      CHECK(tally.counters[1].value == 4);  // 0, 3, 6, 9
    }
    // A second run resets the nodes; counters keep counting from create.
    const uint64_t first_seen = tally.counters[0].value;
    runner.run();
    p = runner.profile();
    const NodeProfile& again = node_profile(p, "tally");
    REQUIRE(again.counters.size() == 2);
    CHECK(again.counters[0].value == first_seen + again.calls);
    if (mode == Mode::replay) CHECK(again.counters[1].value == 8);
  }
}

TEST_CASE("threads: nodes see the runner's thread count as the host's budget") {
  for (const Mode mode : {Mode::replay, Mode::live}) {
    for (const uint32_t n : {1u, 3u}) {
      CAPTURE(int(mode));
      CAPTURE(n);
      GraphSpec g;
      g.mode = mode;
      add_node(g, graph_registry(), "src", "test.graph.counter", {{"count", "2"}, {"rate_hz", "1000"}});
      add_node(g, graph_registry(), "budget", "test.graph.threads");
      add_edge(g, "src.value", "budget.in");
      Runner runner(std::move(g), threads(n));
      std::map<std::string, std::vector<Recorded>> out;
      auto& seen = record(runner, "budget.out", out);
      runner.run();
      REQUIRE(seen.size() == 2);
      for (const auto& r : seen) CHECK(r.v == std::vector<float>{float(n)});
    }
  }
}
