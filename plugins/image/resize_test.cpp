// Tests of saccade.image.resize through the plugin ABI, against cv::resize on packed copies.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <set>

using namespace saccade::test;
using saccade::host::NodeError;

namespace {
const char* kResizeId = "saccade.image.resize";
}

TEST_CASE("resize: matches cv::resize for every interpolation, odd sizes, padded strides") {
  Harness h;
  const std::pair<const char*, int> modes[] = {
      {"area", cv::INTER_AREA}, {"linear", cv::INTER_LINEAR},
      {"nearest", cv::INTER_NEAREST}, {"cubic", cv::INTER_CUBIC}};
  const std::pair<int, int32_t> types[] = {{CV_8UC1, SACCADE_PIXEL_GRAY8},
                                           {CV_8UC3, SACCADE_PIXEL_RGB8},
                                           {CV_32FC1, SACCADE_PIXEL_GRAY32F},
                                           {CV_16UC1, SACCADE_PIXEL_GRAY16}};
  for (const auto& [label, interpolation] : modes) {
    for (const auto& [cv_type, format] : types) {
      for (auto [w, hgt] : {std::pair{17, 11}, std::pair{80, 53}}) {
        CAPTURE(label);
        CAPTURE(saccade::format_name(format));
        CAPTURE(w);
        auto node = h.make(kResizeId, {{"width", std::to_string(w)},
                                 {"height", std::to_string(hgt)},
                                 {"interpolation", label}},
                           32);
        const cv::Mat src = random_mat(37, 41, cv_type, unsigned(w + cv_type));
        cv::Mat expected;
        cv::resize(src, expected, cv::Size(w, hgt), 0, 0, interpolation);
        PacketRef out = h.run(*node, h.image(src, format, 16))[0];
        CHECK(out.image()->stride % 32 == 0);
        CHECK(out.image()->format == format);
        CHECK(count_differences(mat_of(out), expected) == 0);
      }
    }
  }
}

TEST_CASE("resize: a zero side keeps the aspect ratio; both zero is refused at create") {
  Harness h;
  auto by_width = h.make(kResizeId, {{"width", "20"}, {"height", "0"}});
  PacketRef out = h.run(*by_width, h.image(random_mat(21, 40, CV_8UC1), SACCADE_PIXEL_GRAY8))[0];
  CHECK(out.image()->width == 20);
  CHECK(out.image()->height == 11);  // round(20 * 21 / 40) = round(10.5)

  auto by_height = h.make(kResizeId, {{"width", "0"}, {"height", "10"}});
  out = h.run(*by_height, h.image(random_mat(20, 30, CV_8UC1), SACCADE_PIXEL_GRAY8))[0];
  CHECK(out.image()->width == 15);
  CHECK(out.image()->height == 10);

  try {
    h.make(kResizeId, {{"width", "0"}, {"height", "0"}});
    FAIL("expected create to fail");
  } catch (const NodeError& e) {
    CHECK(std::string(e.what()).find("'width' and 'height' are both 0") != std::string::npos);
  }
}

TEST_CASE("resize: depth is never blended across no-reading pixels") {
  Harness h;
  auto node = h.make(kResizeId, {{"width", "13"}, {"height", "9"}, {"interpolation", "linear"}});
  cv::Mat mm(31, 29, CV_16UC1);
  for (int y = 0; y < mm.rows; ++y)
    for (int x = 0; x < mm.cols; ++x) mm.at<uint16_t>(y, x) = ((x + y) % 3 == 0) ? 0 : 2000;
  cv::Mat got = mat_of(h.run(*node, h.image(mm, SACCADE_PIXEL_DEPTH16, 8))[0]);
  std::set<uint16_t> values(got.begin<uint16_t>(), got.end<uint16_t>());
  CHECK(values == std::set<uint16_t>{0, 2000});  // no invented in-between depths
  cv::Mat expected;
  cv::resize(mm, expected, got.size(), 0, 0, cv::INTER_NEAREST);
  CHECK(count_differences(got, expected) == 0);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat metres(10, 10, CV_32FC1, cv::Scalar(1.5f));
  metres.at<float>(4, 4) = nan;
  cv::Mat gotf = mat_of(h.run(*node, h.image(metres, SACCADE_PIXEL_DEPTH32F))[0]);
  for (auto it = gotf.begin<float>(); it != gotf.end<float>(); ++it)
    CHECK((std::isnan(*it) || *it == 1.5f));
}

TEST_CASE("resize: intrinsics scale with the image; the same size forwards the packet") {
  Harness h;
  auto node = h.make(kResizeId, {{"width", "32"}, {"height", "24"}});
  PacketRef in = h.image(random_mat(48, 64, CV_8UC1), SACCADE_PIXEL_GRAY8);
  in.image()->has_intrinsics = 1;
  in.image()->intrinsics = {100.0, 90.0, 31.5, 23.5};
  PacketRef out = h.run(*node, in)[0];
  REQUIRE(out.image()->has_intrinsics == 1);
  CHECK(out.image()->intrinsics.fx == doctest::Approx(50.0));
  CHECK(out.image()->intrinsics.fy == doctest::Approx(45.0));
  CHECK(out.image()->intrinsics.cx == doctest::Approx(15.5));  // centre stays the centre
  CHECK(out.image()->intrinsics.cy == doctest::Approx(11.5));

  PacketRef same = h.image(random_mat(24, 32, CV_8UC1), SACCADE_PIXEL_GRAY8);
  CHECK(h.run(*node, same)[0].get() == same.get());
}
