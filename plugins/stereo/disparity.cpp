// saccade.stereo.disparity — disparity of a rectified stereo pair with OpenCV's semi-global
// (cv::StereoSGBM, Hirschmüller) or block matcher (cv::StereoBM): the first step of the people
// detection of Aguirre et al. §2 ("a disparity image containing the points matched in both
// images"; 320x240 with sub-pixel interpolation in their §4).
//
// Ports: in `left`, `right` (GRAY8, BGR8 or RGB8, rectified: rows aligned, same size and
//        format; color is converted to gray first) → out `disparity` (GRAY32F, left image
//        geometry, disparity in pixels with OpenCV's 1/16 px sub-pixel steps; 0 = no disparity:
//        unmatched, filtered out, or in the `min_disparity + num_disparities` columns at the
//        left border the matcher cannot search unless `pad_left`; the left image's intrinsics
//        are copied).
// Params (OpenCV's names in snake case, its meanings and ranges; the defaults suit 320x240):
//   algorithm            enum sgbm|bm (default sgbm)
//   min_disparity        int px [0, 1024] (0); negative disparities are not supported, so that
//                        0 can mean "none"
//   num_disparities      int px [16, 1024] (48), a multiple of 16
//   block_size           int px [1, 255] (5), odd; bm needs >= 5
//   p1, p2               int (0, 0 = OpenCV's recommended 8·block² and 32·block²), sgbm; p2 > p1
//   disp12_max_diff      int px [-1, 1024] (1); -1 disables the left-right check; sgbm only
//                        (OpenCV 4.6's StereoBM check is not deterministic: bm runs without it)
//   pre_filter_cap       int [1, 63] (31)
//   uniqueness_ratio     int % [0, 100] (10)
//   speckle_window_size  int px [0, 10000] (100); 0 disables speckle filtering
//   speckle_range        int px [0, 64] (2)
//   mode                 enum sgbm|hh|sgbm_3way|hh4 (sgbm), sgbm only
//   pre_filter_type      enum xsobel|normalized_response (xsobel), bm only
//   pre_filter_size      int px [5, 255] (9), odd, bm only
//   texture_threshold    int [0, 1<<20] (10), bm only
//   pad_left             bool (false): pad both images on the left by min_disparity +
//                        num_disparities black columns before matching and crop the result,
//                        so that the border columns get the disparities they can have: a
//                        pixel in column x is matched at disparities up to x (its match lies
//                        at x - d in the right image); larger ones, which would match the
//                        padding, are set to 0. Costs the matcher that many columns more.
//
//   disparity:
//     plugin: saccade.stereo.disparity
//     inputs: { left: stereo.left, right: stereo.right }
//     params: { algorithm: sgbm, num_disparities: 48, block_size: 5 }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <stdexcept>
#include <string>

