// Tests of saccade.drivers.xtion's device backend through the plugin ABI, on a machine without
// an Xtion: start fails with one clear line for no OpenNI2 device, an unknown URI, a missing or
// broken .oni recording, and an ALSA device that does not exist (ALSA's own reason computed
// here with snd_pcm_open); and, through OpenNI2's "Dummy" device (its bundled test driver, a
// 320x240 scene of a moving disc whose first depth row is 2000 mm and whose first color pixel
// is pure blue), frames that flow to the ports as BGR8 and DEPTH16 pairs stamped with the steady
// clock minus the latency, counters, TRY_AGAIN between frames and a prompt stop.
#include "test_scene.hpp"

#include <alsa/asoundlib.h>

#include <chrono>
#include <numbers>
#include <thread>

using namespace saccade::test;

namespace {

const char* kXtionDeviceId = "saccade.drivers.xtion";
enum { kDevColor, kDevDepth, kDevAudio };

bool xtion_one_line(const std::string& s) { return s.find('\n') == std::string::npos; }

// ALSA's reason for not opening `name` for capture, as the node should report it.
std::string xtion_alsa_reason(const std::string& name) {
  snd_pcm_t* pcm = nullptr;
  const int rc = snd_pcm_open(&pcm, name.c_str(), SND_PCM_STREAM_CAPTURE, SND_PCM_NONBLOCK);
  if (rc >= 0) {
    snd_pcm_close(pcm);
    return "";
  }
  return snd_strerror(rc);
}

// Steps a device source until it emits color and depth, at most `seconds`.
NodeInstance::Result xtion_next_frame(NodeInstance& node, double seconds, int* try_again = nullptr) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    auto r = node.process({}, 0);
    if (r.status == SACCADE_OK && r.outputs[kDevColor]) return r;
    if (r.status == SACCADE_TRY_AGAIN && try_again) ++*try_again;
    REQUIRE((r.status == SACCADE_TRY_AGAIN || r.status == SACCADE_OK));
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  FAIL("no frame from the device within " << seconds << " s");
  return {};
}

uint64_t xtion_counter(const NodeInstance& node, const std::string& name) {
  for (const auto& c : node.counters())
    if (c.name == name) return c.value;
  FAIL("no counter '" << name << "'");
  return 0;
}

}  // namespace

TEST_CASE("xtion device: without a device or with bad names, start fails with one clear line") {
  const fs::path dir = scratch_dir("xtion_device_errors");
  Harness h;
  const std::string none = h.create_error(kXtionDeviceId, {{"backend", "device"}});
  CHECK(contains(none, "saccade.drivers.xtion: backend 'device': no OpenNI2 device found (OpenNI2: "));
  CHECK(contains(none, "); check the USB cable, that the Xtion shows in lsusb, and the udev rule "
                       "(docs/drivers.md)"));
  CHECK(xtion_one_line(none));

  const std::string uri = h.create_error(kXtionDeviceId, {{"backend", "device"}, {"uri", "1d27/0601@9/99"}});
  CHECK(contains(uri, "backend 'device': OpenNI2 device '1d27/0601@9/99' cannot be opened (OpenNI2: "));
  CHECK(contains(uri, "check the URI (empty = the first device)"));
  CHECK(xtion_one_line(uri));

  const std::string missing = (dir / "none.oni").string();
  CHECK(contains(h.create_error(kXtionDeviceId, {{"backend", "device"}, {"uri", missing}}),
                 "backend 'device': recording '" + missing + "': no such file"));
  const fs::path broken = dir / "broken.oni";
  write_text(broken, "not a recording\n");
  const std::string oni = h.create_error(kXtionDeviceId, {{"backend", "device"}, {"uri", broken.string()}});
  CHECK(contains(oni, "recording '" + broken.string() + "': OpenNI2's file device cannot open it (OpenNI2: "));
  CHECK(xtion_one_line(oni));

  // The microphones are opened first: their error shows with or without a camera.
  const std::string reason = xtion_alsa_reason("hw:9");
  REQUIRE_MESSAGE(!reason.empty(), "an ALSA capture device hw:9 exists here");
  const std::string alsa = h.create_error(kXtionDeviceId, {{"backend", "device"}, {"audio_device", "hw:9"}});
  const std::string expected = "saccade.drivers.xtion: backend 'device': ALSA device 'hw:9': " +
                               reason + " (arecord -l lists the capture devices)";
  CHECK(alsa.ends_with(expected));  // after the host's "<instance>: start failed: "
  CHECK(xtion_one_line(alsa));
  const std::string named = h.create_error(kXtionDeviceId, {{"backend", "device"}, {"audio_device", "plughw:CARD=NoSuchCard"}});
  CHECK(contains(named, "ALSA device 'plughw:CARD=NoSuchCard': " + xtion_alsa_reason("plughw:CARD=NoSuchCard")));

  CHECK(contains(h.create_error(kXtionDeviceId, {{"backend", "device"}, {"fps", "0.4"}}), "fps 0.4"));
}

