// Tests of saccade.fusion.weighted_sum through the plugin ABI, on hand-computed 2x2 cases.
#include <saccade/test/harness.hpp>

using namespace saccade::test;

namespace {
const char* kWeightedSumId = "saccade.fusion.weighted_sum";

cv::Mat weighted_m22(float a, float b, float c, float d) { return (cv::Mat_<float>(2, 2) << a, b, c, d); }
}  // namespace

TEST_CASE("weighted_sum: normalized after each addition, in port order") {
  Harness h;
  auto node = h.make(kWeightedSumId, {{"weights", "[0.6, 0.6]"}});
  // S = [1 0; 0 .5]; + .6·[1 0; 0 0] = [1.6 0; 0 .5] → /1.6 = [1 0; 0 .3125];
  // + .6·[0 0; 0 1] = [1 0; 0 .9125] (max 1, unchanged).
  auto out = h.run(*node, {h.map(weighted_m22(1, 0, 0, 0.5f)), h.map(weighted_m22(1, 0, 0, 0)),
                           h.map(weighted_m22(0, 0, 0, 1))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0, 0, 0.9125f)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 1, 1});
  CHECK(names_of(out[1]) == std::vector<std::string>{"base", "in0", "in1"});
  // Normalizing only at the end would give [1.6 0; 0 1.1] / 1.6 = [1 0; 0 .6875]: the order
  // matters and the test above tells them apart.

  // Inputs are normalized first: [2 0; 0 1] is the same base as [1 0; 0 .5].
  out = h.run(*node, {h.map(weighted_m22(2, 0, 0, 1)), h.map(weighted_m22(3, 0, 0, 0)), h.map(weighted_m22(0, 0, 0, 7))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0, 0, 0.9125f)) < 1e-6);
}

TEST_CASE("weighted_sum: saturate clips the sum instead of rescaling it") {
  Harness h;
  // Maps divided by their maximum first: base [2 1; .4 0] → [1 .5; .2 0], in1 [0 0; 0 2] →
  // [0 0; 0 1]; in0 = [1 0; .5 1]; weights .6 and .6.
  auto run = [&](std::map<std::string, std::string> params) {
    params.emplace("weights", "[0.6, 0.6]");
    auto node = h.make(kWeightedSumId, params);
    return mat_of(h.run(*node, {h.map(weighted_m22(2, 1, 0.4f, 0)),
                                h.map(weighted_m22(1, 0, 0.5f, 1)),
                                h.map(weighted_m22(0, 0, 0, 2))})[0]);
  };
  // [1 .5; .2 0] + .6·in0 = [1.6 .5; .5 .6] → clipped [1 .5; .5 .6]; + .6·in1 → [1 .5; .5 1.2]
  // → [1 .5; .5 1].
  CHECK(max_difference(run({{"normalize", "saturate"}}), weighted_m22(1, 0.5f, 0.5f, 1)) < 1e-6);
  // The default rescales after each addition: [1.6 .5; .5 .6] / 1.6 = [1 .3125; .3125 .375],
  // then + .6 on the last pixel: [1 .3125; .3125 .975].
  CHECK(max_difference(run({}), weighted_m22(1, 0.3125f, 0.3125f, 0.975f)) < 1e-6);
}

TEST_CASE("weighted_sum: absent and all-zero maps are skipped, weights stay with their port") {
  Harness h;
  auto node = h.make(kWeightedSumId, {{"weights", "[0.6, 0.3]"}, {"names", "fine, sound"}});
  // in0 all zero: skipped (no renormalization); in1 = [0 0; 0 1] with weight 0.3:
  // [1 0; 0 .5] + .3·[0 0; 0 1] = [1 0; 0 .8].
  auto out = h.run(*node, {h.map(weighted_m22(1, 0, 0, 0.5f)), h.map(weighted_m22(0, 0, 0, 0)),
                           h.map(weighted_m22(0, 0, 0, 1))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0, 0, 0.8f)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 0, 1});
  CHECK(names_of(out[1]) == std::vector<std::string>{"base", "fine", "sound"});

  // Only the base: its normalized copy.
  out = h.run(*node, {h.map(weighted_m22(4, 0, 0, 2))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0, 0, 0.5f)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 0, 0});

  // All-zero base: the sum starts from zeros; .6·[0 1; 0 0] normalized is [0 1; 0 0].
  out = h.run(*node, {h.map(weighted_m22(0, 0, 0, 0)), h.map(weighted_m22(0, 5, 0, 0))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(0, 1, 0, 0)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{0, 1, 0});
}

