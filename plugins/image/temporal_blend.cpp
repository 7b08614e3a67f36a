// saccade.image.temporal_blend — running "reference image": ref = α·x + (1−α)·ref_prev, with
// ref = x on the first frame (Ratajczak et al. 2016, §III.C "Step 2 – Preprocessing", eq. (1):
// α = 0.8 for the grayscaled color stream, 0.2 for depth).
//
// Ports: in `image` (GRAY8, GRAY16, GRAY32F, RGB8, BGR8, DEPTH16, DEPTH32F)
//        → out `reference`.
// Output format:
//   - gray inputs, and color inputs with `grayscale`: GRAY32F in the input's gray-level units
//     (GRAY8 input → values in [0, 255]; no rescaling). Color is converted to gray with OpenCV's
//     cvtColor (ITU-R BT.601 luma) before blending, as the paper does.
//   - color inputs without `grayscale`: the input's color format, each channel blended in float
//     and rounded.
//   - depth inputs: DEPTH32F in metres. A pixel with no reading in the current frame (0 mm or
//     NaN) leaves the reference unchanged there, so holes do not drag the depth towards 0; a
//     pixel that has never had a reading stays NaN; the first reading of a pixel is taken as is.
// A change of size or pixel format restarts the reference from the current frame (logged).
// reset forgets the reference.
// Params:
//   alpha      float in [0, 1], weight of the current frame (default 0.8)
//   grayscale  bool, convert color input to gray before blending (default true)
//
//   reference:
//     plugin: saccade.image.temporal_blend
//     inputs: { image: camera.color }
//     params: { alpha: 0.8, grayscale: true }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