TEST_CASE("xtion device: OpenNI2's Dummy device streams color and depth pairs to the ports") {
  Harness h;
  auto node = h.create(kXtionDeviceId, {{"backend", "device"}, {"uri", "Dummy"}, {"resolution", "320x240"},
                                        {"latency", "0.005"}});
  const auto t0 = std::chrono::steady_clock::now();
  node->start();
  int try_again = 0;
  int64_t previous = 0;
  for (int k = 0; k < 3; ++k) {
    const auto r = xtion_next_frame(*node, 5.0, &try_again);
    const int64_t after = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::steady_clock::now().time_since_epoch()).count();
    const saccade_image_t* color = r.outputs[kDevColor].image();
    const saccade_image_t* depth = r.outputs[kDevDepth].image();
    REQUIRE(color);
    REQUIRE(depth);
    CHECK(color->width == 320);
    CHECK(color->height == 240);
    CHECK(color->format == SACCADE_PIXEL_BGR8);
    CHECK(depth->format == SACCADE_PIXEL_DEPTH16);
    CHECK(depth->width == 320);
    // The 58° x 45° model at 320x240.
    CHECK(color->intrinsics.fx == doctest::Approx(160.0 / std::tan(29.0 * std::numbers::pi / 180)));
    // The Dummy driver writes 2000 mm over the first depth row and 255 into the blue byte of
    // the first RGB pixel: blue comes first in BGR.
    const cv::Mat d = mat_of(r.outputs[kDevDepth]);
    CHECK(cv::countNonZero(d.row(0) != 2000) == 0);
    const cv::Mat c = mat_of(r.outputs[kDevColor]);
    CHECK(c.at<cv::Vec3b>(0, 0) == cv::Vec3b(255, 0, 0));
    // Stamped with the steady clock at reception minus 5 ms: no later than now - 5 ms, and after
    // the device was started (minus the latency).
    const int64_t ts = r.outputs[kDevColor]->timestamp_ns;
    CHECK(r.outputs[kDevDepth]->timestamp_ns == ts);
    CHECK(ts <= after - 5'000'000);
    CHECK(ts >= std::chrono::duration_cast<std::chrono::nanoseconds>(t0.time_since_epoch()).count() - 5'000'000);
    CHECK(ts > previous);
    previous = ts;
    CHECK(!r.outputs[kDevAudio]);  // no audio_device
  }
  // Pairs come at 30 Hz and at most 4 wait: polling faster than that empties the queue, and the
  // node then says TRY_AGAIN rather than blocking.
  bool polled_empty = try_again > 0;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!polled_empty && std::chrono::steady_clock::now() < until) {
    const auto r = node->process({}, 0);
    REQUIRE((r.status == SACCADE_OK || r.status == SACCADE_TRY_AGAIN));
    polled_empty = r.status == SACCADE_TRY_AGAIN;
  }
  CHECK(polled_empty);
  CHECK(xtion_counter(*node, "frames") >= 3);
  CHECK(xtion_counter(*node, "reconnects") == 0);
  CHECK(xtion_counter(*node, "bad") == 0);
  const auto before_stop = std::chrono::steady_clock::now();
  node->stop();
  // stop ends the reader thread within its wait (100 ms), not after a device timeout.
  CHECK(std::chrono::steady_clock::now() - before_stop < std::chrono::seconds(2));
  // Counters survive the stop; a second start opens the device again.
  CHECK(xtion_counter(*node, "frames") >= 3);
  node->start();
  (void)xtion_next_frame(*node, 5.0);
  node->stop();
}

TEST_CASE("xtion device: a mode the device does not offer is refused, listing those it does") {
  Harness h;
  const std::string e = h.create_error(kXtionDeviceId, {{"backend", "device"}, {"uri", "Dummy"}});
  CHECK(contains(e, "OpenNI2 device 'Dummy': no color mode 640x480 RGB888 at 30 fps (it offers "
                    "320x240 RGB888 at 30 fps); set resolution and fps to one of them"));
  CHECK(xtion_one_line(e));
}
