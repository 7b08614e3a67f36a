// Nodes of the dispatch benchmark: a GRAY8 frame source, a pass-through filter that forwards its
// input packet unchanged (no copy), and a sink that discards what it receives. Together they
// measure what the framework costs per node call, with no processing in the nodes.
#include <saccade/plugin.hpp>

#include <cstring>

namespace {

// Emits `frames` images with timestamps 1/fps apart, then END_OF_STREAM. Buffers come from the
// output pool, so in steady state the same buffer is reused. With fill=false the pixels are left
// as the pool hands them out (the benchmark measures dispatch, not filling 300 KB per frame).
class FrameSource : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.frames")
        .name("Benchmark frames")
        .version("1.0.0")
        .summary("Emits N GRAY8 frames with increasing timestamps")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"test", "benchmark"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(saccade::Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("the frames"))
        .param(saccade::Param::Int("frames", 100).range(1, 1e12).doc("frames before the end"))
        .param(saccade::Param::Int("width", 640).range(1, 16384).unit("px").doc("frame width"))
        .param(saccade::Param::Int("height", 480).range(1, 16384).unit("px").doc("frame height"))
        .param(saccade::Param::Float("fps", 30).range(0.001, 1e6).unit("Hz").doc("frame rate"))
        .param(saccade::Param::Bool("fill", true)
                   .doc("write the frame number into every pixel; false leaves the buffer as is"));
  }
  explicit FrameSource(const saccade::Params& p)
      : frames_(p.get_int("frames")),
        width_(static_cast<uint32_t>(p.get_int("width"))),
        height_(static_cast<uint32_t>(p.get_int("height"))),
        period_ns_(1e9 / p.get_float("fps")),
        fill_(p.get_bool("fill")) {}

  saccade_status_t process(saccade::Context& ctx) {
    if (frame_ >= frames_) return SACCADE_END_OF_STREAM;
    saccade::OutputImage out = ctx.alloc_image("image", width_, height_, SACCADE_PIXEL_GRAY8);
    if (fill_)
      for (uint32_t y = 0; y < height_; ++y)
        std::memset(out.row(y), static_cast<int>(frame_ & 0xff), width_);
    out.packet()->timestamp_ns = static_cast<int64_t>(static_cast<double>(frame_) * period_ns_);
    ++frame_;
    return SACCADE_OK;
  }
  void reset() { frame_ = 0; }

 private:
  int64_t frames_;
  uint32_t width_, height_;
  double period_ns_;
  bool fill_;
  int64_t frame_ = 0;
};

// Forwards its input packet, retained, to its output: the cheapest possible node. It still checks
// the packet is a well-formed image, as any real node would before passing it on.
class PassThrough : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.passthrough")
        .name("Pass-through")
        .version("1.0.0")
        .summary("Forwards its input packet unchanged (no copy)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"test", "benchmark"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::of("in", SACCADE_TYPE_IMAGE).doc("any image"))
        .output(saccade::Port::of("out", SACCADE_TYPE_IMAGE).doc("the same packet"));
  }
  void process(saccade::Context& ctx) {
    const saccade::Packet in = ctx.input(0u).latest();
    in.image();
    ctx.forward(0u, in);
  }
};

// Accepts images (checked to be well-formed) and drops them.
class Discard : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.discard")
        .name("Discard")
        .version("1.0.0")
        .summary("Accepts images and does nothing with them")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"test", "benchmark"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::of("in", SACCADE_TYPE_IMAGE).doc("any image"));
  }
  void process(saccade::Context& ctx) { ctx.image(0u); }
};

}  // namespace

SACCADE_PLUGIN("saccade-bench", "1.0.0", FrameSource, PassThrough, Discard);