namespace saccade::image {
namespace {

class TemporalBlend : public Node {
 public:
  static Description describe() {
    return Description("saccade.image.temporal_blend")
        .name("Temporal blend")
        .version("1.0.0")
        .summary("Exponential running average of frames: ref = alpha*x + (1-alpha)*ref")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "preprocessing", "temporal"})
        .paper("R. Ratajczak, D. Pellerin, Q. Labourey, C. Garbay. A Fast Audiovisual Attention "
               "Model for Human Detection and Localization on a Companion Robot. VISUAL 2016, "
               "Section III.C, Eq. (1)")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_RGB8, SACCADE_PIXEL_BGR8,
                                     SACCADE_PIXEL_DEPTH16, SACCADE_PIXEL_DEPTH32F})
                   .doc("Current frame."))
        .output(Port::image("reference", {SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_DEPTH32F,
                                          SACCADE_PIXEL_RGB8, SACCADE_PIXEL_BGR8})
                    .doc("Reference image: GRAY32F for gray (or grayscaled) input in the input's "
                         "units, DEPTH32F in metres for depth, the input's format for color."))
        .param(Param::Float("alpha", 0.8)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Weight of the current frame; lower values average over more frames "
                        "(paper: 0.8 for gray, 0.2 for depth)."))
        .param(Param::Bool("grayscale", true)
                   .doc("Convert color input to gray (BT.601 luma) before blending."));
  }

  explicit TemporalBlend(const Params& p)
      : alpha_(static_cast<float>(p.get_float("alpha"))), grayscale_(p.get_bool("grayscale")) {}

  void reset() { have_ref_ = false; }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    const int32_t f = in.format();
    const bool depth = f == SACCADE_PIXEL_DEPTH16 || f == SACCADE_PIXEL_DEPTH32F;
    const bool color = f == SACCADE_PIXEL_RGB8 || f == SACCADE_PIXEL_BGR8;
    const int32_t out_format = depth                   ? SACCADE_PIXEL_DEPTH32F
                               : color && !grayscale_ ? f
                                                      : SACCADE_PIXEL_GRAY32F;
    if (f == SACCADE_PIXEL_DEPTH16 && have_ref_ && ref_format_ == f &&
        ref_.cols == int(in.width()) && ref_.rows == int(in.height())) {
      OutputImage out = ctx.alloc_image("reference", in.width(), in.height(), out_format);
      if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
      blend_depth16(cv_view(in), out);
      return;
    }
    const bool gray8 = f == SACCADE_PIXEL_GRAY8 || (color && grayscale_);
    if (gray8 && have_ref_ && ref_format_ == f && ref_.cols == int(in.width()) &&
        ref_.rows == int(in.height())) {
      const cv::Mat src = cv_view(in);
      if (color)
        cv::cvtColor(src, gray8_,
                     f == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      OutputImage out = ctx.alloc_image("reference", in.width(), in.height(), out_format);
      if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
      blend_gray8(color ? gray8_ : src, out);
      return;
    }
    to_float(in, color);

    if (have_ref_ && (ref_.size() != current_.size() || ref_format_ != f)) {
      info(std::string("input changed from ") + format_name(ref_format_) + " " +
           std::to_string(ref_.cols) + "x" + std::to_string(ref_.rows) + " to " +
           format_name(f) + " " + std::to_string(in.width()) + "x" +
           std::to_string(in.height()) + "; restarting the reference");
      have_ref_ = false;
    }
    if (!have_ref_) {
      current_.copyTo(ref_);
      ref_format_ = f;
      have_ref_ = true;
    } else if (depth) {
      blend_depth();
    } else {
      cv::addWeighted(current_, alpha_, ref_, 1.0f - alpha_, 0.0, ref_);
    }

    OutputImage out = ctx.alloc_image("reference", in.width(), in.height(), out_format);
    if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
    cv::Mat dst = cv_view(out);
    if (out_format == SACCADE_PIXEL_RGB8 || out_format == SACCADE_PIXEL_BGR8)
      ref_.convertTo(dst, dst.type());  // rounds and saturates
    else
      ref_.copyTo(dst);
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "temporal_blend: OpenCV reallocated the output");
  }

 private:
  // The current frame as float in current_ (depth: metres, NaN = no reading).
  void to_float(const ImageView& in, bool color) {
    const cv::Mat src = cv_view(in);
    if (in.format() == SACCADE_PIXEL_DEPTH16) {
      current_.create(src.rows, src.cols, CV_32FC1);
      const float nan = std::numeric_limits<float>::quiet_NaN();
      for (int y = 0; y < src.rows; ++y) {
        const uint16_t* s = src.ptr<uint16_t>(y);
        float* d = current_.ptr<float>(y);
        for (int x = 0; x < src.cols; ++x) d[x] = s[x] == 0 ? nan : s[x] * 0.001f;
      }
    } else if (color && grayscale_) {
      cv::cvtColor(src, gray8_,
                   in.format() == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      gray8_.convertTo(current_, CV_32F);
    } else {
      src.convertTo(current_, CV_MAKETYPE(CV_32F, src.channels()));
    }
  }

  void blend_depth() {
    for (int y = 0; y < ref_.rows; ++y) {
      const float* x = current_.ptr<float>(y);
      float* r = ref_.ptr<float>(y);
      for (int i = 0; i < ref_.cols; ++i) {
        if (std::isnan(x[i])) continue;  // no reading now: keep what we had
        r[i] = std::isnan(r[i]) ? x[i] : alpha_ * x[i] + (1.0f - alpha_) * r[i];
      }
    }
  }

  // ref = a·x + (1 − a)·ref for 8-bit gray x, written to ref_ and the output in one pass: by
  // hand because convertTo, addWeighted and copyTo take three passes over the float frame.
  void blend_gray8(const cv::Mat& src, OutputImage& out) {
    const float a = alpha_, b = 1.0f - alpha_;
    for (int y = 0; y < ref_.rows; ++y) {
      const uint8_t* s = src.ptr<uint8_t>(y);
      float* r = ref_.ptr<float>(y);
      float* d = out.row<float>(uint32_t(y));
      int i = 0;
#if CV_SIMD128
      const cv::v_float32x4 va = cv::v_setall_f32(a), vb = cv::v_setall_f32(b);
      // Eight pixels a step: v_load_expand reads 8 bytes with no alignment requirement
      // (v_load_expand_q would read 4 bytes as an int).
      for (; i + 8 <= ref_.cols; i += 8) {
        cv::v_uint32x4 low, high;
        cv::v_expand(cv::v_load_expand(s + i), low, high);
        const cv::v_float32x4 v0 = va * cv::v_cvt_f32(cv::v_reinterpret_as_s32(low)) +
                                   vb * cv::v_load(r + i);
        const cv::v_float32x4 v1 = va * cv::v_cvt_f32(cv::v_reinterpret_as_s32(high)) +
                                   vb * cv::v_load(r + i + 4);
        cv::v_store(r + i, v0);
        cv::v_store(r + i + 4, v1);
        cv::v_store(d + i, v0);
        cv::v_store(d + i + 4, v1);
      }
#endif
      for (; i < ref_.cols; ++i) {
        const float v = a * float(s[i]) + b * r[i];
        r[i] = v;
        d[i] = v;
      }
    }
  }

  // The steady DEPTH16 case in one pass (to_float, blend_depth and the copy to the output fused:
  // a third of the memory traffic at 640x480), with the same arithmetic (no fused multiply-add).
  // OpenCV's universal intrinsics: the compiler does not vectorize the selects by itself.
  void blend_depth16(const cv::Mat& src, OutputImage& out) {
    const float a = alpha_, b = 1.0f - alpha_;
    for (int y = 0; y < ref_.rows; ++y) {
      const uint16_t* s = src.ptr<uint16_t>(y);
      float* r = ref_.ptr<float>(y);
      float* d = out.row<float>(uint32_t(y));
      int i = 0;
#if CV_SIMD128
      const cv::v_float32x4 va = cv::v_setall_f32(a), vb = cv::v_setall_f32(b),
                            mm = cv::v_setall_f32(0.001f);
      const cv::v_uint32x4 zero = cv::v_setzero_u32();
      for (; i + 4 <= ref_.cols; i += 4) {
        const cv::v_uint32x4 raw = cv::v_load_expand(s + i);
        const cv::v_float32x4 x = cv::v_cvt_f32(cv::v_reinterpret_as_s32(raw)) * mm;
        const cv::v_float32x4 previous = cv::v_load(r + i);
        const cv::v_float32x4 mixed = va * x + vb * previous;
        const cv::v_float32x4 blended = cv::v_select(previous != previous, x, mixed);
        const cv::v_float32x4 v =
            cv::v_select(cv::v_reinterpret_as_f32(raw != zero), blended, previous);
        cv::v_store(r + i, v);
        cv::v_store(d + i, v);
      }
#endif
      for (; i < ref_.cols; ++i) {
        const float x = float(s[i]) * 0.001f, previous = r[i];
        float v = previous;                                        // no reading now: keep it
        if (s[i] != 0) v = previous != previous ? x : a * x + b * previous;  // NaN: first reading
        r[i] = v;
        d[i] = v;
      }
    }
  }

  float alpha_;
  bool grayscale_;
  bool have_ref_ = false;
  int32_t ref_format_ = SACCADE_PIXEL_UNKNOWN;
  cv::Mat ref_, current_, gray8_;  // reused between frames
};

}  // namespace

SACCADE_NODE_CLASS(temporal_blend_node, TemporalBlend)

}  // namespace saccade::image
