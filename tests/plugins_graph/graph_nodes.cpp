// Test nodes for the graph runner (one library, libtest_graph.so): a counting source with a
// rate, frame count and optional real-time pacing, emitting a one-element vector and a GRAY8
// image per tick; a feedback source (a filter whose only input, a command, comes through a delay
// edge, so the runner steps it like a source); a vector
// pass-through, an image forwarder, an adder of two inputs (the second any number of packets), a
// slow sink, a JSON-lines recording sink, a node failing at a chosen frame, a forwarder
// offering counters (saccade.ext.counters/1) and one reporting the host's thread budget
// (saccade.ext.threads/1). Timestamps of the
// sources are start_ns + i * 1e9 / rate_hz, or the host clock when pacing in real time.
#include <saccade/plugin.hpp>

#include <atomic>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <thread>

namespace {

using saccade::Context;
using saccade::Description;
using saccade::Param;
using saccade::Params;
using saccade::Port;

int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

Description test_node(const char* id) {
  return Description(id).name(id).version("1.0.0").vendor("Saccade tests").license("Apache-2.0");
}

// Emits frames 0..count-1: value = [i], image = w x h GRAY8 filled with i % 256.
class Counter : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.counter")
        .summary("counting source")
        .kind(SACCADE_KIND_SOURCE)
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::of("value", SACCADE_TYPE_VECTOR).doc("[frame index]"))
        .output(Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("filled with index % 256"))
        .param(Param::Int("count", 10).min(0).doc("frames before end of stream; 0 = endless"))
        .param(Param::Float("rate_hz", 30).min(0.001).unit("Hz").doc("frame rate"))
        .param(Param::Int("start_ns", 0).doc("timestamp of frame 0"))
        .param(Param::Int("width", 4).range(1, 4096).unit("px").doc("image width"))
        .param(Param::Int("height", 4).range(1, 4096).unit("px").doc("image height"))
        .param(Param::Bool("realtime", false)
                   .doc("pace frames at rate_hz on the steady clock (TRY_AGAIN until due) and "
                        "stamp them with the host clock"));
  }
  explicit Counter(const Params& p)
      : count_(p.get_int("count")), period_ns_(int64_t(1e9 / p.get_float("rate_hz"))),
        start_ns_(p.get_int("start_ns")), width_(uint32_t(p.get_int("width"))),
        height_(uint32_t(p.get_int("height"))), realtime_(p.get_bool("realtime")) {}
  void start() {
    index_ = 0;
    first_ns_ = -1;
  }
  void reset() { start(); }
  saccade_status_t process(Context& ctx) {
    if (count_ > 0 && index_ >= count_) return SACCADE_END_OF_STREAM;
    int64_t ts = start_ns_ + index_ * period_ns_;
    if (realtime_) {
      const int64_t now = steady_now_ns();
      if (first_ns_ < 0) first_ns_ = now;
      if (now < first_ns_ + index_ * period_ns_) return SACCADE_TRY_AGAIN;
      ts = now_ns();
    }
    auto v = ctx.alloc_vector("value", 1, false);
    v->data[0] = float(index_);
    v.packet->timestamp_ns = ts;
    auto img = ctx.alloc_image("image", width_, height_, SACCADE_PIXEL_GRAY8);
    for (uint32_t y = 0; y < height_; ++y)
      for (uint32_t x = 0; x < width_; ++x) img.row(y)[x] = uint8_t(index_ % 256);
    img.packet()->timestamp_ns = ts;
    ++index_;
    return SACCADE_OK;
  }

 private:
  int64_t count_, period_ns_, start_ns_;
  uint32_t width_, height_;
  bool realtime_;
  int64_t index_ = 0, first_ns_ = -1;
};

