// Framework dispatch benchmark: what one node call costs, measured on a chain of 10 pass-through
// nodes forwarding 640x480 GRAY8 frames, minus the same source without the chain, per node per
// frame; and, in the same run, GStreamer's `identity` measured the same way with gst-launch-1.0.
// Prints medians of several repetitions and the ratio. A benchmark, not a test: it never fails
// because the machine is slow.
#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
// The graph runner; without it only the NodeInstance lower bound is measured.
#if __has_include(<saccade/host/runner.hpp>)
#include <saccade/host/runner.hpp>
#define SACCADE_BENCH_HAVE_RUNNER 1
#else
#define SACCADE_BENCH_HAVE_RUNNER 0
#endif

#include <sys/resource.h>
#include <sys/wait.h>
#include <spawn.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace host = saccade::host;

constexpr int kChainLength = 10;
constexpr uint32_t kWidth = 640, kHeight = 480;

struct Options {
  uint64_t frames = 0;       // 0 = calibrate to ~target_seconds
  uint64_t gst_buffers = 0;  // 0 = calibrate to ~target_seconds
  int repetitions = 5;
  uint32_t threads = 1;  // runner worker threads
  double target_seconds = 1.0;
  std::string plugin = SACCADE_BENCH_PLUGIN;
  std::string gst_launch = "gst-launch-1.0";
};

// Time taken by one run: wall clock and CPU (user + system) of the process doing the work.
struct Cost {
  double wall_ns = 0;
  double cpu_ns = 0;
};

// One figure: the per-node (per-element) costs of every repetition.
struct Figure {
  uint64_t items = 0;  // frames or buffers per run
  std::vector<double> wall_ns, cpu_ns;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

double now_wall_ns() {
  return std::chrono::duration<double, std::nano>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double process_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e9 + double(t.tv_nsec);
}

double rusage_ns(const rusage& u) {
  return (double(u.ru_utime.tv_sec) + double(u.ru_stime.tv_sec)) * 1e9 +
         (double(u.ru_utime.tv_usec) + double(u.ru_stime.tv_usec)) * 1e3;
}

// Measures `with` and `without` (same work minus the nodes under test) alternately,
// `repetitions` times, and records (with - without) / (nodes * items) for each repetition.
Figure difference(int repetitions, uint64_t items, const std::function<Cost()>& with,
                  const std::function<Cost()>& without) {
  Figure f;
  f.items = items;
  for (int r = 0; r < repetitions; ++r) {
    const Cost a = with();
    const Cost b = without();
    const double per = double(kChainLength) * double(items);
    f.wall_ns.push_back((a.wall_ns - b.wall_ns) / per);
    f.cpu_ns.push_back((a.cpu_ns - b.cpu_ns) / per);
  }
  return f;
}

// Items per run so that one run of `probe` takes about `target_seconds`. The per-item time is
// the slope between two pilot runs, so fixed start-up costs (gst-launch-1.0 loading its plugin
// registry) do not count as per-item time.
uint64_t calibrate(uint64_t pilot, double target_seconds, uint64_t lo, uint64_t hi,
                   const std::function<Cost(uint64_t)>& probe) {
  const double small = probe(pilot).wall_ns;
  const double large = probe(4 * pilot).wall_ns;
  const double per_item = std::max(large - small, 1.0) / double(3 * pilot);
  const double n = target_seconds * 1e9 / per_item;
  return std::clamp<uint64_t>(uint64_t(n), lo, hi);
}

// ---------------------------------------------------------------------------------------------
// Saccade: the nodes driven directly through NodeInstance (no scheduler): a lower bound for the
// runner and available without it.
// ---------------------------------------------------------------------------------------------

class InstanceChain {
 public:
  explicit InstanceChain(const std::string& plugin_path)
      : library_(host::Library::open(plugin_path)),
        packets_(std::make_shared<host::PacketFactory>()) {}

