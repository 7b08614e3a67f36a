// Tests of saccade.eval.box_overlap through the plugin ABI: hand-computed overlaps, unions of
// overlapping boxes, clipping, filters, the empty-frame conventions, the summary JSON, and
// random integer boxes against the pixel counts of rasterized unions.
#include <saccade/test/harness.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <random>

using namespace saccade::test;

namespace {
const char* kBoxOverlapId = "saccade.eval.box_overlap";
using Boxes = std::vector<Harness::Box>;

Harness::Box person(float x, float y, float w, float h, float visibility = 1) {
  return {"person", x, y, w, h, {{"visibility", visibility}}};
}
Harness::Box found(float x, float y, float w, float h) { return {"attention", x, y, w, h}; }

std::vector<float> score(Harness& h, saccade::host::NodeInstance& node, const Boxes& detected,
                         const Boxes& truth, PacketRef image = {}) {
  auto out = h.run(node, {h.objects(detected), h.objects(truth), image});
  return values_of(out[0]);
}

void check_scores(const std::vector<float>& s, double p, double r, double f, double tp,
                  double det, double truth, float counted = 1) {
  REQUIRE(s.size() == 7);
  CHECK(s[0] == doctest::Approx(p));
  CHECK(s[1] == doctest::Approx(r));
  CHECK(s[2] == doctest::Approx(f));
  CHECK(s[3] == doctest::Approx(tp));
  CHECK(s[4] == doctest::Approx(det));
  CHECK(s[5] == doctest::Approx(truth));
  CHECK(s[6] == counted);
}
}  // namespace

TEST_CASE("box_overlap: overlapping rectangles, hand-computed areas") {
  Harness h;
  auto node = h.make(kBoxOverlapId);
  // 10x10 and 10x10 shifted by (5, 5): 25 px² in common.
  check_scores(score(h, *node, {found(0, 0, 10, 10)}, {person(5, 5, 10, 10)}), 0.25, 0.25, 0.25,
               25, 100, 100);
  // Two detections overlapping each other: union 15x10 = 150 (not 200); truth x 10..20 meets
  // it on x 10..15: 50. P = 1/3, R = 1/2, F = 2·(1/6)/(5/6) = 0.4.
  check_scores(score(h, *node, {found(0, 0, 10, 10), found(5, 0, 10, 10)},
                     {person(10, 0, 10, 10)}),
               1.0 / 3, 0.5, 0.4, 50, 150, 100);
  // Fractional boxes: exact areas. 2.5x4 inside 5x4: P = 1, R = 0.5, F = 2/3.
  check_scores(score(h, *node, {found(0.5f, 0, 2.5f, 4)}, {person(0, 0, 5, 4)}), 1, 0.5,
               2.0 / 3, 10, 10, 20);
  auto out = h.run(*node, {h.objects({found(0, 0, 1, 1)}), h.objects({person(0, 0, 1, 1)})});
  CHECK(names_of(out[0]) == std::vector<std::string>{"precision", "recall", "f", "tp_area",
                                                     "det_area", "truth_area", "counted"});
}

