// saccade.image.resize — scales an image to a given size (OpenCV cv::resize).
//
// Ports: in `image` (any pixel format) → out `resized` (same format, new size).
// Params:
//   width          int px, 0 = from height keeping the aspect ratio (default 320)
//   height         int px, 0 = from width keeping the aspect ratio (default 0)
//                  (width and height may not both be 0)
//   interpolation  enum area|linear|nearest|cubic (default area)
// Depth images (DEPTH16, DEPTH32F) are always resized with nearest-neighbour, whatever
// `interpolation` says: blending a reading with a no-reading pixel (0 mm or NaN) would invent
// depths that were never measured. Intrinsics are scaled with the image (pixel-centre
// convention: c' = (c + 0.5) * s - 0.5). An input already of the output size is forwarded
// unchanged.
//
//   small:
//     plugin: saccade.image.resize
//     inputs: { image: camera.color }
//     params: { width: 160, height: 120, interpolation: area }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace saccade::image {
namespace {

constexpr int kInterpolations[] = {cv::INTER_AREA, cv::INTER_LINEAR, cv::INTER_NEAREST,
                                   cv::INTER_CUBIC};
constexpr int64_t kMaxSide = 16384;

class Resize : public Node {
 public:
  static Description describe() {
    return Description("saccade.image.resize")
        .name("Resize")
        .version("1.0.0")
        .summary("Scales an image to a given width and height")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "geometry"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image").doc("Image to resize; any pixel format."))
        .output(Port::image("resized").doc("The resized image, in the input's pixel format."))
        .param(Param::Int("width", 320)
                   .range(0, kMaxSide)
                   .unit("px")
                   .doc("Output width; 0 = computed from `height`, keeping the aspect ratio."))
        .param(Param::Int("height", 0)
                   .range(0, kMaxSide)
                   .unit("px")
                   .doc("Output height; 0 = computed from `width`, keeping the aspect ratio."))
        .param(Param::Enum("interpolation", {"area", "linear", "nearest", "cubic"}, "area")
                   .doc("Resampling filter (area is best for shrinking). Depth images always use "
                        "nearest so that no-reading pixels are not blended."));
  }

  explicit Resize(const Params& p)
      : width_(p.get_int("width")),
        height_(p.get_int("height")),
        interpolation_(kInterpolations[p.get_enum("interpolation")]) {
    if (width_ == 0 && height_ == 0)
      throw std::invalid_argument("params 'width' and 'height' are both 0; set at least one");
  }

  void process(Context& ctx) {
    const Packet packet = ctx.input("image").latest();
    const ImageView in = packet.image();
    uint32_t w = static_cast<uint32_t>(width_), h = static_cast<uint32_t>(height_);
    if (w == 0) w = scaled_side(h, in.width(), in.height());
    if (h == 0) h = scaled_side(w, in.height(), in.width());
    if (w == in.width() && h == in.height()) {
      ctx.forward("resized", packet);
      return;
    }
    const bool depth =
        in.format() == SACCADE_PIXEL_DEPTH16 || in.format() == SACCADE_PIXEL_DEPTH32F;
    OutputImage out = ctx.alloc_image("resized", w, h, in.format());
    cv::Mat dst = cv_view(out);
    cv::resize(cv_view(in), dst, dst.size(), 0, 0, depth ? cv::INTER_NEAREST : interpolation_);
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "resize: OpenCV reallocated the output buffer");
    if (in.has_intrinsics()) {
      const double sx = double(w) / in.width(), sy = double(h) / in.height();
      saccade_intrinsics_t k = in.intrinsics();
      k.fx *= sx;
      k.fy *= sy;
      k.cx = (k.cx + 0.5) * sx - 0.5;
      k.cy = (k.cy + 0.5) * sy - 0.5;
      out.set_intrinsics(k);
    }
  }

 private:
  // The missing side for a given one, keeping the input's aspect ratio; at least 1 px.
  static uint32_t scaled_side(uint32_t given, uint32_t side, uint32_t other_side) {
    const double v = std::round(double(given) * side / other_side);
    return static_cast<uint32_t>(std::clamp(v, 1.0, double(kMaxSide)));
  }

  int64_t width_, height_;
  int interpolation_;
};

}  // namespace

SACCADE_NODE_CLASS(resize_node, Resize)

}  // namespace saccade::image
