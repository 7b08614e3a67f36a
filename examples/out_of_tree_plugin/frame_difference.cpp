// org.example.frame_difference — a C++ node built out of tree against the installed Saccade SDK.
//
// Motion cue: the difference between each image and the previous one on the same input,
// out = scale * |x_t - x_{t-1}| (or the signed difference for GRAY32F with `absolute: false`).
// The first frame after start or reset, or after a change of size or format, gives zeros.
//
//   ports:  in  image  saccade.image GRAY8 | GRAY32F
//           out motion saccade.image, same format as the input
//   params: scale    float [0, 255] = 1   gain applied to the difference
//           absolute bool = true          |difference|; false keeps the sign (GRAY32F only)
//
//   nodes:
//     motion:
//       plugin: org.example.frame_difference
//       inputs: { image: camera.gray }
//       params: { scale: 4 }
//
// It shows what plugin.hpp does for an author: ports and params declared once as data, typed
// param access, a checked input view, a pooled output, and a previous frame kept across calls
// with retain() (released automatically by reset and destroy).
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

class FrameDifference : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("org.example.frame_difference")
        .name("Frame difference")
        .version("1.0.0")
        .summary("Scaled difference between consecutive images (a simple motion cue).")
        .vendor("Saccade examples")
        .license("Apache-2.0")
        .tags({"example", "image", "motion"})
        // Same input sequence, same outputs; no shared state between instances.
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY32F})
                   .doc("The image stream; rows may be padded."))
        .output(saccade::Port::image("motion", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY32F})
                    .doc("scale * |x_t - x_{t-1}|, in the input's pixel format."))
        .param(saccade::Param::Float("scale", 1.0).range(0.0, 255.0).step(0.5).doc(
            "Gain applied to the difference; GRAY8 results saturate at 255."))
        .param(saccade::Param::Bool("absolute", true).doc(
            "Take the absolute difference. Only GRAY32F can carry a sign, so false requires "
            "GRAY32F input."));
  }

  explicit FrameDifference(const saccade::Params& p)
      : scale_(static_cast<float>(p.get_float("scale"))), absolute_(p.get_bool("absolute")) {}

  // Forgets the previous frame, so the next one starts a new sequence.
  void reset() { previous_.reset(); }

  void process(saccade::Context& ctx) {
    const saccade::Packet packet = ctx.input("image").latest();
    const saccade::ImageView in = packet.image();  // checked: format, size, stride, data
    if (!absolute_ && in.format() != SACCADE_PIXEL_GRAY32F)
      // A bad packet for this configuration: say which port, which format, and why.
      throw saccade::Error(SACCADE_ERROR_BAD_INPUT,
                           std::string("input 'image': absolute: false needs GRAY32F, got ") +
                               saccade::format_name(in.format()));

    saccade::OutputImage out = ctx.alloc_image("motion", in.width(), in.height(), in.format());
    const bool restart = !previous_ || !same_shape(previous_.image(), in);
    const saccade::ImageView prev = restart ? in : previous_.image();
    for (uint32_t y = 0; y < in.height(); ++y) {
      if (in.format() == SACCADE_PIXEL_GRAY8) {
        uint8_t* dst = out.row(y);
        if (restart) {
          std::fill(dst, dst + in.width(), uint8_t{0});
          continue;
        }
        const uint8_t* a = in.row(y);
        const uint8_t* b = prev.row(y);
        for (uint32_t x = 0; x < in.width(); ++x) {
          const float d = scale_ * static_cast<float>(std::abs(int{a[x]} - int{b[x]}));
          dst[x] = static_cast<uint8_t>(std::min(d + 0.5f, 255.0f));
        }
      } else {
        float* dst = out.row<float>(y);
        if (restart) {
          std::fill(dst, dst + in.width(), 0.0f);
          continue;
        }
        const float* a = in.row<float>(y);
        const float* b = prev.row<float>(y);
        for (uint32_t x = 0; x < in.width(); ++x) {
          const float d = scale_ * (a[x] - b[x]);
          dst[x] = absolute_ ? std::fabs(d) : d;
        }
      }
    }
    if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
    // Keep this input for the next call: one reference, released when replaced or on reset.
    previous_ = packet.retain();
  }

 private:
  static bool same_shape(const saccade::ImageView& a, const saccade::ImageView& b) {
    return a.width() == b.width() && a.height() == b.height() && a.format() == b.format();
  }

  float scale_;
  bool absolute_;
  saccade::Retained previous_;
};

// Defines the library's only exported symbol, saccade_entry.
SACCADE_PLUGIN("example-frame-difference", "1.0.0", FrameDifference);
