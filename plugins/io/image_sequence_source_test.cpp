// Tests of saccade.io.image_sequence_source through the plugin ABI: files written with
// cv::imwrite must come back pixel for pixel, in order, with the documented timestamps.
#include <saccade/test/harness.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

using namespace saccade::test;

namespace {
const char* kImageSequenceSourceId = "saccade.io.image_sequence_source";

cv::Mat pattern(int rows, int cols, int type, int seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
  return m;
}
}  // namespace

TEST_CASE("image_sequence_source: a folder of BGR PNGs, in name order, at a fixed rate") {
  const fs::path dir = scratch_dir("seq_folder");
  std::vector<cv::Mat> written;
  for (int k = 0; k < 3; ++k) {
    written.push_back(pattern(9, 13, CV_8UC3, k + 1));
    REQUIRE(cv::imwrite((dir / ("img_" + std::to_string(k) + ".png")).string(), written.back()));
  }
  write_text(dir / "notes.txt", "not an image extension: ignored");
  Harness h;
  auto node = h.make(kImageSequenceSourceId, {{"path", dir.string()}, {"fps", "4"}, {"frame_id", "left"}});
  auto frames = h.drain(*node);
  REQUIRE(frames.size() == 3);
  for (int k = 0; k < 3; ++k) {
    CHECK(frames[k].image()->format == SACCADE_PIXEL_BGR8);
    CHECK(max_difference(mat_of(frames[k]), written[k]) == 0);
    CHECK(frames[k]->timestamp_ns == k * 250000000LL);  // 1 / 4 Hz
    CHECK(std::string(frames[k]->frame_id) == "left");
  }
  // End of stream stays the end of stream.
  CHECK(node->process({}, 0).status == SACCADE_END_OF_STREAM);
}

TEST_CASE("image_sequence_source: 16-bit depth PNGs by glob, timestamps from the file names") {
  const fs::path dir = scratch_dir("seq_depth");
  // Names in ms, deliberately not in lexicographic order of their numbers.
  const std::vector<int64_t> stamps_ms = {900, 1000, 1100};
  std::vector<cv::Mat> written;
  for (size_t k = 0; k < stamps_ms.size(); ++k) {
    written.push_back(pattern(5, 7, CV_16UC1, int(k) + 10));
    REQUIRE(cv::imwrite((dir / ("depth_" + std::to_string(stamps_ms[k]) + ".png")).string(),
                        written.back()));
  }
  REQUIRE(cv::imwrite((dir / "color_5.png").string(), pattern(5, 7, CV_8UC3, 3)));
  Harness h;
  auto node = h.make(kImageSequenceSourceId, {{"path", (dir / "depth_*.png").string()}, {"timestamps", "name_ms"}});
  auto frames = h.drain(*node);
  REQUIRE(frames.size() == 3);
  for (size_t k = 0; k < 3; ++k) {
    CHECK(frames[k].image()->format == SACCADE_PIXEL_DEPTH16);
    CHECK(frames[k]->timestamp_ns == stamps_ms[k] * 1000000);
    CHECK(max_difference(mat_of(frames[k]), written[k]) == 0);
  }
}

TEST_CASE("image_sequence_source: loop keeps timestamps increasing; gray8 converts color") {
  const fs::path dir = scratch_dir("seq_loop");
  const cv::Mat a = pattern(4, 6, CV_8UC3, 1), b = pattern(4, 6, CV_8UC3, 2);
  REQUIRE(cv::imwrite((dir / "f_100.png").string(), a));
  REQUIRE(cv::imwrite((dir / "f_200.png").string(), b));
  Harness h;
  auto node = h.make(kImageSequenceSourceId, {{"path", dir.string()}, {"timestamps", "name_ns"}, {"loop", "true"},
                           {"format", "gray8"}});
  std::vector<int64_t> stamps;
  cv::Mat expected;
  cv::cvtColor(a, expected, cv::COLOR_BGR2GRAY);
  for (int k = 0; k < 5; ++k) {
    auto r = node->process({}, 0);
    REQUIRE(r.status == SACCADE_OK);
    stamps.push_back(r.outputs[0]->timestamp_ns);
    if (k == 2) CHECK(max_difference(mat_of(r.outputs[0]), expected) == 0);
  }
  // span 100 + one step of 100: the second pass is shifted by 200 ns.
  CHECK(stamps == std::vector<int64_t>{100, 200, 300, 400, 500});
}

TEST_CASE("image_sequence_source: bad paths and files give messages naming them") {
  const fs::path dir = scratch_dir("seq_bad");
  Harness h;
  const std::string missing = (dir / "nothing_here").string();
  CHECK(contains(h.create_error(kImageSequenceSourceId, {{"path", missing}}),
                 "'" + missing + "': no such file or directory"));
  CHECK(contains(h.create_error(kImageSequenceSourceId, {{"path", dir.string()}}),
                 "the folder holds no file ending in"));
  CHECK(contains(h.create_error(kImageSequenceSourceId, {{"path", (dir / "*.png").string()}}),
                 "no file matches the pattern"));

  REQUIRE(cv::imwrite((dir / "frame.png").string(), pattern(2, 2, CV_8UC1, 1)));
  CHECK(contains(h.create_error(kImageSequenceSourceId, {{"path", dir.string()}, {"timestamps", "name_ns"}}),
                 (dir / "frame.png").string() + "': timestamps = name_ns needs digits"));

  // A 16-bit file asked for as gray8; a file with an image extension that is not an image.
  const fs::path deep = dir / "deep";
  fs::create_directories(deep);
  REQUIRE(cv::imwrite((deep / "d1.png").string(), pattern(2, 2, CV_16UC1, 1)));
  auto node = h.make(kImageSequenceSourceId, {{"path", deep.string()}, {"format", "gray8"}});
  try {
    node->process({}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "d1.png' is a 16-bit image; format = gray8 needs 8-bit files"));
  }
  const fs::path fake = dir / "fake";
  fs::create_directories(fake);
  write_text(fake / "x1.png", "not a png");
  auto broken = h.make(kImageSequenceSourceId, {{"path", fake.string()}});
  try {
    broken->process({}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), (fake / "x1.png").string() + "': cannot read it as an image"));
  }
}
