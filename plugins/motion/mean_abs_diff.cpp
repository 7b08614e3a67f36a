// saccade.motion.mean_abs_diff — fine motion of Ratajczak et al. 2016 §III.D.3, eq. (2): the
// absolute difference of consecutive frames (the gray reference images) at full resolution,
// averaged over kernel × kernel pixels, and a "fine motion detected" flag.
//
// Ports: in `image` (GRAY8, GRAY16, GRAY32F) → out `motion` (GRAY32F, the input's size, in the
//        input's gray units: mean |x_t − x_{t−1}| over the kernel window),
//        out `detected` (vector [detected, max], named: detected = 1 if the largest value of
//        `motion` is above `threshold`, else 0; max = that largest value).
// Params:
//   kernel     int px in [1, 63], odd: side of the box mean (default 7, the paper's N = 7)
//   threshold  float ≥ 0, input gray units (GRAY8: 0–255) (default 8): fine motion is detected
//              when max(motion) > threshold. Sensor noise left after the gray reference blend
//              (α = 0.8) gives box means of about 1–3 levels; a walking person's edges give
//              tens, so 8 separates them with margin. The paper learned its decision from data
//              (Table I) without giving the value.
// First frame (and after reset, or a change of size or format): there is no previous frame, so
// `motion` is all zero and `detected` is [0, 0] — an output every call keeps downstream sync
// simple, and zero maps are skipped by the fusion nodes as "no information".
// Border pixels average the mirrored neighbourhood (OpenCV's BORDER_REFLECT_101).
//
//   fine_motion:
//     plugin: saccade.motion.mean_abs_diff
//     inputs: { image: gray_reference.reference }
//     params: { kernel: 7, threshold: 8 }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::motion {
namespace {

void set_name(const saccade_vector_t& v, uint32_t index, const char* name) {
  if (v.names)
    std::strncpy(v.names + size_t(index) * SACCADE_NAME_SIZE, name, SACCADE_NAME_SIZE - 1);
}

class MeanAbsDiff : public Node {
 public:
  static Description describe() {
    return Description("saccade.motion.mean_abs_diff")
        .name("Mean absolute difference (fine motion)")
        .version("1.0.0")
        .summary("Box mean of |frame_t - frame_t-1| at full resolution, with a detection flag")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "motion"})
        .paper("R. Ratajczak, D. Pellerin, Q. Labourey, C. Garbay. A Fast Audiovisual Attention "
               "Model for Human Detection and Localization on a Companion Robot. VISUAL 2016, "
               "Section III.D.3, Eq. (2)")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Gray frame (e.g. the gray reference image)."))
        .output(Port::image("motion", {SACCADE_PIXEL_GRAY32F})
                    .doc("Box mean of |x_t - x_t-1| in the input's units; zero on the first "
                         "frame."))
        .output(Port::of("detected", SACCADE_TYPE_VECTOR)
                    .doc("[detected (1/0), max]: detected = max(motion) > threshold."))
        .param(Param::Int("kernel", 7)
                   .range(1, 63)
                   .unit("px")
                   .doc("Odd side of the box mean (paper: N = 7)."))
        .param(Param::Float("threshold", 8.0)
                   .min(0.0)
                   .doc("Fine motion is detected when the largest box mean exceeds this "
                        "(input gray units; GRAY8 0-255)."));
  }

  explicit MeanAbsDiff(const Params& p)
      : kernel_(static_cast<int>(p.get_int("kernel"))), threshold_(p.get_float("threshold")) {
    if (kernel_ % 2 == 0)
      throw std::invalid_argument("param 'kernel' = " + std::to_string(kernel_) +
                                  " must be odd (1, 3, 5, ... 63)");
  }

  void reset() {
    have_previous_ = false;
    previous_packet_.reset();
    previous_ = cv::Mat();
  }

  void process(Context& ctx) {
    const Packet packet = ctx.input(0u).latest();
    const ImageView in = packet.image();
    const cv::Mat src = cv_view(in);
    OutputImage out =
        ctx.alloc_image("motion", in.width(), in.height(), SACCADE_PIXEL_GRAY32F);
    if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
    cv::Mat dst = cv_view(out);
    double max = 0;
    if (have_previous_ && (previous_.size() != src.size() || previous_format_ != in.format())) {
      info(std::string("input changed from ") + format_name(previous_format_) + " " +
           std::to_string(previous_.cols) + "x" + std::to_string(previous_.rows) + " to " +
           format_name(in.format()) + " " + std::to_string(src.cols) + "x" +
           std::to_string(src.rows) + "; restarting from this frame");
      have_previous_ = false;
    }
    if (have_previous_ && in.format() == SACCADE_PIXEL_GRAY32F) {
      max = float_box_mean_abs_diff(src, previous_, dst);
    } else if (have_previous_) {
      cv::absdiff(src, previous_, difference_);
      cv::boxFilter(difference_, dst, CV_32F, cv::Size(kernel_, kernel_));
      if (!same_buffer(dst, out))
        throw Error(SACCADE_ERROR_INTERNAL, "mean_abs_diff: OpenCV reallocated the output");
      max = largest(dst);
    } else {
      dst.setTo(0);
    }
    // The previous frame is the input packet itself, kept (inputs are read-only): no copy.
    previous_packet_ = retain(packet);
    previous_ = cv_view(in);
    previous_format_ = in.format();
    have_previous_ = true;

    Output<saccade_vector_t> detected = ctx.alloc_vector("detected", 2, true);
    detected->data[0] = max > threshold_ ? 1.0f : 0.0f;
    detected->data[1] = float(max);
    set_name(*detected, 0, "detected");
    set_name(*detected, 1, "max");
  }

 private:
  // dst = box mean over kernel × kernel of |a − b| (float frames), borders as BORDER_REFLECT_101;
  // returns its largest value. By hand, as one pass over the frames in float, because
  // cv::absdiff, cv::boxFilter (which sums float rows in double) and the maximum take three:
  // row sums go to a ring of kernel + 1 rows, the column sums slide down by one add and one
  // subtract per pixel, and the maximum is taken on the way.
  double float_box_mean_abs_diff(const cv::Mat& a, const cv::Mat& b, cv::Mat& dst) {
    const int w = a.cols, h = a.rows, r = kernel_ / 2, k = kernel_;
    ring_.create(k + 1, w, CV_32FC1);
    padded_.resize(size_t(w + 2 * r));
    rows_.resize(size_t(std::max(k, 2)));  // a sliding row uses two: entering, leaving
    int summed = -1;  // the last source row summed into the ring (row j in slot j % (k + 1))
    auto sum_row = [&](int y) {
      const float* pa = a.ptr<float>(y);
      const float* pb = b.ptr<float>(y);
      float* d = padded_.data() + r;
      for (int x = 0; x < w; ++x) d[x] = std::abs(pa[x] - pb[x]);
      for (int i = 1; i <= r; ++i) {
        d[-i] = d[cv::borderInterpolate(-i, w, cv::BORDER_REFLECT_101)];
        d[w - 1 + i] = d[cv::borderInterpolate(w - 1 + i, w, cv::BORDER_REFLECT_101)];
      }
      const float* in = padded_.data();
      float* sum = ring_.ptr<float>(y % (k + 1));
      int x = 0;
#if CV_SIMD128
      for (; x + 4 <= w; x += 4) {
        cv::v_float32x4 acc = cv::v_load(in + x);
        for (int j = 1; j < k; ++j) acc = acc + cv::v_load(in + x + j);
        cv::v_store(sum + x, acc);
      }
#endif
      for (; x < w; ++x) {
        float acc = in[x];
        for (int j = 1; j < k; ++j) acc += in[x + j];
        sum[x] = acc;
      }
    };
    const float scale = 1.0f / float(k * k);
    float best = -std::numeric_limits<float>::infinity();
    column_.resize(size_t(w));
    float* acc = column_.data();
    auto source = [&](int row) {  // the ring row of source row `row`, reflected into [0, h)
      return ring_.ptr<float>(cv::borderInterpolate(row, h, cv::BORDER_REFLECT_101) % (k + 1));
    };
#if CV_SIMD128
    const cv::v_float32x4 vscale = cv::v_setall_f32(scale);
#endif
    for (int y = 0; y < h; ++y) {
      // The window's source rows, and the row leaving it, lie in [y - r - 1, y + r] ∩ [0, h).
      for (const int last = std::min(y + r, h - 1); summed < last;) sum_row(++summed);
      // The column sums slide down a row (one add, one subtract), re-summed exactly every
      // kRefresh rows so that float rounding cannot accumulate.
      const bool refresh = y % kRefresh == 0;
      if (refresh) {
        for (int i = 0; i < k; ++i) rows_[size_t(i)] = source(y - r + i);
      } else {
        rows_[0] = source(y + r);
        rows_[1] = source(y - r - 1);
      }
      float* out = dst.ptr<float>(y);
      int x = 0;
#if CV_SIMD128
      cv::v_float32x4 top = cv::v_setall_f32(best);
      for (; x + 4 <= w; x += 4) {
        cv::v_float32x4 sum;
        if (refresh) {
          sum = cv::v_load(rows_[0] + x);
          for (int i = 1; i < k; ++i) sum = sum + cv::v_load(rows_[size_t(i)] + x);
        } else {
          sum = cv::v_load(acc + x) + cv::v_load(rows_[0] + x) - cv::v_load(rows_[1] + x);
        }
        cv::v_store(acc + x, sum);
        const cv::v_float32x4 mean = sum * vscale;
        top = cv::v_max(top, mean);
        cv::v_store(out + x, mean);
      }
      best = std::max(best, cv::v_reduce_max(top));
#endif
      for (; x < w; ++x) {
        float sum;
        if (refresh) {
          sum = rows_[0][x];
          for (int i = 1; i < k; ++i) sum += rows_[size_t(i)][x];
        } else {
          sum = acc[x] + rows_[0][x] - rows_[1][x];
        }
        acc[x] = sum;
        out[x] = sum * scale;
        best = std::max(best, out[x]);
      }
    }
    return double(best);
  }

  // The largest value, as cv::minMaxLoc gives it for a finite map, in one pass without the
  // location bookkeeping (cv::minMaxLoc costs several times more at 640x480). OpenCV's
  // universal intrinsics: the compiler does not vectorize float max reductions by itself.
  static double largest(const cv::Mat& m) {
    float best = -std::numeric_limits<float>::infinity();
    for (int y = 0; y < m.rows; ++y) {
      const float* r = m.ptr<float>(y);
      int x = 0;
#if CV_SIMD128
      if (m.cols >= 8) {
        cv::v_float32x4 a = cv::v_load(r), b = cv::v_load(r + 4);
        for (x = 8; x + 8 <= m.cols; x += 8) {
          a = cv::v_max(a, cv::v_load(r + x));
          b = cv::v_max(b, cv::v_load(r + x + 4));
        }
        best = std::max(best, cv::v_reduce_max(cv::v_max(a, b)));
      }
#endif
      for (; x < m.cols; ++x) best = std::max(best, r[x]);
    }
    return double(best);
  }

  int kernel_;
  double threshold_;
  bool have_previous_ = false;
  int32_t previous_format_ = SACCADE_PIXEL_UNKNOWN;
  Retained previous_packet_;  // the previous input; previous_ is a view of it
  cv::Mat previous_, difference_;  // difference_ is reused between calls
  static constexpr int kRefresh = 16;
  cv::Mat ring_;                    // float path: row sums of the last kernel + 1 source rows
  std::vector<float> column_;       // float path: the window's column sums
  std::vector<float> padded_;       // float path: one row of |a − b| with its borders
  std::vector<const float*> rows_;  // float path: the window's rows in ring_
};

}  // namespace

SACCADE_NODE_CLASS(mean_abs_diff_node, MeanAbsDiff)

}  // namespace saccade::motion