TEST_CASE("box_overlap: clipping to the frame, label and visibility filters") {
  Harness h;
  auto node = h.make(kBoxOverlapId);
  // A 20x20 frame: the truth box 15..25 is clipped to 15..20 (25 px²).
  const PacketRef frame = h.map(cv::Mat(20, 20, CV_32F, cv::Scalar(0)));
  check_scores(score(h, *node, {found(10, 10, 10, 10)}, {person(15, 15, 10, 10)}, frame), 0.25,
               1, 0.4, 25, 100, 25);
  auto sized = h.make(kBoxOverlapId, {{"width", "20"}, {"height", "20"}});
  check_scores(score(h, *sized, {found(10, 10, 10, 10)}, {person(15, 15, 10, 10)}), 0.25, 1,
               0.4, 25, 100, 25);
  // Unclipped without a frame size.
  check_scores(score(h, *node, {found(10, 10, 10, 10)}, {person(15, 15, 10, 10)}), 0.25, 0.25,
               0.25, 25, 100, 100);

  // Truth of another label is not scored; the detected label filter drops other detections.
  check_scores(score(h, *node, {found(0, 0, 10, 10)},
                     {person(0, 0, 10, 5), {"chair", 0, 5, 10, 5}}),
               0.5, 1, 2.0 / 3, 50, 100, 50);
  auto only_attention = h.make(kBoxOverlapId, {{"detected_label", "attention"}});
  check_scores(score(h, *only_attention, {found(0, 0, 10, 10), {"other", 10, 0, 10, 10}},
                     {person(0, 0, 10, 10)}),
               1, 1, 1, 100, 100, 100);
  auto any_truth = h.make(kBoxOverlapId, {{"truth_label", ""}});
  check_scores(score(h, *any_truth, {found(0, 0, 10, 10)},
                     {person(0, 0, 10, 5), {"chair", 0, 5, 10, 5}}),
               1, 1, 1, 100, 100, 100);

  // A barely visible person is left out with min_visibility; one without the attribute stays.
  auto visible = h.make(kBoxOverlapId, {{"min_visibility", "0.1"}});
  check_scores(score(h, *visible, {found(0, 0, 10, 10)},
                     {person(0, 0, 10, 10, 0.05f), {"person", 20, 0, 10, 10}}),
               0, 0, 0, 0, 100, 100);
}

TEST_CASE("box_overlap: empty frames follow the documented conventions") {
  Harness h;
  auto node = h.make(kBoxOverlapId);
  check_scores(score(h, *node, {found(0, 0, 10, 5)}, {}), 0, 0, 0, 0, 50, 0);   // false alarm
  check_scores(score(h, *node, {}, {person(0, 0, 4, 10)}), 0, 0, 0, 0, 0, 40);  // miss
  check_scores(score(h, *node, {}, {}), 1, 1, 1, 0, 0, 0, 0);                   // skipped
  // Zero-sized boxes and boxes without the box flag count as nothing.
  Boxes degenerate = {found(3, 3, 0, 5)};
  check_scores(score(h, *node, degenerate, {}), 1, 1, 1, 0, 0, 0, 0);
  auto perfect = h.make(kBoxOverlapId, {{"empty_frames", "perfect"}});
  check_scores(score(h, *perfect, {}, {}), 1, 1, 1, 0, 0, 0, 1);
  CHECK(h.create_error(kBoxOverlapId, {{"height", "480"}}).find("give both or neither") !=
        std::string::npos);
}

TEST_CASE("box_overlap: summary JSON with micro and macro averages") {
  const fs::path file = scratch_dir("summary") / "summary.json";
  Harness h;
  auto node = h.make(kBoxOverlapId, {{"summary", file.string()}});
  score(h, *node, {found(0, 0, 10, 10)}, {person(5, 5, 10, 10)});  // P = R = F = .25
  score(h, *node, {found(0, 0, 10, 5)}, {});                       // false alarm, det 50
  score(h, *node, {}, {person(0, 0, 4, 10)});                      // miss, truth 40
  score(h, *node, {}, {});                                         // empty, skipped
  node->stop();
  std::ifstream in(file);
  REQUIRE(in);
  const nlohmann::json s = nlohmann::json::parse(in);
  CHECK(s["frames"] == 4);
  CHECK(s["frames_counted"] == 3);
  CHECK(s["frames_both"] == 1);
  CHECK(s["frames_false_alarm"] == 1);
  CHECK(s["frames_missed"] == 1);
  CHECK(s["frames_empty"] == 1);
  const double p = 25.0 / 150, r = 25.0 / 140;
  CHECK(s["micro"]["precision"].get<double>() == doctest::Approx(p));
  CHECK(s["micro"]["recall"].get<double>() == doctest::Approx(r));
  CHECK(s["micro"]["f"].get<double>() == doctest::Approx(2 * p * r / (p + r)));
  CHECK(s["micro"]["tp_area"].get<double>() == 25);
  CHECK(s["micro"]["det_area"].get<double>() == 150);
  CHECK(s["micro"]["truth_area"].get<double>() == 140);
  CHECK(s["macro"]["precision"].get<double>() == doctest::Approx(0.25 / 3));
  CHECK(s["macro"]["recall"].get<double>() == doctest::Approx(0.25 / 3));
  CHECK(s["macro"]["f"].get<double>() == doctest::Approx(0.25 / 3));
  CHECK(s["macro"]["f_of_means"].get<double>() == doctest::Approx(0.25 / 3));
  CHECK(s["truth_label"] == "person");
  CHECK(s["empty_frames"] == "skip");
  bool logged = false;
  for (const auto& line : h.logs) logged = logged || line.find("\"frames\":4") != std::string::npos;
  CHECK(logged);

  // After reset nothing is left; undefined averages are null.
  node->reset();
  node->start();
  node->stop();
  std::ifstream again(file);
  const nlohmann::json empty = nlohmann::json::parse(again);
  CHECK(empty["frames"] == 0);
  CHECK(empty["micro"]["precision"].is_null());
  CHECK(empty["macro"]["f"].is_null());
  CHECK(empty["macro"]["f_of_means"].is_null());
}