TEST_CASE("weighted_sum: the paper's weights, blend mode, resizing") {
  Harness h;
  auto paper = h.make(kWeightedSumId, {{"names", "fine,coarse,sound"}});  // weights [0.6, 0.6, 0.3]
  // [1 0; 0 0] + .6·[0 1; 0 0] → max 1; + .6·[0 0; 1 0] → max 1; + .3·[0 0; 0 1] → max 1.
  auto out = h.run(*paper, {h.map(weighted_m22(1, 0, 0, 0)), h.map(weighted_m22(0, 1, 0, 0)),
                            h.map(weighted_m22(0, 0, 1, 0)), h.map(weighted_m22(0, 0, 0, 1))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0.6f, 0.6f, 0.3f)) < 1e-6);
  CHECK(names_of(out[1]) == std::vector<std::string>{"base", "fine", "coarse", "sound"});

  // blend: .4·[1 0; 0 .5] + .6·[1 0; 0 0] = [1 0; 0 .2].
  auto blend = h.make(kWeightedSumId, {{"weights", "[0.6]"}, {"combine", "blend"}});
  out = h.run(*blend, {h.map(weighted_m22(1, 0, 0, 0.5f)), h.map(weighted_m22(1, 0, 0, 0))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0, 0, 0.2f)) < 1e-6);

  // A 1x1 map is resized to the base's 2x2: [1 0; 0 .5] + .6 everywhere → /1.6.
  auto one = h.make(kWeightedSumId, {{"weights", "[0.6]"}});
  out = h.run(*one, {h.map(weighted_m22(1, 0, 0, 0.5f)), h.map(cv::Mat(1, 1, CV_32F, cv::Scalar(3)))});
  CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0.375f, 0.375f, 0.6875f)) < 1e-6);
}

TEST_CASE("weighted_sum: configuration mistakes are named") {
  Harness h;
  auto node = h.make(kWeightedSumId, {{"weights", "[0.6, 0.6, 0.3]"}});
  // A map on in3 without a weight is ignored, with one warning naming the port.
  for (int call = 0; call < 2; ++call) {
    auto out = h.run(*node, {h.map(weighted_m22(1, 0, 0, 0)), PacketRef(), PacketRef(), PacketRef(),
                             h.map(weighted_m22(0, 1, 0, 0))});
    CHECK(max_difference(mat_of(out[0]), weighted_m22(1, 0, 0, 0)) < 1e-6);
    CHECK(values_of(out[1]) == std::vector<float>{1, 0, 0, 0});
  }
  int warnings = 0;
  for (const auto& line : h.logs)
    warnings += line.find("input 'in3' has a packet but param 'weights' gives only 3") !=
                std::string::npos;
  CHECK(warnings == 1);
  CHECK(h.create_error(kWeightedSumId, {{"names", "fine,coarse"}}).find("gives 2 names for 3 weights") !=
        std::string::npos);
  CHECK(h.create_error(kWeightedSumId, {{"weights", "[1.5]"}, {"combine", "blend"}})
            .find("param 'weights': element 0") != std::string::npos);
  CHECK(h.create_error(kWeightedSumId, {{"weights", "[1.5]"}}).empty());
}

TEST_CASE("weighted_sum: odd-sized random maps match the same steps done with OpenCV") {
  Harness h;
  auto node = h.make(kWeightedSumId);  // weights 0.6, 0.6, 0.3
  for (const cv::Size size : {cv::Size(7, 3), cv::Size(1, 5), cv::Size(13, 9), cv::Size(64, 64)}) {
    CAPTURE(size);
    std::vector<cv::Mat> maps(4);
    for (auto& m : maps) {
      m.create(size, CV_32F);
      cv::randu(m, 0.0, 5.0);
    }
    const auto by_max = [](const cv::Mat& m) {
      double hi = 0;
      cv::minMaxLoc(m, nullptr, &hi);
      return cv::Mat(m / hi);
    };
    cv::Mat expected = by_max(maps[0]);
    const double weights[] = {0.6, 0.6, 0.3};
    for (int k = 0; k < 3; ++k) {
      cv::Mat sum;
      cv::addWeighted(expected, 1.0, by_max(maps[size_t(k + 1)]), weights[k], 0.0, sum);
      expected = by_max(sum);
    }
    auto out = h.run(*node, {h.map(maps[0]), h.map(maps[1]), h.map(maps[2]), h.map(maps[3])});
    CHECK(max_difference(mat_of(out[0]), expected) < 1e-6);
  }
}
