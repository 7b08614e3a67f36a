// Tests of saccade.io.video_source through the plugin ABI: a video written with
// cv::VideoWriter must decode to the frames OpenCV's own VideoCapture gives, with timestamps at
// the file's (or the given) frame rate.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

using namespace saccade::test;

namespace {
const char* kVideoSourceId = "saccade.io.video_source";

// Writes `count` frames of a moving bright square in MJPG at 10 fps.
void write_video(const fs::path& file, int count) {
  cv::VideoWriter w(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10.0,
                    cv::Size(32, 24), true);
  REQUIRE(w.isOpened());
  for (int k = 0; k < count; ++k) {
    cv::Mat frame(24, 32, CV_8UC3, cv::Scalar(40, 80, 120));
    cv::rectangle(frame, cv::Rect(2 * k, 4, 8, 8), cv::Scalar(250, 250, 250), cv::FILLED);
    w.write(frame);
  }
}

std::vector<cv::Mat> decode_with_opencv(const fs::path& file) {
  cv::VideoCapture c(file.string(), cv::CAP_FFMPEG);
  REQUIRE(c.isOpened());
  std::vector<cv::Mat> frames;
  cv::Mat f;
  while (c.read(f)) frames.push_back(f.clone());
  return frames;
}
}  // namespace

TEST_CASE("video_source: the frames OpenCV decodes, at the file's rate, then end of stream") {
  const fs::path dir = scratch_dir("video_read");
  write_video(dir / "clip.avi", 5);
  const auto expected = decode_with_opencv(dir / "clip.avi");
  REQUIRE(expected.size() == 5);
  Harness h;
  auto node = h.make(kVideoSourceId, {{"path", (dir / "clip.avi").string()}, {"frame_id", "cam0"}});
  auto frames = h.drain(*node);
  REQUIRE(frames.size() == 5);
  for (size_t k = 0; k < frames.size(); ++k) {
    CHECK(frames[k].image()->format == SACCADE_PIXEL_BGR8);
    CHECK(max_difference(mat_of(frames[k]), expected[k]) == 0);
    CHECK(frames[k]->timestamp_ns == int64_t(k) * 100000000);  // 10 fps
    CHECK(std::string(frames[k]->frame_id) == "cam0");
  }
}

TEST_CASE("video_source: gray8, an fps override and loop") {
  const fs::path dir = scratch_dir("video_loop");
  write_video(dir / "clip.avi", 3);
  const auto expected = decode_with_opencv(dir / "clip.avi");
  Harness h;
  auto node = h.make(kVideoSourceId, {{"path", (dir / "clip.avi").string()}, {"fps", "4"},
                           {"format", "gray8"}, {"loop", "true"}});
  for (int k = 0; k < 7; ++k) {
    auto r = node->process({}, 0);
    REQUIRE(r.status == SACCADE_OK);
    CHECK(r.outputs[0]->timestamp_ns == int64_t(k) * 250000000);
    cv::Mat gray;
    cv::cvtColor(expected[size_t(k) % 3], gray, cv::COLOR_BGR2GRAY);
    CHECK(max_difference(mat_of(r.outputs[0]), gray) == 0);
  }
}

TEST_CASE("video_source: a missing file or a file that is no video is refused, naming it") {
  const fs::path dir = scratch_dir("video_bad");
  Harness h;
  const std::string missing = (dir / "none.mp4").string();
  CHECK(contains(h.create_error(kVideoSourceId, {{"path", missing}}), "'" + missing + "': no such file"));
  write_text(dir / "junk.avi", "no video in here");
  try {
    h.make(kVideoSourceId, {{"path", (dir / "junk.avi").string()}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), (dir / "junk.avi").string() + "': cannot open it as a video"));
  }
}