// value = [10 * i + last command (or -1 without one)]: shows what the feedback edge delivered.
class FeedbackSource : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.feedback_source")
        .summary("source steered by a command input (a filter whose only input is delayed)")
        .kind(SACCADE_KIND_FILTER)
        .output(Port::of("value", SACCADE_TYPE_VECTOR).doc("[10 i + command]"))
        .input(Port::of("command", SACCADE_TYPE_VECTOR).optional().doc("[c], via a delay edge"))
        .param(Param::Int("count", 5).min(1).doc("frames"))
        .param(Param::Float("rate_hz", 10).min(0.001).unit("Hz").doc("frame rate"));
  }
  explicit FeedbackSource(const Params& p)
      : count_(p.get_int("count")), period_ns_(int64_t(1e9 / p.get_float("rate_hz"))) {}
  void start() { index_ = 0; }
  void reset() { index_ = 0; }
  saccade_status_t process(Context& ctx) {
    if (index_ >= count_) return SACCADE_END_OF_STREAM;
    const float command = ctx.has("command") ? ctx.input("command").latest().vector().data[0] : -1.f;
    auto v = ctx.alloc_vector("value", 1, false);
    v->data[0] = float(10 * index_) + command;
    v.packet->timestamp_ns = index_ * period_ns_;
    ++index_;
    return SACCADE_OK;
  }

 private:
  int64_t count_, period_ns_;
  int64_t index_ = 0;
};

// out = in * gain + offset, element-wise.
class Passthrough : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.passthrough")
        .summary("vector copy with gain and offset")
        .kind(SACCADE_KIND_FILTER)
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("in", SACCADE_TYPE_VECTOR).doc("values"))
        .output(Port::of("out", SACCADE_TYPE_VECTOR).doc("in * gain + offset"))
        .param(Param::Float("gain", 1).doc("factor"))
        .param(Param::Float("offset", 0).doc("added"));
  }
  explicit Passthrough(const Params& p) : gain_(p.get_float("gain")), offset_(p.get_float("offset")) {}
  void process(Context& ctx) {
    const saccade_vector_t& in = ctx.input("in").latest().vector();
    auto out = ctx.alloc_vector("out", in.count, false);
    for (uint32_t i = 0; i < in.count; ++i) out->data[i] = float(in.data[i] * gain_ + offset_);
  }

 private:
  double gain_, offset_;
};

// Forwards its GRAY8 input unchanged: the cheapest possible node, for dispatch-cost runs.
class ImageForward : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.image_forward")
        .summary("forwards an image")
        .kind(SACCADE_KIND_FILTER)
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("any GRAY8 image"))
        .output(Port::image("forwarded", {SACCADE_PIXEL_GRAY8}).doc("the same packet"));
  }
  void process(Context& ctx) { ctx.forward("forwarded", ctx.input("image").latest()); }
};

// sum = [a[0] + sum of b[0] over the packets of b, number of b packets].
class Adder : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.adder")
        .summary("adds a to every packet of b")
        .kind(SACCADE_KIND_FILTER)
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("a", SACCADE_TYPE_VECTOR).doc("trigger"))
        .input(Port::of("b", SACCADE_TYPE_VECTOR).optional().doc("any number of packets"))
        .output(Port::of("sum", SACCADE_TYPE_VECTOR).doc("[a0 + sum b0, count of b]"));
  }
  void process(Context& ctx) {
    float sum = ctx.input("a").latest().vector().data[0];
    const saccade::Input b = ctx.input("b");
    for (uint32_t i = 0; i < b.size(); ++i) sum += b[i].vector().data[0];
    auto out = ctx.alloc_vector("sum", 2, false);
    out->data[0] = sum;
    out->data[1] = float(b.size());
  }
};

// Sleeps on every packet.
class SlowSink : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.slow_sink")
        .summary("takes its time")
        .kind(SACCADE_KIND_SINK)
        .input(Port::of("in", SACCADE_TYPE_VECTOR).doc("anything"))
        .param(Param::Float("sleep_ms", 10).min(0).unit("ms").doc("time per packet"));
  }
  explicit SlowSink(const Params& p) : sleep_us_(int64_t(p.get_float("sleep_ms") * 1000)) {}
  void process(Context&) { std::this_thread::sleep_for(std::chrono::microseconds(sleep_us_)); }

 private:
  int64_t sleep_us_;
};