TEST_CASE("box_overlap: the F of the mean precision and recall is not the mean of the F") {
  const fs::path file = scratch_dir("f_of_means") / "summary.json";
  Harness h;
  auto node = h.make(kBoxOverlapId, {{"summary", file.string()}});
  score(h, *node, {found(0, 0, 10, 10)}, {person(0, 0, 10, 20)});  // P 1, R 1/2, F 2/3
  score(h, *node, {found(0, 0, 10, 20)}, {person(0, 0, 10, 10)});  // P 1/2, R 1, F 2/3
  node->stop();
  std::ifstream in(file);
  REQUIRE(in);
  const nlohmann::json s = nlohmann::json::parse(in);
  CHECK(s["macro"]["precision"].get<double>() == doctest::Approx(0.75));
  CHECK(s["macro"]["recall"].get<double>() == doctest::Approx(0.75));
  CHECK(s["macro"]["f"].get<double>() == doctest::Approx(2.0 / 3));
  CHECK(s["macro"]["f_of_means"].get<double>() == doctest::Approx(0.75));
}

TEST_CASE("box_overlap: a summary path that cannot be written is an error naming it") {
  Harness h;
  auto node = h.make(kBoxOverlapId, {{"summary", "/nonexistent-dir/summary.json"}});
  try {
    node->stop();
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(std::string(e.what()).find("'/nonexistent-dir/summary.json'") != std::string::npos);
  }
}

TEST_CASE("box_overlap: random integer boxes match pixel counts of rasterized unions") {
  Harness h;
  auto node = h.make(kBoxOverlapId, {{"width", "64"}, {"height", "48"}});
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pos(-10, 60), size(1, 30), count(0, 5);
  for (int trial = 0; trial < 50; ++trial) {
    Boxes det, truth;
    cv::Mat det_mask(48, 64, CV_8U, cv::Scalar(0)), truth_mask(48, 64, CV_8U, cv::Scalar(0));
    const cv::Rect frame(0, 0, 64, 48);
    for (int k = count(rng); k > 0; --k) {
      const cv::Rect r(pos(rng), pos(rng), size(rng), size(rng));
      det.push_back(found(float(r.x), float(r.y), float(r.width), float(r.height)));
      det_mask(r & frame).setTo(255);
    }
    for (int k = count(rng); k > 0; --k) {
      const cv::Rect r(pos(rng), pos(rng), size(rng), size(rng));
      truth.push_back(person(float(r.x), float(r.y), float(r.width), float(r.height)));
      truth_mask(r & frame).setTo(255);
    }
    cv::Mat both;
    cv::bitwise_and(det_mask, truth_mask, both);
    const auto s = score(h, *node, det, truth);
    CAPTURE(trial);
    CHECK(s[3] == cv::countNonZero(both));
    CHECK(s[4] == cv::countNonZero(det_mask));
    CHECK(s[5] == cv::countNonZero(truth_mask));
  }
}
