// Steady-state allocation test of the graph runner, in its own executable because it replaces
// malloc and operator new for the whole process (host and plugins alike): after warm-up, frames
// of a small graph — images forwarded, vectors computed, a window input, a JSON-lines sink — must
// perform no heap allocation at all, in replay with one or several threads and in live mode.
// Not built under the sanitizers, which own malloc.
#include <saccade/host/runner.hpp>

#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <new>

extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void* __libc_memalign(size_t, size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<uint64_t> allocations{0};
}

extern "C" {
void* malloc(size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

// operator new normally calls malloc; replacing it too makes the count independent of that.
void* operator new(size_t n) {
  void* p = malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t n) { return operator new(n); }
void* operator new(size_t n, std::align_val_t a) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = __libc_memalign(size_t(a), n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept { free(p); }
void operator delete[](void* p) noexcept { free(p); }
void operator delete(void* p, size_t) noexcept { free(p); }
void operator delete[](void* p, size_t) noexcept { free(p); }
void operator delete(void* p, std::align_val_t) noexcept { free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { free(p); }

using namespace saccade::host;

namespace {

struct Counts {
  uint64_t heap;         // every malloc / operator new in the process
  uint64_t pool_growth;  // of those, new packet buffers the pools needed
};

// Allocations counted between frames 100 and 500 of the recording sink's input.
Counts allocations_in_steady_state(Mode mode, uint32_t threads) {
  static Registry registry = [] {
    Registry r;
    r.add_library(std::filesystem::path(SACCADE_GRAPH_PLUGIN_DIR) / "libtest_graph.so");
    return r;
  }();
  const auto file = std::filesystem::temp_directory_path() / "saccade_alloc_test.jsonl";
  GraphSpec g;
  g.mode = mode;
  // Live: paced in real time (fast, so the test is short) so that nothing is dropped.
  const bool live = mode == Mode::live;
  const std::string realtime = live ? "true" : "false";
  add_node(g, registry, "cam", "test.graph.counter",
           {{"count", "600"}, {"width", "64"}, {"height", "48"}, {"rate_hz", live ? "1000" : "30"},
            {"realtime", realtime}});
  add_node(g, registry, "mic", "test.graph.counter",
           {{"count", "1800"}, {"rate_hz", live ? "3000" : "90"}, {"realtime", realtime}});
  add_node(g, registry, "fwd", "test.graph.image_forward");
  add_node(g, registry, "gain", "test.graph.passthrough", {{"gain", "3"}});
  add_node(g, registry, "mix", "test.graph.adder");
  add_node(g, registry, "rec", "test.graph.jsonl_sink", {{"path", file.string()}});
  add_edge(g, "cam.image", "fwd.image");
  add_edge(g, "cam.value", "gain.in");
  add_edge(g, "gain.out", "mix.a");
  EdgeSpec& w = add_edge(g, "mic.value", "mix.b");
  w.sync = SyncPolicy::window;
  w.span_ms = live ? 2 : 40;
  w.queue = 16;
  add_edge(g, "mix.sum", "rec.in");
  RunOptions options;
  options.threads = threads;
  Runner runner(std::move(g), options);
  std::atomic<int> frame{0};
  std::atomic<uint64_t> at_from{0}, at_to{0};
  uint64_t pool_from = 0, pool_to = 0;  // written on the one thread running mix
  runner.on_output("mix.sum", [&](const PacketRef&) {
    const int f = ++frame;
    if (f == 100) {
      at_from = allocations.load();
      pool_from = runner.packets().total_stats().heap_allocations;
    }
    if (f == 500) {
      at_to = allocations.load();
      pool_to = runner.packets().total_stats().heap_allocations;
    }
  });
  runner.run();
  REQUIRE(frame.load() >= 500);
  return {at_to.load() - at_from.load(), pool_to - pool_from};
}

}  // namespace

TEST_CASE("no heap allocation per frame after warm-up: replay, one thread") {
  const Counts c = allocations_in_steady_state(Mode::replay, 1);
  CHECK(c.heap == 0);
  CHECK(c.pool_growth == 0);
}

TEST_CASE("no heap allocation per frame after warm-up: replay, three threads") {
  const Counts c = allocations_in_steady_state(Mode::replay, 3);
  CHECK(c.heap == 0);
  CHECK(c.pool_growth == 0);
}

TEST_CASE("live mode allocates only when a burst needs one more pooled buffer") {
  // How many packets are in flight at once depends on thread timing, so a pool may still grow
  // (a block, its buffer, the pool's lists: at most 4 allocations each), and on a loaded machine
  // a container (the ready queue, a window input's packet list) may reach a new high-water mark
  // once or twice, each growth doubling it; a per-frame allocation would be 400 over the window.
  const Counts c = allocations_in_steady_state(Mode::live, 2);
  CHECK(c.heap <= 4 * c.pool_growth + 8);
  // Bounded memory: the pools never hold more buffers than the graph can keep alive at once,
  // its queues (4 + 4 + 4 + 16 + 4 = 32 packets) plus one output per port in flight (6), so no
  // timing can make them grow past 38 buffers.
  CHECK(c.pool_growth <= 38);
}

TEST_CASE("the allocation counter sees allocations (the test can fail)") {
  const uint64_t before = allocations.load();
  auto* p = new std::vector<int>(100);
  CHECK(allocations.load() >= before + 2);
  delete p;
}