namespace saccade::stereo {
namespace {

constexpr const char* kNode = "saccade.stereo.disparity";

std::string param_error(const char* name, int64_t value, const std::string& rule) {
  return std::string(kNode) + ": param '" + name + "' = " + std::to_string(value) + ": " + rule;
}

class Disparity : public Node {
 public:
  static Description describe() {
    const std::vector<int32_t> formats = {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8,
                                          SACCADE_PIXEL_RGB8};
    return Description(kNode)
        .name("Stereo disparity")
        .version("1.0.0")
        .summary("Disparity of a rectified stereo pair (OpenCV StereoSGBM or StereoBM)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2")
        .tags({"stereo", "depth", "disparity"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("left", formats).doc("Rectified left image."))
        .input(Port::image("right", formats)
                   .doc("Rectified right image: same size and format as left."))
        .output(Port::image("disparity", {SACCADE_PIXEL_GRAY32F})
                    .doc("Disparity in pixels in the left image's geometry; 0 = no disparity."))
        .param(Param::Enum("algorithm", {"sgbm", "bm"}, "sgbm")
                   .doc("sgbm: cv::StereoSGBM (semi-global); bm: cv::StereoBM (block matching)."))
        .param(Param::Int("min_disparity", 0)
                   .range(0, 1024)
                   .unit("px")
                   .doc("Smallest disparity searched (OpenCV minDisparity)."))
        .param(Param::Int("num_disparities", 48)
                   .range(16, 1024)
                   .step(16)
                   .unit("px")
                   .doc("Number of disparities searched, a multiple of 16 (OpenCV "
                        "numDisparities); the nearest depth is f·B / (min + num - 1)."))
        .param(Param::Int("block_size", 5)
                   .range(1, 255)
                   .step(2)
                   .unit("px")
                   .doc("Matched block side, odd (OpenCV blockSize); bm needs at least 5."))
        .param(Param::Int("p1", 0)
                   .range(0, 1 << 24)
                   .doc("sgbm: penalty of a disparity change by 1 between neighbours; 0 = "
                        "8·block_size² (OpenCV's recommendation for one channel)."))
        .param(Param::Int("p2", 0)
                   .range(0, 1 << 24)
                   .doc("sgbm: penalty of a larger disparity change, > p1; 0 = 32·block_size²."))
        .param(Param::Int("disp12_max_diff", 1)
                   .range(-1, 1024)
                   .unit("px")
                   .doc("sgbm: largest left-right disparity difference kept (OpenCV "
                        "disp12MaxDiff); -1 disables the check. bm runs without the check."))
        .param(Param::Int("pre_filter_cap", 31)
                   .range(1, 63)
                   .doc("Truncation of the prefiltered pixel values (OpenCV preFilterCap)."))
        .param(Param::Int("uniqueness_ratio", 10)
                   .range(0, 100)
                   .unit("%")
                   .doc("Margin by which the best cost must beat the second best (OpenCV "
                        "uniquenessRatio)."))
        .param(Param::Int("speckle_window_size", 100)
                   .range(0, 10000)
                   .unit("px")
                   .doc("Largest smooth disparity region treated as speckle and removed; 0 "
                        "disables the filter (OpenCV speckleWindowSize)."))
        .param(Param::Int("speckle_range", 2)
                   .range(0, 64)
                   .unit("px")
                   .doc("Largest disparity variation within a connected region (OpenCV "
                        "speckleRange)."))
        .param(Param::Enum("mode", {"sgbm", "hh", "sgbm_3way", "hh4"}, "sgbm")
                   .doc("sgbm: OpenCV StereoSGBM mode (MODE_SGBM, MODE_HH full 8-path, "
                        "MODE_SGBM_3WAY, MODE_HH4)."))
        .param(Param::Enum("pre_filter_type", {"xsobel", "normalized_response"}, "xsobel")
                   .doc("bm: prefilter (OpenCV PREFILTER_XSOBEL or PREFILTER_NORMALIZED_RESPONSE)."))
        .param(Param::Int("pre_filter_size", 9)
                   .range(5, 255)
                   .step(2)
                   .unit("px")
                   .doc("bm: prefilter window side, odd (OpenCV preFilterSize)."))
        .param(Param::Int("texture_threshold", 10)
                   .range(0, 1 << 20)
                   .doc("bm: blocks with less texture than this get no disparity (OpenCV "
                        "textureThreshold)."))
        .param(Param::Bool("pad_left", false)
                   .doc("Pad both images on the left by min_disparity + num_disparities black "
                        "columns before matching, so that the left border gets disparities up "
                        "to its column instead of none."));
  }

  explicit Disparity(const Params& p) {
    const int64_t num = p.get_int("num_disparities"), block = p.get_int("block_size");
    const bool bm = p.get_enum_label("algorithm") == "bm";
    if (num % 16 != 0) throw std::invalid_argument(param_error("num_disparities", num, "must be a multiple of 16"));
    if (block % 2 == 0) throw std::invalid_argument(param_error("block_size", block, "must be odd"));
    if (bm && block < 5)
      throw std::invalid_argument(param_error("block_size", block, "must be at least 5 with algorithm 'bm'"));
    const int64_t filter_size = p.get_int("pre_filter_size");
    if (filter_size % 2 == 0)
      throw std::invalid_argument(param_error("pre_filter_size", filter_size, "must be odd"));
    int64_t p1 = p.get_int("p1"), p2 = p.get_int("p2");
    if (p1 == 0) p1 = 8 * block * block;
    if (p2 == 0) p2 = 32 * block * block;
    if (!bm && p2 <= p1)
      throw std::invalid_argument(std::string(kNode) + ": param 'p2' = " + std::to_string(p2) +
                                  " must exceed param 'p1' = " + std::to_string(p1));
    min_disparity_ = static_cast<int>(p.get_int("min_disparity"));
    if (p.get_bool("pad_left")) pad_ = min_disparity_ + static_cast<int>(num);
    const int speckle_window = static_cast<int>(p.get_int("speckle_window_size"));
    const int speckle_range = static_cast<int>(p.get_int("speckle_range"));
    if (bm) {
      auto m = cv::StereoBM::create(static_cast<int>(num), static_cast<int>(block));
      m->setMinDisparity(min_disparity_);
      m->setPreFilterType(p.get_enum_label("pre_filter_type") == "xsobel"
                              ? cv::StereoBM::PREFILTER_XSOBEL
                              : cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
      m->setPreFilterSize(static_cast<int>(filter_size));
      m->setPreFilterCap(static_cast<int>(p.get_int("pre_filter_cap")));
      m->setTextureThreshold(static_cast<int>(p.get_int("texture_threshold")));
      m->setUniquenessRatio(static_cast<int>(p.get_int("uniqueness_ratio")));
      m->setSpeckleWindowSize(speckle_window);
      m->setSpeckleRange(speckle_range);
      // OpenCV 4.6's StereoBM left-right check reads memory its first call leaves uninitialised
      // (a fresh process gives other disparities than later calls): bm runs without it.
      m->setDisp12MaxDiff(-1);
      matcher_ = m;
    } else {
      static const int modes[] = {cv::StereoSGBM::MODE_SGBM, cv::StereoSGBM::MODE_HH,
                                  cv::StereoSGBM::MODE_SGBM_3WAY, cv::StereoSGBM::MODE_HH4};
      matcher_ = cv::StereoSGBM::create(
          min_disparity_, static_cast<int>(num), static_cast<int>(block), static_cast<int>(p1),
          static_cast<int>(p2), static_cast<int>(p.get_int("disp12_max_diff")),
          static_cast<int>(p.get_int("pre_filter_cap")),
          static_cast<int>(p.get_int("uniqueness_ratio")), speckle_window, speckle_range,
          modes[p.get_enum("mode")]);
    }
  }

  void process(Context& ctx) {
    const ImageView left = ctx.image("left"), right = ctx.image("right");
    if (left.width() != right.width() || left.height() != right.height() ||
        left.format() != right.format())
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string(kNode) + ": inputs 'left' (" + describe_image(left) +
                      ") and 'right' (" + describe_image(right) +
                      ") must have the same size and pixel format");
    to_gray(cv_view(left), left.format(), gray_left_);
    to_gray(cv_view(right), right.format(), gray_right_);
    try {
      if (pad_ > 0) {
        cv::copyMakeBorder(gray_left_, padded_left_, 0, 0, pad_, 0, cv::BORDER_CONSTANT, 0);
        cv::copyMakeBorder(gray_right_, padded_right_, 0, 0, pad_, 0, cv::BORDER_CONSTANT, 0);
        matcher_->compute(padded_left_, padded_right_, padded_raw_);
        raw_ = padded_raw_.colRange(pad_, padded_raw_.cols);
      } else {
        matcher_->compute(gray_left_, gray_right_, raw_);
      }
    } catch (const cv::Exception& e) {
      throw Error(SACCADE_ERROR_BAD_INPUT, std::string(kNode) + ": inputs 'left'/'right' (" +
                                               describe_image(left) +
                                               "): OpenCV's matcher refused them: " + e.what());
    }
    OutputImage out = ctx.alloc_image("disparity", left.width(), left.height(),
                                      SACCADE_PIXEL_GRAY32F);
    if (left.has_intrinsics()) out.set_intrinsics(left.intrinsics());
    // OpenCV marks "no disparity" by (min_disparity - 1) * 16; anything below min_disparity * 16
    // is invalid. Fixed point with 4 fractional bits.
    // With padding, a disparity above the column would match the padding: none.
    const int16_t lowest = static_cast<int16_t>(min_disparity_ * 16);
    for (int y = 0; y < raw_.rows; ++y) {
      const int16_t* src = raw_.ptr<int16_t>(y);
      float* dst = out.row<float>(static_cast<uint32_t>(y));
      for (int x = 0; x < raw_.cols; ++x) {
        const bool valid = src[x] >= lowest && src[x] > 0 &&
                           (pad_ == 0 || src[x] <= 16 * x);
        dst[x] = valid ? static_cast<float>(src[x]) * (1.0f / 16.0f) : 0.0f;
      }
    }
  }

 private:
  static std::string describe_image(const ImageView& im) {
    return std::to_string(im.width()) + "x" + std::to_string(im.height()) + " " +
           format_name(im.format());
  }
  static void to_gray(const cv::Mat& in, int32_t format, cv::Mat& gray) {
    if (format == SACCADE_PIXEL_GRAY8)
      in.copyTo(gray);  // the matchers need continuous input; the packet may be padded
    else
      cv::cvtColor(in, gray, format == SACCADE_PIXEL_BGR8 ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
  }

  cv::Ptr<cv::StereoMatcher> matcher_;
  int min_disparity_ = 0;
  int pad_ = 0;  // columns of padding on the left (pad_left), 0 = none
  cv::Mat gray_left_, gray_right_, raw_, padded_left_, padded_right_, padded_raw_;
};

}  // namespace

SACCADE_NODE_CLASS(disparity_node, Disparity)

}  // namespace saccade::stereo
