// The record/replay round trip: `saccade run` of configs/examples/sim_record_*.yaml (sim driver
// → the file writers of saccade_io / saccade_io_pcl) into a scratch folder with --out, then the
// driver's `file` backend on those files, compared frame by frame with a fresh sim run of the
// same scene: images byte-identical, float audio identical, truth documents equal, timestamps
// equal; laser ranges equal to float precision (recomputed from the points).
#include "test_scene.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

using namespace saccade::test;

namespace {

const fs::path kExamples = fs::path(SACCADE_SOURCE_DIR) / "configs" / "examples";
const fs::path kScenes = fs::path(SACCADE_SOURCE_DIR) / "configs" / "scenes";

// Runs the saccade CLI; the failure message quotes its stderr.
void saccade_run(const std::vector<std::string>& args, const fs::path& log) {
  std::string command = std::string("'") + SACCADE_CLI + "'";
  for (const auto& a : args) command += " '" + a + "'";
  command += " > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  REQUIRE_MESSAGE(status == 0, command << "\n" << text.str());
}

size_t count_files(const fs::path& dir, const std::string& extension) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == extension;
  return n;
}

}  // namespace

TEST_CASE("round trip: the Xtion recorded by saccade run replays through the file backend") {
  const fs::path out = scratch_dir("roundtrip_xtion");
  saccade_run({"run", (kExamples / "sim_record_xtion.yaml").string(), "--out", out.string(),
               "--quiet", "--set", "xtion.end=0.3"},
              out / "record.log");
  const fs::path rec = out / "recording" / "xtion";
  REQUIRE(count_files(rec / "color", ".png") == 9);
  REQUIRE(count_files(rec / "depth", ".png") == 9);

  Harness h;
  auto replay = h.make("saccade.drivers.xtion",
                       {{"backend", "file"},
                        {"color", (rec / "color").string()},
                        {"depth", (rec / "depth").string()},
                        {"audio", (rec / "audio.wav").string()},
                        {"truth", (rec / "truth.jsonl").string()}});
  auto fresh = h.make("saccade.drivers.xtion",
                      {{"scene", (kScenes / "living_room.yaml").string()}, {"end", "0.3"}});
  const auto played = run_all(*replay), simulated = run_all(*fresh);
  REQUIRE(played.size() == 9);
  REQUIRE(simulated.size() == 9);
  for (size_t i = 0; i < played.size(); ++i) {
    CAPTURE(i);
    for (size_t port = 0; port < 5; ++port) {
      REQUIRE(played[i][port]);
      CHECK(played[i][port]->timestamp_ns == simulated[i][port]->timestamp_ns);
    }
    CHECK(image_bytes(played[i][0]) == image_bytes(simulated[i][0]));  // color
    CHECK(image_bytes(played[i][1]) == image_bytes(simulated[i][1]));  // depth (mm)
    CHECK(played[i][0].image()->intrinsics.fx == simulated[i][0].image()->intrinsics.fx);
    const saccade_audio_t* a = played[i][2].audio();
    const saccade_audio_t* b = simulated[i][2].audio();
    REQUIRE(a->frames == b->frames);
    REQUIRE(a->channels == b->channels);
    CHECK(a->sample_rate == b->sample_rate);
    CHECK(std::memcmp(a->data, b->data, sizeof(float) * a->frames * a->channels) == 0);
    CHECK(text_of(played[i][3]) == text_of(simulated[i][3]));
    const saccade_objects_t* oa = played[i][4].objects();
    const saccade_objects_t* ob = simulated[i][4].objects();
    REQUIRE(oa->count == ob->count);
    for (uint32_t k = 0; k < oa->count; ++k)
      CHECK(std::memcmp(&oa->items[k], &ob->items[k], sizeof(saccade_object_t)) == 0);
  }
}