  // Source (fill=false, `frames` frames) followed by `nodes` pass-through instances.
  Cost run(uint64_t frames, int nodes) {
    host::ParamValues source_params(*info("saccade.bench.frames")->descriptor);
    set(source_params, "frames", std::to_string(frames));
    set(source_params, "fill", "false");
    set(source_params, "width", std::to_string(kWidth));
    set(source_params, "height", std::to_string(kHeight));
    host::NodeInstance source(info("saccade.bench.frames"), source_params.c_values(), packets_,
                              options("source"));
    std::vector<std::unique_ptr<host::NodeInstance>> chain;
    for (int k = 0; k < nodes; ++k)
      chain.push_back(std::make_unique<host::NodeInstance>(
          info("saccade.bench.passthrough"), std::vector<saccade_value_t>{}, packets_,
          options("pass" + std::to_string(k + 1))));
    host::NodeInstance sink(info("saccade.bench.discard"), std::vector<saccade_value_t>{},
                            packets_, options("sink"));
    source.start();
    for (auto& n : chain) n->start();
    sink.start();

    const std::vector<std::vector<host::PacketRef>> none;
    std::vector<std::vector<host::PacketRef>> inputs(1, std::vector<host::PacketRef>(1));
    uint64_t emitted = 0;
    const double wall0 = now_wall_ns(), cpu0 = process_cpu_ns();
    for (;;) {
      host::NodeInstance::Result r = source.process(none, 0);
      if (r.status == SACCADE_END_OF_STREAM) break;
      const int64_t ts = r.outputs[0]->timestamp_ns;
      inputs[0][0] = std::move(r.outputs[0]);
      for (auto& n : chain) {
        host::NodeInstance::Result out = n->process(inputs, ts);
        inputs[0][0] = std::move(out.outputs[0]);
      }
      sink.process(inputs, ts);
      inputs[0][0] = host::PacketRef();
      ++emitted;
    }
    const Cost c{now_wall_ns() - wall0, process_cpu_ns() - cpu0};
    if (emitted != frames)
      throw std::runtime_error("source emitted " + std::to_string(emitted) + " frames, expected " +
                               std::to_string(frames));
    return c;
  }

 private:
  std::shared_ptr<const host::NodeInfo> info(const std::string& id) {
    for (const auto* d : library_->descriptors())
      if (id == d->id) {
        auto i = std::make_shared<host::NodeInfo>();
        i->descriptor = d;
        i->library = library_;
        return i;
      }
    throw std::runtime_error(library_->path().string() + ": no node '" + id + "'");
  }
  static void set(host::ParamValues& p, const std::string& name, const std::string& value) {
    const std::string problem = p.set(name, value);
    if (!problem.empty()) throw std::runtime_error(problem);
  }
  static host::InstanceOptions options(const std::string& name) {
    host::InstanceOptions o;
    o.name = name;
    return o;
  }
  std::shared_ptr<host::Library> library_;
  std::shared_ptr<host::PacketFactory> packets_;
};

#if SACCADE_BENCH_HAVE_RUNNER
// ---------------------------------------------------------------------------------------------
// Saccade: the same graph (source -> 10 pass-through -> sink) run by the Runner in replay mode.
// ---------------------------------------------------------------------------------------------

class RunnerChain {
 public:
  RunnerChain(const std::string& plugin_path, uint32_t threads) : threads_(threads) {
    registry_.add_library(plugin_path);
  }

  // One run of `frames` frames through `nodes` pass-through nodes; the Runner (and so every
  // instance) is built before the clock starts.
  Cost run(uint64_t frames, int nodes) {
    host::GraphSpec graph;
    graph.name = "dispatch";
    graph.mode = host::Mode::replay;
    graph.threads = threads_;
    host::add_node(graph, registry_, "source", "saccade.bench.frames",
                   {{"frames", std::to_string(frames)},
                    {"fill", "false"},
                    {"width", std::to_string(kWidth)},
                    {"height", std::to_string(kHeight)}});
    std::string previous = "source.image";
    for (int k = 0; k < nodes; ++k) {
      const std::string name = "pass" + std::to_string(k + 1);
      host::add_node(graph, registry_, name, "saccade.bench.passthrough");
      host::add_edge(graph, previous, name + ".in");
      previous = name + ".out";
    }
    host::add_node(graph, registry_, "sink", "saccade.bench.discard");
    host::add_edge(graph, previous, "sink.in");

    host::RunOptions options;
    options.threads = threads_;
    options.mode = host::Mode::replay;
    host::Runner runner(std::move(graph), options);
    const double wall0 = now_wall_ns(), cpu0 = process_cpu_ns();
    runner.run();
    const Cost c{now_wall_ns() - wall0, process_cpu_ns() - cpu0};
    const host::RunProfile profile = runner.profile();
    for (const auto& n : profile.nodes)
      if (n.name == "sink" && n.calls != frames)
        throw std::runtime_error("runner: the sink received " + std::to_string(n.calls) +
                                 " frames, expected " + std::to_string(frames));
    return c;
  }

