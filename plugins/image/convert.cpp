// saccade.image.convert — converts an image to another pixel format.
//
// Ports: in `image` (any pixel format) → out `converted` (the format chosen by `to`).
// Params:
//   to     enum gray8|gray16|gray32f|rgb8|bgr8|depth16|depth32f (default gray8)
//   scale  float, default 0 = automatic: factor applied to the gray levels when the sample type
//          changes. Automatic maps the full ranges onto each other: GRAY8 [0, 255] ↔ GRAY16
//          [0, 65535] ↔ GRAY32F [0, 1]. Integer outputs are rounded and saturated.
// Conversions:
//   - among GRAY8, GRAY16, GRAY32F, RGB8, BGR8: color → gray uses OpenCV's cvtColor
//     (ITU-R BT.601 luma); gray → color replicates the gray level in the three channels;
//     RGB8 ↔ BGR8 swaps channels. Color ↔ non-8-bit gray goes through GRAY8.
//   - DEPTH16 (mm, 0 = no reading) ↔ DEPTH32F (m, NaN = no reading): no reading maps to no
//     reading; depths beyond 65.535 m, negative or infinite become 0 (no reading) in DEPTH16.
//   - depth ↔ gray/color is refused (SACCADE_ERROR_UNSUPPORTED): depth is not an intensity.
//   - the same format forwards the input packet unchanged, without a copy.
// Intrinsics are carried over.
//
//   gray:
//     plugin: saccade.image.convert
//     inputs: { image: camera.color }
//     params: { to: gray32f }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace saccade::image {
namespace {

constexpr int32_t kFormats[] = {SACCADE_PIXEL_GRAY8,   SACCADE_PIXEL_GRAY16, SACCADE_PIXEL_GRAY32F,
                                SACCADE_PIXEL_RGB8,    SACCADE_PIXEL_BGR8,   SACCADE_PIXEL_DEPTH16,
                                SACCADE_PIXEL_DEPTH32F};

bool is_depth(int32_t f) { return f == SACCADE_PIXEL_DEPTH16 || f == SACCADE_PIXEL_DEPTH32F; }
bool is_color(int32_t f) { return f == SACCADE_PIXEL_RGB8 || f == SACCADE_PIXEL_BGR8; }

// Value of full white in a gray format, for the automatic scale.
double full_scale(int32_t f) {
  switch (f) {
    case SACCADE_PIXEL_GRAY16: return 65535.0;
    case SACCADE_PIXEL_GRAY32F: return 1.0;
    default: return 255.0;
  }
}

class Convert : public Node {
 public:
  static Description describe() {
    const std::vector<int32_t> all(std::begin(kFormats), std::end(kFormats));
    return Description("saccade.image.convert")
        .name("Convert pixel format")
        .version("1.0.0")
        .summary("Color to gray and back, RGB/BGR, gray sample types, DEPTH16 <-> DEPTH32F")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "conversion"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", all).doc("Image to convert."))
        .output(Port::image("converted", all).doc("The image in the format chosen by `to`."))
        .param(Param::Enum("to", {"gray8", "gray16", "gray32f", "rgb8", "bgr8", "depth16",
                                  "depth32f"},
                           "gray8")
                   .doc("Pixel format of the output."))
        .param(Param::Float("scale", 0.0)
                   .min(0.0)
                   .doc("Factor applied to gray levels when the sample type changes; 0 maps "
                        "full ranges (GRAY8 255 = GRAY16 65535 = GRAY32F 1.0)."));
  }

  explicit Convert(const Params& p)
      : to_(kFormats[p.get_enum("to")]), scale_(p.get_float("scale")) {}

  void process(Context& ctx) {
    const Packet packet = ctx.input("image").latest();
    const ImageView in = packet.image();
    const int32_t from = in.format();
    if (from == to_) {
      ctx.forward("converted", packet);
      return;
    }
    if (is_depth(from) != is_depth(to_))
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  std::string("input 'image': cannot convert ") + format_name(from) + " to " +
                      format_name(to_) + "; depth converts only between DEPTH16 and DEPTH32F");

    OutputImage out = ctx.alloc_image("converted", in.width(), in.height(), to_);
    if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
    const cv::Mat src = cv_view(in);
    cv::Mat dst = cv_view(out);

    if (is_depth(from)) {
      depth(in, out);
    } else if (is_color(from) && is_color(to_)) {
      cv::cvtColor(src, dst, cv::COLOR_RGB2BGR);  // the same swap both ways
    } else if (is_color(from)) {
      const int code = from == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY;
      if (to_ == SACCADE_PIXEL_GRAY8) {
        cv::cvtColor(src, dst, code);
      } else {
        cv::cvtColor(src, gray8_, code);
        gray8_.convertTo(dst, dst.type(), factor(SACCADE_PIXEL_GRAY8, to_));
      }
    } else if (is_color(to_)) {
      const int code = to_ == SACCADE_PIXEL_RGB8 ? cv::COLOR_GRAY2RGB : cv::COLOR_GRAY2BGR;
      if (from == SACCADE_PIXEL_GRAY8) {
        cv::cvtColor(src, dst, code);
      } else {
        src.convertTo(gray8_, CV_8U, factor(from, SACCADE_PIXEL_GRAY8));
        cv::cvtColor(gray8_, dst, code);
      }
    } else {
      src.convertTo(dst, dst.type(), factor(from, to_));
    }
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "convert: OpenCV reallocated the output buffer");
  }

 private:
  double factor(int32_t from, int32_t to) const {
    return scale_ > 0 ? scale_ : full_scale(to) / full_scale(from);
  }

  static void depth(const ImageView& in, const OutputImage& out) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (uint32_t y = 0; y < in.height(); ++y) {
      if (in.format() == SACCADE_PIXEL_DEPTH16) {
        const uint16_t* s = in.row<uint16_t>(y);
        float* d = out.row<float>(y);
        for (uint32_t x = 0; x < in.width(); ++x) d[x] = s[x] == 0 ? nan : s[x] * 0.001f;
      } else {
        const float* s = in.row<float>(y);
        uint16_t* d = out.row<uint16_t>(y);
        for (uint32_t x = 0; x < in.width(); ++x) {
          const float mm = std::round(s[x] * 1000.0f);
          // NaN fails both comparisons and becomes 0 as well.
          d[x] = (mm >= 1.0f && mm <= 65535.0f) ? static_cast<uint16_t>(mm) : 0;
        }
      }
    }
  }

  int32_t to_;
  double scale_;
  cv::Mat gray8_;  // intermediate for color <-> 16/32-bit gray, reused between frames
};

}  // namespace

SACCADE_NODE_CLASS(convert_node, Convert)

}  // namespace saccade::image
