// Tests of saccade.io.video_writer through the plugin ABI: the video it writes is read back with
// cv::VideoCapture (frame count, size, content close to the input under MJPG compression); a
// frame of another size and an unwritable path are refused with messages.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

using namespace saccade::test;

namespace {
const char* kVideoWriterId = "saccade.io.video_writer";

cv::Mat frame(int k) {
  cv::Mat m(48, 64, CV_8UC3, cv::Scalar(30, 60, 90));
  cv::rectangle(m, cv::Rect(4 * k, 10, 16, 16), cv::Scalar(255, 255, 255), cv::FILLED);
  return m;
}
}  // namespace

TEST_CASE("video_writer: MJPG frames read back with VideoCapture; gray frames become color") {
  const fs::path dir = scratch_dir("video_writer");
  Harness h;
  const std::string file = (dir / "out/run.avi").string();
  auto node = h.make(kVideoWriterId, {{"path", file}, {"fourcc", "MJPG"}, {"fps", "12"}});
  for (int k = 0; k < 4; ++k) node->process({{h.image(frame(k), SACCADE_PIXEL_BGR8, 8)}}, 0);
  cv::Mat gray;
  cv::cvtColor(frame(4), gray, cv::COLOR_BGR2GRAY);
  node->process({{h.image(gray, SACCADE_PIXEL_GRAY8, 8)}}, 0);
  node->stop();

  cv::VideoCapture c(file);
  REQUIRE(c.isOpened());
  CHECK(c.get(cv::CAP_PROP_FPS) == doctest::Approx(12.0));
  std::vector<cv::Mat> back;
  cv::Mat f;
  while (c.read(f)) back.push_back(f.clone());
  REQUIRE(back.size() == 5);
  for (int k = 0; k < 4; ++k) {
    CHECK(back[size_t(k)].size() == cv::Size(64, 48));
    // JPEG is lossy: the mean error stays small, and the square is where it was drawn.
    cv::Mat diff;
    cv::absdiff(back[size_t(k)], frame(k), diff);
    CHECK(cv::mean(diff)[0] < 4.0);
    CHECK(back[size_t(k)].at<cv::Vec3b>(18, 4 * k + 8)[0] > 200);
  }
  cv::Mat gray_back;
  cv::cvtColor(back[4], gray_back, cv::COLOR_BGR2GRAY);
  cv::Mat diff;
  cv::absdiff(gray_back, gray, diff);
  CHECK(cv::mean(diff)[0] < 4.0);
}

TEST_CASE("video_writer: a frame of another size, a bad fourcc and an unwritable path") {
  const fs::path dir = scratch_dir("video_writer_bad");
  Harness h;
  const std::string file = (dir / "run.avi").string();
  auto node = h.make(kVideoWriterId, {{"path", file}});
  node->process({{h.image(frame(0), SACCADE_PIXEL_BGR8, 8)}}, 0);
  try {
    node->process({{h.image(cv::Mat(10, 20, CV_8UC3, cv::Scalar(0)), SACCADE_PIXEL_BGR8, 8)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "'" + file + "': frame of 20x10 differs from the first frame's "
                                          "64x48"));
  }
  CHECK(contains(h.create_error(kVideoWriterId, {{"path", file}, {"fourcc", "MJPEG"}}),
                 "fourcc 'MJPEG' must be exactly 4 characters"));

  write_text(dir / "plain", "a file");
  auto blocked = h.make(kVideoWriterId, {{"path", (dir / "plain/run.avi").string()}});
  try {
    blocked->process({{h.image(frame(0), SACCADE_PIXEL_BGR8, 8)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), "cannot create directory '" + (dir / "plain").string() + "'"));
  }
}