 private:
  host::Registry registry_;
  uint32_t threads_;
};
#endif

// ---------------------------------------------------------------------------------------------
// GStreamer: gst-launch-1.0 with and without 10 identity elements.
// ---------------------------------------------------------------------------------------------

// Path of an executable (absolute, relative with '/', or looked up in PATH), or "" if absent.
std::string find_executable(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string candidate =
        (end > start ? dirs.substr(start, end - start) : std::string(".")) + "/" + name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return "";
}

// Runs one pipeline to completion; wall time and the child's CPU time.
Cost run_gst(const std::string& gst, uint64_t buffers, int identities) {
  std::vector<std::string> args = {gst,
                                   "-q",
                                   "fakesrc",
                                   "num-buffers=" + std::to_string(buffers),
                                   "sizetype=fixed",
                                   "sizemax=" + std::to_string(kWidth * kHeight),
                                   "filltype=nothing",
                                   "!"};
  for (int k = 0; k < identities; ++k) {
    args.push_back("identity");
    args.push_back("!");
  }
  args.push_back("fakesink");
  args.push_back("sync=false");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  const double wall0 = now_wall_ns();
  pid_t pid = 0;
  if (int e = posix_spawn(&pid, gst.c_str(), nullptr, nullptr, argv.data(), environ); e != 0)
    throw std::runtime_error("cannot start " + gst + ": " + std::strerror(e));
  int status = 0;
  rusage usage{};
  if (wait4(pid, &status, 0, &usage) != pid)
    throw std::runtime_error("waiting for " + gst + ": " + std::strerror(errno));
  const double wall = now_wall_ns() - wall0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(gst + " failed (status " + std::to_string(status) +
                             ") running the fakesrc ! identity ! fakesink pipeline");
  return Cost{wall, rusage_ns(usage)};
}

// Cost of one steady_clock read: a profiler timing each call pays it twice per call, and on a
// virtual machine's clock source (kvm-clock, hpet) it can exceed the dispatch cost itself.
double clock_read_ns() {
  constexpr int kReads = 1'000'000;
  int64_t sink = 0;
  const double t0 = now_wall_ns();
  for (int i = 0; i < kReads; ++i)
    sink += std::chrono::steady_clock::now().time_since_epoch().count() & 1;
  const double t = (now_wall_ns() - t0) / kReads;
  asm volatile("" : : "r"(sink));  // so the reads are not optimized away
  return t;
}

// ---------------------------------------------------------------------------------------------

void print_row(const char* what, const Figure& f, const char* unit) {
  std::printf("  %-34s %10llu %14.1f %14.1f   %s\n", what,
              static_cast<unsigned long long>(f.items), median(f.cpu_ns), median(f.wall_ns), unit);
}

uint64_t parse_count(const std::string& flag, const char* text) {
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (!text[0] || *end || v == 0)
    throw std::invalid_argument(flag + " expects a positive integer, got '" + text + "'");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(a + " expects a value");
      return argv[++i];
    };
    if (a == "--frames") o.frames = parse_count(a, value());
    else if (a == "--gst-buffers") o.gst_buffers = parse_count(a, value());
    else if (a == "--repetitions") o.repetitions = int(std::min<uint64_t>(parse_count(a, value()), 1000));
    else if (a == "--threads") o.threads = uint32_t(std::min<uint64_t>(parse_count(a, value()), 256));
    else if (a == "--plugin") o.plugin = value();
    else if (a == "--gst-launch") o.gst_launch = value();
    else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: saccade_bench_dispatch [--frames N] [--gst-buffers N] [--repetitions R]\n"
          "                              [--threads N] [--plugin LIB] [--gst-launch PATH]\n"
          "  --frames N        frames per saccade run (default: calibrated to ~1 s)\n"
          "  --gst-buffers N   buffers per gst-launch-1.0 run (default: calibrated to ~1 s)\n"
          "  --repetitions R   repetitions; medians are reported (default 5)\n"
          "  --threads N       runner worker threads (default 1)\n"
          "  --plugin LIB      the benchmark nodes library (default: the one built with this)\n"
          "  --gst-launch PATH gst-launch-1.0 to use (default: from PATH)\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "' (see --help)");
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    std::printf("dispatch benchmark: chain of %d pass-through nodes, %ux%u GRAY8, "
                "%d repetitions, medians\n",
                kChainLength, kWidth, kHeight, o.repetitions);
    std::printf("  %-34s %10s %14s %14s\n", "", "frames", "CPU ns", "wall ns");