TEST_CASE("round trip: a recorded SICK scan replays through the PCD file backend") {
  if (!SACCADE_HAVE_PCL_IO) {
    MESSAGE("saccade_io_pcl (PCL) is not built: no PCD writer to record with");
    return;
  }
  const fs::path out = scratch_dir("roundtrip_sick3d");
  // Two fast scans of 181 × 210 keep the test short.
  saccade_run({"run", (kExamples / "sim_record_sick3d.yaml").string(), "--out", out.string(),
               "--quiet", "--set", "laser.points=181", "--set", "laser.scan_time=0.5",
               "--set", "laser.end=1.0"},
              out / "record.log");
  const fs::path rec = out / "recording" / "sick3d";
  REQUIRE(count_files(rec, ".pcd") == 2);

  Harness h;
  auto replay = h.make("saccade.drivers.sick3d", {{"backend", "file"},
                                                  {"pcd", rec.string()},
                                                  {"truth", (rec / "truth.jsonl").string()},
                                                  {"scan_time", "0.5"}});
  auto fresh = h.make("saccade.drivers.sick3d",
                      {{"scene", (kScenes / "office_corridor.yaml").string()},
                       {"scan_time", "0.5"}, {"end", "1.0"}});
  const auto played = run_all(*replay), simulated = run_all(*fresh);
  REQUIRE(played.size() == 2);
  REQUIRE(simulated.size() == 2);
  for (size_t i = 0; i < played.size(); ++i) {
    CAPTURE(i);
    for (size_t port = 0; port < 5; ++port)
      CHECK(played[i][port]->timestamp_ns == simulated[i][port]->timestamp_ns);
    const cv::Mat ra = mat_of(played[i][0]), rb = mat_of(simulated[i][0]);
    REQUIRE(ra.size() == cv::Size(181, 210));
    CHECK(cv::countNonZero(ra) == cv::countNonZero(rb));
    CHECK(cv::countNonZero(rb) > 1000);
    // Range from |(x, y, z)| of float points: within float rounding of the scanned range.
    CHECK(cv::norm(ra, rb, cv::NORM_INF) < 1e-4);
    CHECK(image_bytes(played[i][1]) == image_bytes(simulated[i][1]));  // reflectance
    const saccade_points_t* pa = played[i][2].points();
    const saccade_points_t* pb = simulated[i][2].points();
    REQUIRE(pa->width == pb->width);
    REQUIRE(pa->height == pb->height);
    for (uint32_t k = 0; k < pa->count; k += 97) {
      float xa[3], xb[3];
      std::memcpy(xa, pa->data + size_t(k) * pa->point_stride, 12);
      std::memcpy(xb, pb->data + size_t(k) * pb->point_stride, 12);
      for (int d = 0; d < 3; ++d)
        CHECK((xa[d] == xb[d] || (std::isnan(xa[d]) && std::isnan(xb[d]))));
    }
    CHECK(text_of(played[i][3]) == text_of(simulated[i][3]));
  }
}

TEST_CASE("round trip: a recorded Bumblebee pair replays through the image-folder backend") {
  const fs::path out = scratch_dir("roundtrip_bumblebee");
  const fs::path rec = out / "recording" / "bumblebee";
  saccade_run({"run", (kExamples / "sim_record_bumblebee.yaml").string(), "--out", out.string(),
               "--quiet", "--set", "stereo.end=0.2", "--set",
               "stereo.calibration=" + (rec / "stereo.yml").string()},
              out / "record.log");
  REQUIRE(count_files(rec / "left", ".png") == 6);
  REQUIRE(count_files(rec / "right", ".png") == 6);
  Harness h;
  auto replay = h.make("saccade.drivers.bumblebee",
                       {{"backend", "file"},
                        {"left", (rec / "left").string()},
                        {"right", (rec / "right").string()},
                        {"truth", (rec / "truth.jsonl").string()},
                        {"calibration", (rec / "stereo.yml").string()}});
  auto fresh = h.make("saccade.drivers.bumblebee",
                      {{"scene", (kScenes / "approach.yaml").string()},
                       {"resolution", "320x240"}, {"end", "0.2"}});
  const auto played = run_all(*replay), simulated = run_all(*fresh);
  REQUIRE(played.size() == 6);
  REQUIRE(simulated.size() == 6);
  for (size_t i = 0; i < played.size(); ++i) {
    CAPTURE(i);
    for (size_t port = 0; port < 4; ++port)
      CHECK(played[i][port]->timestamp_ns == simulated[i][port]->timestamp_ns);
    CHECK(image_bytes(played[i][0]) == image_bytes(simulated[i][0]));
    CHECK(image_bytes(played[i][1]) == image_bytes(simulated[i][1]));
    CHECK(played[i][0].image()->intrinsics.fx == simulated[i][0].image()->intrinsics.fx);
    CHECK(text_of(played[i][2]) == text_of(simulated[i][2]));
  }
}
