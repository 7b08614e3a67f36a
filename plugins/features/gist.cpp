// saccade.features.gist — holistic gist features of a whole image for place recognition (the
// BIRON gist place-recognition paper, §3.1; classified by saccade.classify.adaboost, §3.2):
// 11 oriented edge filters, 1 corner filter and the intensity, each reduced on 46 patches to
// its energy (mean r²) and kurtosis (mean r⁴): 1196 features (gist_features.hpp lists the
// filters, the patch layout and the index order).
//
// The image is converted to gray (BT.601) with intensities in [0, 1] (8 bit / 255, 16 bit /
// 65535, float as is), then resized to the working size (cv::INTER_AREA; the aspect ratio is
// not kept): features do not depend on the camera's resolution, and the cost hardly does.
//
// Ports:
//   in  `image`     image (GRAY8, GRAY16, GRAY32F, RGB8, BGR8); every pixel finite
//   out `features`  vector of F values: all 1196, or the model's used features; element names
//                   with `names`
// Params:
//   width, height   int px in [16, 4096] (default 160 × 120): working size; the default, a
//                   quarter of VGA, makes the 3–9 px filters span 2–6 % of the image width
//                   (coarse structure: the gist) and costs under a millisecond
//   model           path, default "" (all features): a saccade.classify.adaboost model file;
//                   only its `used` features are computed (only the channels and patches they
//                   need), in the ascending order of the `used` line; its `feature_count` must
//                   be 1196
//   names           bool (default false): name each element, e.g. "edge5_45 g3 r1c2 e4"
//
//   gist:
//     plugin: saccade.features.gist
//     inputs: { image: camera.image }
//     params: { model: models/biron_places.txt }
#include "adaboost_used.hpp"
#include "gist_features.hpp"

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

namespace saccade::features {
namespace gist_node_detail {

class Gist : public Node {
 public:
  static Description describe() {
    return Description("saccade.features.gist")
        .name("Gist features")
        .version("1.0.0")
        .summary("Holistic scene features: energy and kurtosis of 12 filters and the intensity "
                 "on 46 patches (1196)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "features", "classification", "place recognition"})
        .paper("BIRON active vision-based place recognition with gist features, Section 3.1")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_RGB8,
                                     SACCADE_PIXEL_BGR8})
                   .doc("The scene; color is converted to gray, intensities to [0, 1]."))
        .output(Port::of("features", SACCADE_TYPE_VECTOR)
                    .doc("The 1196 gist features, or the model's used ones, in index order."))
        .param(Param::Int("width", 160).range(kGistMinSize, 4096).unit("px").doc(
            "Working width the image is resized to before filtering."))
        .param(Param::Int("height", 120).range(kGistMinSize, 4096).unit("px").doc(
            "Working height the image is resized to before filtering."))
        .param(Param::Path("model", "").doc(
            "AdaBoost model file: compute only its used features, in ascending index order."))
        .param(Param::Bool("names", false).doc("Name every element of the output vector."));
  }

  explicit Gist(const Params& p)
      : extractor_(cv::Size(int(p.get_int("width")), int(p.get_int("height"))),
                   selection(p.get_path("model"))),
        names_(p.get_bool("names")) {
    if (names_)
      for (uint32_t i : extractor_.selected()) name_table_.push_back(gist_feature_name(int(i)));
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    const cv::Mat image = cv_view(in);
    const cv::Mat& gray = working_gray(image, in.format());
    if (!cv::checkRange(gray))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'image': a pixel is not finite (NaN or infinite); gist features need "
                  "finite intensities");
    const uint32_t f = uint32_t(extractor_.selected().size());
    Output<saccade_vector_t> out = ctx.alloc_vector("features", f, names_);
    extractor_.compute(gray, out->data);
    if (names_)
      for (uint32_t k = 0; k < f; ++k)
        std::snprintf(out->names + size_t(k) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                      name_table_[k].c_str());
  }

 private:
  static std::vector<uint32_t> selection(const std::string& model) {
    if (!model.empty())
      return read_adaboost_used(model, kGistFeatures, "the gist feature set");
    std::vector<uint32_t> all(kGistFeatures);
    std::iota(all.begin(), all.end(), 0u);
    return all;
  }

  // The gray [0, 1] float image at the working size (a buffer of this node, or the input).
  const cv::Mat& working_gray(const cv::Mat& image, int32_t format) {
    const cv::Mat* gray = &image;
    if (format == SACCADE_PIXEL_RGB8 || format == SACCADE_PIXEL_BGR8) {
      cv::cvtColor(image, gray8_,
                   format == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      gray = &gray8_;
    }
    if (format != SACCADE_PIXEL_GRAY32F) {
      gray->convertTo(gray32_, CV_32F, format == SACCADE_PIXEL_GRAY16 ? 1.0 / 65535 : 1.0 / 255);
      gray = &gray32_;
    }
    if (gray->size() == extractor_.size()) return *gray;
    cv::resize(*gray, working_, extractor_.size(), 0, 0, cv::INTER_AREA);
    return working_;
  }

  GistExtractor extractor_;
  bool names_;
  std::vector<std::string> name_table_;
  cv::Mat gray8_, gray32_, working_;  // reused between calls
};

}  // namespace gist_node_detail

SACCADE_NODE_CLASS(gist_node, gist_node_detail::Gist)

}  // namespace saccade::features