    // Saccade through NodeInstance.
    InstanceChain instances(o.plugin);
    const uint64_t frames =
        o.frames ? o.frames
                 : calibrate(10000, o.target_seconds, 1000, 50'000'000,
                             [&](uint64_t n) { return instances.run(n, kChainLength); });
    const Figure direct = difference(
        o.repetitions, frames, [&] { return instances.run(frames, kChainLength); },
        [&] { return instances.run(frames, 0); });
    print_row("NodeInstance chain (no scheduler)", direct, "per node per frame");
#if SACCADE_BENCH_HAVE_RUNNER
    RunnerChain runner(o.plugin, o.threads);
    const uint64_t runner_frames =
        o.frames ? o.frames
                 : calibrate(10000, o.target_seconds, 1000, 50'000'000,
                             [&](uint64_t n) { return runner.run(n, kChainLength); });
    const Figure scheduled = difference(
        o.repetitions, runner_frames, [&] { return runner.run(runner_frames, kChainLength); },
        [&] { return runner.run(runner_frames, 0); });
    const std::string runner_what =
        "Runner, replay, " + std::to_string(o.threads) + " thread" + (o.threads > 1 ? "s" : "");
    print_row(runner_what.c_str(), scheduled, "per node per frame");
    const Figure& ours = scheduled;
    const std::string ours_what = runner_what;
#else
    std::printf("  %-34s %s\n", "Runner", "not built (no saccade/host/runner.hpp)");
    const Figure& ours = direct;
    const std::string ours_what = "NodeInstance chain, no runner";
#endif

    // GStreamer.
    std::optional<Figure> gst;
    const std::string gst_path = find_executable(o.gst_launch);
    if (!gst_path.empty()) {
      const uint64_t buffers =
          o.gst_buffers ? o.gst_buffers
                        : calibrate(10000, o.target_seconds, 1000, 50'000'000,
                                    [&](uint64_t n) { return run_gst(gst_path, n, kChainLength); });
      gst = difference(
          o.repetitions, buffers, [&] { return run_gst(gst_path, buffers, kChainLength); },
          [&] { return run_gst(gst_path, buffers, 0); });
      print_row("gst-launch-1.0 identity", *gst, "per element per buffer");
    }

    std::printf("  %-34s %10s %14s %14.1f   %s\n", "steady_clock::now()", "", "",
                clock_read_ns(), "per read (for reference)");

    std::printf("\n");
    const double x = median(ours.cpu_ns);
    std::printf("saccade dispatch: %.1f ns/node/frame (median of %d, CPU time, %s)\n", x,
                o.repetitions, ours_what.c_str());
    if (gst) {
      const double y = median(gst->cpu_ns);
      std::printf("gstreamer identity: %.1f ns/element/buffer (median of %d, CPU time)\n", y,
                  o.repetitions);
      if (y > 0)
        std::printf("ratio: %.2f (saccade / gstreamer)\n", x / y);
      else
        std::printf("ratio: n/a (gstreamer figure not positive: the machine is too noisy)\n");
    } else {
      std::printf("gstreamer: not installed (install gstreamer1.0-tools)\n");
      std::printf("ratio: n/a (gstreamer not installed)\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saccade_bench_dispatch: %s\n", e.what());
    return 1;
  }
}