// One JSON line per call: {"t": ns, "seq": n, "v": [...], "n": packets} from the `in` input.
// Written through stdio's buffer; stop flushes and closes the file.
class JsonLinesSink : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.jsonl_sink")
        .summary("records vectors as JSON lines")
        .kind(SACCADE_KIND_SINK)
        .input(Port::of("in", SACCADE_TYPE_VECTOR).doc("recorded"))
        .param(Param::Path("path").required().doc("file written"));
  }
  explicit JsonLinesSink(const Params& p) : path_(p.get_path("path")) {}
  ~JsonLinesSink() { stop(); }
  void start() {
    file_ = std::fopen(path_.c_str(), "w");
    if (!file_) throw saccade::Error(SACCADE_ERROR_IO, "cannot write '" + path_ + "'");
  }
  void stop() {
    if (file_) std::fclose(file_);
    file_ = nullptr;
  }
  void process(Context& ctx) {
    const saccade::Input in = ctx.input("in");
    const saccade::Packet p = in.latest();
    const saccade_vector_t& v = p.vector();
    std::fprintf(file_, "{\"t\": %" PRId64 ", \"seq\": %" PRIu64 ", \"v\": [", p.timestamp_ns(), p.seq());
    for (uint32_t i = 0; i < v.count; ++i) std::fprintf(file_, "%s%.9g", i ? ", " : "", double(v.data[i]));
    std::fprintf(file_, "], \"n\": %u}\n", in.size());
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

// Passes vectors through and fails on frame `fail_at` (counted from 0).
class FailAt : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.fail_at")
        .summary("fails on purpose")
        .kind(SACCADE_KIND_FILTER)
        .input(Port::of("in", SACCADE_TYPE_VECTOR).doc("values"))
        .output(Port::of("out", SACCADE_TYPE_VECTOR).doc("the same packet"))
        .param(Param::Int("fail_at", 3).min(0).doc("frame that fails"));
  }
  explicit FailAt(const Params& p) : fail_at_(p.get_int("fail_at")) {}
  void process(Context& ctx) {
    if (index_++ == fail_at_)
      throw saccade::Error(SACCADE_ERROR_BAD_INPUT, "planted failure on frame " + std::to_string(fail_at_));
    ctx.forward("out", ctx.input("in").latest());
  }

 private:
  int64_t fail_at_;
  int64_t index_ = 0;
};

// Forwards vectors and counts them: seen = packets since create, multiples = those whose
// first element is a multiple of `every`. Read through saccade.ext.counters/1.
class Tally : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.tally")
        .summary("forwards and counts")
        .kind(SACCADE_KIND_FILTER)
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("in", SACCADE_TYPE_VECTOR).doc("values"))
        .output(Port::of("out", SACCADE_TYPE_VECTOR).doc("the same packet"))
        .param(Param::Int("every", 3).min(1).doc("counted in 'multiples' when in[0] % every == 0"));
  }
  explicit Tally(const Params& p) : every_(p.get_int("every")) {}
  void process(Context& ctx) {
    const saccade::Packet p = ctx.input("in").latest();
    seen_.fetch_add(1, std::memory_order_relaxed);
    const saccade_vector_t& v = p.vector();
    if (v.count > 0 && int64_t(v.data[0]) % every_ == 0) multiples_.fetch_add(1, std::memory_order_relaxed);
    ctx.forward("out", p);
  }
  std::vector<saccade::Counter> counters() const override {
    return {{"seen", seen_.load(std::memory_order_relaxed), "packets forwarded since create"},
            {"multiples", multiples_.load(std::memory_order_relaxed),
             "packets whose first value is a multiple of 'every'"}};
  }

 private:
  int64_t every_;
  std::atomic<uint64_t> seen_{0}, multiples_{0};
};

// out = [the host's thread budget as the node saw it at create], one per input packet.
class Threads : public saccade::Node {
 public:
  static Description describe() {
    return test_node("test.graph.threads")
        .summary("reports the host's thread budget")
        .kind(SACCADE_KIND_FILTER)
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("in", SACCADE_TYPE_VECTOR).doc("any vector: the trigger"))
        .output(Port::of("out", SACCADE_TYPE_VECTOR).doc("[saccade.ext.threads/1 count, 0 = none]"));
  }
  Threads() : threads_(host_threads()) {}
  void process(Context& ctx) {
    auto v = ctx.alloc_vector("out", 1, false);
    v->data[0] = float(threads_);
  }

 private:
  uint32_t threads_;
};

}  // namespace

SACCADE_PLUGIN("test-graph", "1.0.0", Counter, FeedbackSource, Passthrough, ImageForward, Adder,
               SlowSink, JsonLinesSink, FailAt, Tally, Threads);
