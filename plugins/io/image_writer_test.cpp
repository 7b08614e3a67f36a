// Tests of saccade.io.image_writer through the plugin ABI: the files it writes are read back
// with cv::imread and compared with the packets; bad patterns, extensions that cannot hold the
// format and unwritable folders give messages naming the path.
#include <saccade/test/harness.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sys/stat.h>
#include <unistd.h>

using namespace saccade::test;

namespace {
const char* kImageWriterId = "saccade.io.image_writer";

// Like the harness's random_mat, but floats in [-5, 5): the writers must keep signs and values
// beyond 1.
cv::Mat random_image(int rows, int cols, int type, int seed) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  if (CV_MAT_DEPTH(type) == CV_32F) rng.fill(m, cv::RNG::UNIFORM, -5.0, 5.0);
  else rng.fill(m, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
  return m;
}
}  // namespace

TEST_CASE("image_writer: numbered PNGs in a new folder, 8-bit and 16-bit, read back exactly") {
  const fs::path dir = scratch_dir("writer_png");
  Harness h;
  auto node = h.make(kImageWriterId, {{"path", (dir / "a/b/img_{index:04}.png").string()}});
  const cv::Mat bgr = random_image(6, 9, CV_8UC3, 1), depth = random_image(6, 9, CV_16UC1, 2);
  node->process({{h.image(bgr, SACCADE_PIXEL_BGR8, 8)}}, 0);
  node->process({{h.image(depth, SACCADE_PIXEL_DEPTH16, 8)}}, 0);
  const cv::Mat back0 = cv::imread((dir / "a/b/img_0000.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat back1 = cv::imread((dir / "a/b/img_0001.png").string(), cv::IMREAD_UNCHANGED);
  CHECK(max_difference(back0, bgr) == 0);
  CHECK(max_difference(back1, depth) == 0);

  // RGB8 is written in the file's BGR order; printf-style pattern; timestamp placeholder.
  auto rgb_node = h.make(kImageWriterId, {{"path", (dir / "rgb_%03d_{timestamp_ns}.png").string()}});
  const cv::Mat rgb = random_image(3, 4, CV_8UC3, 3);
  rgb_node->process({{h.image(rgb, SACCADE_PIXEL_RGB8, 8, 1234)}}, 0);
  cv::Mat expected;
  cv::cvtColor(rgb, expected, cv::COLOR_RGB2BGR);
  CHECK(max_difference(cv::imread((dir / "rgb_000_1234.png").string(), cv::IMREAD_UNCHANGED),
                       expected) == 0);
}

TEST_CASE("image_writer: float maps as TIFF and EXR keep their values") {
  const fs::path dir = scratch_dir("writer_float");
  Harness h;
  const cv::Mat map = random_image(5, 8, CV_32FC1, 4);
  auto tiff = h.make(kImageWriterId, {{"path", (dir / "map_{index}.tiff").string()}});
  tiff->process({{h.image(map, SACCADE_PIXEL_GRAY32F, 8)}}, 0);
  CHECK(max_difference(cv::imread((dir / "map_0.tiff").string(), cv::IMREAD_UNCHANGED), map) ==
        0);
  auto exr = h.make(kImageWriterId, {{"path", (dir / "depth_{index}.exr").string()}});
  exr->process({{h.image(map, SACCADE_PIXEL_DEPTH32F, 8)}}, 0);
  CHECK(max_difference(cv::imread((dir / "depth_0.exr").string(), cv::IMREAD_UNCHANGED), map) ==
        0);
}

TEST_CASE("image_writer: bad patterns, extensions and folders give messages naming them") {
  const fs::path dir = scratch_dir("writer_bad");
  Harness h;
  const std::string fixed = (dir / "frame.png").string();
  CHECK(contains(h.create_error(kImageWriterId, {{"path", fixed}}),
                 "path pattern '" + fixed + "' has no number placeholder"));
  CHECK(contains(h.create_error(kImageWriterId, {{"path", (dir / "f_{frame}.png").string()}}),
                 "unknown placeholder '{frame}'"));
  CHECK(contains(h.create_error(kImageWriterId, {{"path", (dir / "f_{index}.gif").string()}}),
                 "unknown image extension '.gif'"));

  auto jpeg = h.make(kImageWriterId, {{"path", (dir / "f_{index}.jpg").string()}});
  try {
    jpeg->process({{h.image(random_image(2, 2, CV_32FC1, 1), SACCADE_PIXEL_GRAY32F, 8)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "cannot write a GRAY32F image to '" + (dir / "f_0.jpg").string() +
                                 "': .jpg files hold GRAY8, BGR8, RGB8 (use .tiff or .exr"));
  }

  if (geteuid() != 0) {  // root writes anywhere
    const fs::path locked = dir / "locked";
    fs::create_directories(locked);
    chmod(locked.c_str(), 0500);
    auto node = h.make(kImageWriterId, {{"path", (locked / "sub/f_{index}.png").string()}});
    try {
      node->process({{h.image(random_image(2, 2, CV_8UC1, 1), SACCADE_PIXEL_GRAY8, 8)}}, 0);
      FAIL("expected an error");
    } catch (const saccade::host::NodeError& e) {
      CHECK(e.status() == SACCADE_ERROR_IO);
      CHECK(contains(e.what(), "cannot create directory '" + (locked / "sub").string() + "'"));
    }
    chmod(locked.c_str(), 0700);
  }
  // A folder where a file is: creating it fails for root too.
  write_text(dir / "plain", "a file");
  auto blocked = h.make(kImageWriterId, {{"path", (dir / "plain/f_{index}.png").string()}});
  try {
    blocked->process({{h.image(random_image(2, 2, CV_8UC1, 1), SACCADE_PIXEL_GRAY8, 8)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), "cannot create directory '" + (dir / "plain").string() + "'"));
  }
}
