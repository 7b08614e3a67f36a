// Tests of saccade.control.active_view through the plugin ABI: hand-computed frame sequences of
// the state machine (three attempts at +step, +2·step, +3·step then giving up and going home;
// acceptance stops; waiting for the camera; the person's side; the deepest scan column), the
// refusals, and a closed loop with the simulated pan-tilt camera of saccade.drivers.pantilt on
// configs/scenes/apartment_person.yaml, checked against the simulator's truth.
#include <saccade/test/harness.hpp>

#include <optional>

using namespace saccade::test;

namespace {
const char* kId = "saccade.control.active_view";
constexpr float kIdle = 0, kMoving = 1, kJudging = 2, kAccepted = 3, kGaveUp = 4;

PacketRef named_vector(Harness& h, const std::vector<std::pair<std::string, float>>& elements,
                       int64_t timestamp_ns = 0) {
  PacketRef p = h.packets->vector(h.next_pool++, uint32_t(elements.size()), true);
  for (size_t k = 0; k < elements.size(); ++k) {
    p.vector()->data[k] = elements[k].second;
    std::snprintf(p.vector()->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                  elements[k].first.c_str());
  }
  p->timestamp_ns = timestamp_ns;
  return p;
}

// What one call gave: the command (if any) and the status.
struct Step {
  std::optional<std::pair<float, float>> command;
  float state, attempt, target_pan;
};

struct Frames {
  Harness& h;
  NodeInstance& node;
  int64_t frame = 0;

  // One classified frame: the verdict (the reject node's {rejected, confidence}), and optional
  // state, person and scan packets.
  Step operator()(float rejected, PacketRef state = {}, PacketRef person = {},
                  PacketRef scan = {}) {
    const int64_t t = frame++ * 33'333'333;
    PacketRef verdict = named_vector(h, {{"rejected", rejected}, {"confidence", 0.2f}}, t);
    auto out = h.run(node, {verdict, state, person, scan}, t);
    REQUIRE(out.size() == 2);
    REQUIRE(out[1]);
    CHECK(names_of(out[1]) ==
          std::vector<std::string>{"state", "attempt", "target_pan", "target_tilt", "pan"});
    const std::vector<float> status = values_of(out[1]);
    Step s{std::nullopt, status[0], status[1], status[2]};
    if (out[0]) {
      CHECK(names_of(out[0]) == std::vector<std::string>{"pan", "tilt"});
      const std::vector<float> c = values_of(out[0]);
      s.command = std::make_pair(c[0], c[1]);
    }
    return s;
  }
};

float pan_of(const Step& s) {
  REQUIRE(s.command);
  return s.command->first;
}

PacketRef pantilt_state(Harness& h, float pan, float moving, float tilt = 0) {
  return named_vector(h, {{"pan", pan}, {"tilt", tilt}, {"pan_speed", 0}, {"tilt_speed", 0},
                          {"moving", moving}});
}

// A person object at `position` in the camera's optical frame (x right, y down, z forward).
PacketRef person_at(Harness& h, float x, float z, const std::string& label = "person") {
  PacketRef p = h.objects({{label, 0, 0, 10, 10}});
  saccade_object_t& o = p.objects()->items[0];
  o.flags |= SACCADE_OBJECT_HAS_POSITION;
  o.position[0] = x;
  o.position[1] = 0;
  o.position[2] = z;
  return p;
}
}  // namespace

TEST_CASE("active_view: fixed_pan, three attempts at +step, +2 step, +3 step, then home") {
  Harness h;
  // No state input: the frame after a command is taken as moving, then still.
  auto node = h.make(kId, {{"settle_frames", "2"}, {"step_deg", "30"}});
  Frames f{h, *node};
  Step s = f(1);  // still frame 1 of 2: no verdict yet
  CHECK(!s.command);
  CHECK(s.state == kIdle);
  s = f(1);  // still frame 2: rejected → attempt 1
  REQUIRE(s.command);
  CHECK(*s.command == std::make_pair(30.0f, 0.0f));
  CHECK(s.state == kMoving);
  CHECK(s.attempt == 1);
  CHECK(!f(1).command);          // the camera moves
  CHECK(f(1).state == kJudging);  // still frame 1 at the new view
  s = f(1);                      // still frame 2: rejected again
  REQUIRE(s.command);
  CHECK(s.command->first == 60);
  CHECK(s.attempt == 2);
  f(1);
  f(1);
  s = f(1);
  REQUIRE(s.command);
  CHECK(s.command->first == 90);
  CHECK(s.attempt == 3);
  f(1);
  f(1);
  s = f(1);  // third view rejected: give up, back home
  REQUIRE(s.command);
  CHECK(*s.command == std::make_pair(0.0f, 0.0f));
  CHECK(s.state == kGaveUp);
  CHECK(s.attempt == 3);
  for (int k = 0; k < 10; ++k) {
    s = f(1);
    CHECK(!s.command);
    CHECK(s.state == kGaveUp);
  }
  // An accepted view (after settling) ends it.
  f(0);
  CHECK(f(0).state == kAccepted);
}

TEST_CASE("active_view: an accepted view stops the attempts; a new rejection starts afresh") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "2"}, {"step_deg", "-25"}, {"on_give_up", "stay"}});
  Frames f{h, *node};
  f(1);
  Step s = f(1);
  REQUIRE(s.command);
  CHECK(s.command->first == -25);  // the sign of step_deg is the side
  f(0);
  f(0);
  s = f(0);
  CHECK(!s.command);
  CHECK(s.state == kAccepted);
  for (int k = 0; k < 20; ++k) {
    s = f(0);
    CHECK(!s.command);
    CHECK(s.state == kAccepted);
  }
  // One rejected frame goes back to idle; it must last settle_frames more frames.
  CHECK(f(1).state == kIdle);
  CHECK(!f(1).command);
  s = f(1);
  REQUIRE(s.command);
  CHECK(s.command->first == -50);  // the new episode starts from -25
  CHECK(s.attempt == 1);
  // NaN is no verdict: the frame is not judged.
  f(1);
  f(std::nanf(""));
  s = f(std::nanf(""));
  CHECK(!s.command);
  CHECK(s.state == kJudging);
  s = f(1);
  REQUIRE(s.command);
  CHECK(s.command->first == -75);
}

TEST_CASE("active_view: waits until the camera has stopped at the target") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "3"}, {"step_deg", "40"}});
  Frames f{h, *node};
  // The camera starts at pan 10 (not home): the episode starts from where it is.
  for (int k = 0; k < 2; ++k) CHECK(!f(1, pantilt_state(h, 10, 0)).command);
  Step s = f(1, pantilt_state(h, 10, 0));
  REQUIRE(s.command);
  CHECK(s.command->first == 50);
  // Moving, or still short of the target (a stale state): not judged, however long.
  for (float pan : {12.f, 14.f, 16.f, 30.f, 48.f}) CHECK(f(1, pantilt_state(h, pan, 1)).state == kMoving);
  for (int k = 0; k < 5; ++k) CHECK(f(1, pantilt_state(h, 30, 0)).state == kMoving);
  CHECK(f(1, pantilt_state(h, 50, 0)).state == kJudging);
  CHECK(!f(1, pantilt_state(h, 50, 0)).command);
  s = f(1, pantilt_state(h, 50, 0));
  REQUIRE(s.command);
  CHECK(s.command->first == 90);  // 10 + 2·40
  // Limits: pan_max 60 clamps 10 + 3·40 = 130 to 60; the command goes within the limits.
  auto limited = h.make(kId, {{"settle_frames", "1"}, {"step_deg", "40"}, {"pan_max", "60"}});
  Frames g{h, *limited};
  CHECK(pan_of(g(1, pantilt_state(h, 0, 0))) == 40);
  // settle_frames 1: the frame the camera arrives is judged at once. 80 is clamped to 60.
  CHECK(pan_of(g(1, pantilt_state(h, 40, 0))) == 60);
  // 120 clamps to 60 = where it is: the other side, 0 − 3·40.
  CHECK(pan_of(g(1, pantilt_state(h, 60, 0))) == -120);
}

TEST_CASE("active_view: move_timeout_s judges from where the camera stopped") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "1"}, {"move_timeout_s", "0.2"}});
  Frames f{h, *node};
  CHECK(pan_of(f(1, pantilt_state(h, 0, 0))) == 30);
  for (int k = 0; k < 6; ++k) CHECK(f(1, pantilt_state(h, 20, 0)).state == kMoving);  // 0.2 s
  Step s = f(1, pantilt_state(h, 20, 0));  // 7 frames = 0.233 s > 0.2 s
  CHECK(s.state == kMoving);
  CHECK(pan_of(s) == 60);  // judged at once (settle 1) from pan 20: 0 + 2·30
  bool warned = false;
  for (const auto& line : h.logs) warned = warned || contains(line, "within move_timeout_s");
  CHECK(warned);
}

TEST_CASE("active_view: an unnamed state is read in the pan-tilt's order") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "1"}});
  Frames f{h, *node};
  // [pan, tilt, pan_speed, tilt_speed, moving]
  CHECK(!f(1, h.vector({5, 2, 60, 0, 1})).command);  // moving: not judged
  Step s = f(1, h.vector({5, 2, 0, 0, 0}));
  CHECK(*s.command == std::make_pair(35.0f, 2.0f));  // from pan 5, the tilt kept
  CHECK(f(1, h.vector({35, 2})).state == kMoving);  // no 'moving' element: still; judged
}

TEST_CASE("active_view: avoid_person pans away from the person's side") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "1"}, {"strategy", "avoid_person"}});
  // A person on the right (x > 0 in the optical frame): azimuth −18.4°, pan to the left.
  {
    Frames f{h, *node};
    CHECK(pan_of(f(1, pantilt_state(h, 0, 0), person_at(h, 0.5f, 1.5f))) == 30);
    // Nobody seen now: the side is kept.
    CHECK(pan_of(f(1, pantilt_state(h, 30, 0))) == 60);
  }
  node->reset();
  {
    Frames f{h, *node};
    CHECK(pan_of(f(1, pantilt_state(h, 0, 0), person_at(h, -0.5f, 1.5f))) == -30);
    // The nearest person decides, whatever the order; other labels are not people.
    PacketRef two = h.objects({{"person", 0, 0, 1, 1}, {"person", 0, 0, 1, 1}, {"chair", 0, 0, 1, 1}});
    const float xs[] = {-0.3f, 2.0f, 0.1f}, zs[] = {3.0f, 2.0f, 1.0f};
    for (int k = 0; k < 3; ++k) {
      auto& o = two.objects()->items[k];
      o.flags |= SACCADE_OBJECT_HAS_POSITION;
      o.position[0] = xs[k];
      o.position[2] = zs[k];
    }
    // At pan −30, the nearer person (x = 2, z = 2) is at −30 − 45 = −75 ≤ start 0: go left, +60.
    CHECK(pan_of(f(1, pantilt_state(h, -30, 0), two)) == 60);
  }
  // Without anyone seen it is fixed_pan; in the robot frame a person at y > 0 is on the left.
  auto robot = h.make(kId, {{"settle_frames", "1"}, {"strategy", "avoid_person"},
                            {"person_frame", "robot"}, {"step_deg", "20"}});
  Frames r{h, *robot};
  PacketRef left = person_at(h, 1.0f, 0.0f);
  left.objects()->items[0].position[1] = 0.5f;  // x 1, y 0.5: 26.6° left
  CHECK(pan_of(r(1, {}, left)) == -20);
}

TEST_CASE("active_view: deepest turns to the column of largest range") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "1"}, {"strategy", "deepest"}});
  // 7 columns at 90, 60, 30, 0, −30, −60, −90°. Row 0 sees far in column 0 (a reading through a
  // window), rows 1 and 2 do not: the column's median is what counts.
  cv::Mat scan = (cv::Mat_<float>(3, 7) << 40, 2, 8, 3, 2, 5, 1,  //
                  1, 2, 8, 3, 2, 5, 1,                            //
                  1, 2, 8, 0, 2, 5, 1);
  Frames f{h, *node};
  CHECK(pan_of(f(1, pantilt_state(h, 0, 0), {}, h.map(scan))) == 30);  // 8 m
  // Looked at 0 and 30: at least 30° from both → −60 (5 m).
  CHECK(pan_of(f(1, pantilt_state(h, 30, 0))) == -60);
  // Left: 90 (1), 60 (2), −30 (2), −90 (1): the tie 60 / −30 goes to the nearer to 0.
  CHECK(pan_of(f(1, pantilt_state(h, -60, 0))) == -30);
  // Hand check of the median against numpy.
  const std::string out = run_python(
      scratch_dir(fs::temp_directory_path(), "saccade_active_view_median"),
      "import numpy as np\n"
      "a = np.array([[40,2,8,3,2,5,1],[1,2,8,3,2,5,1],[1,2,8,0,2,5,1]], float)\n"
      "a[a == 0] = np.nan\n"
      "print(int(np.argmax(np.nanmedian(a, axis=0))))\n");
  CHECK(std::stoi(out) == 2);  // column 2 = 30°
  // Without a scan, deepest is fixed_pan.
  auto blind = h.make(kId, {{"settle_frames", "1"}, {"strategy", "deepest"}});
  Frames b{h, *blind};
  CHECK(pan_of(b(1)) == 30);
}

TEST_CASE("active_view: home_after_s returns home after an accepted look elsewhere") {
  Harness h;
  auto node = h.make(kId, {{"settle_frames", "1"}, {"home_after_s", "0.1"}});
  Frames f{h, *node};
  CHECK(pan_of(f(1)) == 30);  // t 0
  f(0);                               // t 33 ms moving
  CHECK(f(0).state == kAccepted);     // t 67 ms accepted
  CHECK(!f(0).command);                // t 100 ms: 33 ms accepted
  CHECK(!f(0).command);
  CHECK(!f(0).command);
  Step s = f(0);  // t 200 ms: 133 ms ≥ 100 ms
  CHECK(pan_of(s) == 0);
  CHECK(s.state == kMoving);
  CHECK(f(0).state == kMoving);
  CHECK(f(0).state == kAccepted);  // back home (idle), judged at once: accepted, stays
  for (int k = 0; k < 10; ++k) CHECK(!f(0).command);
}

TEST_CASE("active_view: bad params and inputs are refused with a message") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"step_deg", "0"}}), "param 'step_deg': must not be 0"));
  CHECK(contains(h.create_error(kId, {{"pan_min", "10"}, {"pan_max", "-10"}}),
                 "must be ordered min <= max"));
  CHECK(contains(h.create_error(kId, {{"home_pan", "100"}, {"pan_max", "90"}}),
                 "params 'home_pan'/'home_tilt' (100.000000, 0.000000) lie outside the limits"));
  CHECK(contains(h.create_error(kId, {{"rejected_element", ""}}), "param 'rejected_element'"));
  auto node = h.make(kId, {{"rejected_element", "reject"}});
  auto error_of = [&](const std::vector<PacketRef>& in) -> std::string {
    try {
      h.run(*node, in);
    } catch (const saccade::host::NodeError& e) {
      CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
      return e.what();
    }
    return "";
  };
  CHECK(contains(error_of({named_vector(h, {{"rejected", 1}, {"confidence", 0}})}),
                 "input 'rejected': the named vector has no element 'reject' (param "
                 "'rejected_element'); its elements: rejected, confidence"));
  CHECK(contains(error_of({h.vector({})}), "input 'rejected': empty vector"));
  CHECK(contains(error_of({h.vector({1}), named_vector(h, {{"tilt", 0}})}),
                 "input 'state': expected a finite 'pan' (deg)"));
  CHECK(contains(error_of({h.vector({1}), named_vector(h, {{"tilt", 0}})}), "got the elements tilt"));
  CHECK(contains(error_of({h.vector({1}), h.vector({4})}), "got 1 unnamed elements"));
  CHECK(contains(error_of({h.vector({1}), {}, {}, h.map(cv::Mat::ones(2, 1, CV_32F))}),
                 "input 'scan': a range image needs at least 2 columns"));
  // An unnamed verdict is element 0, compared with reject_threshold.
  auto below = h.make(kId, {{"settle_frames", "1"}, {"reject_threshold", "20000"}});
  CHECK(!h.run(*below, {h.vector({19999})})[0]);
  auto at = h.make(kId, {{"settle_frames", "1"}, {"reject_threshold", "20000"}});
  CHECK(h.run(*at, {h.vector({20000})})[0]);
}

// ---- Closed loop with the simulated pan-tilt camera

namespace {
// Rejected when a person is in view: the truth's stand-in for a classifier that doubts.
float person_in_view(const PacketRef& truth_objects) {
  const saccade_objects_t& o = *truth_objects.objects();
  for (uint32_t k = 0; k < o.count; ++k)
    if (std::string(o.items[k].label) == "person" &&
        attribute(o.items[k], "visibility") > 0.05f)
      return 1;
  return 0;
}

struct Loop {
  std::vector<float> pans, rejected, states;
  int commands = 0;
};

// Frames of apartment_person.yaml from 26 s (the robot walks into the kitchen, the resident
// ahead of it, slightly to the left), the camera steered by active_view through a one-frame
// delay, as a `delay: 1` edge does.
Loop closed_loop(const std::map<std::string, std::string>& params, int frames) {
  Harness h;
  h.registry.add_library(SACCADE_DRIVERS_PLUGIN);
  auto ptu = h.make("saccade.drivers.pantilt",
                    {{"scene", std::string(SACCADE_SOURCE_DIR) +
                                   "/configs/scenes/apartment_person.yaml"},
                     {"start", "26"}, {"width", "160"}, {"height", "120"}, {"noise", "false"}});
  auto look = h.make(kId, params);
  Loop loop;
  PacketRef command;
  for (int k = 0; k < frames; ++k) {
    auto cam = h.run(*ptu, {command});  // image, state, truth, truth_objects
    REQUIRE(cam.size() == 4);
    const float rejected = person_in_view(cam[3]);
    loop.pans.push_back(values_of(cam[1])[0]);
    loop.rejected.push_back(rejected);
    PacketRef verdict = named_vector(h, {{"rejected", rejected}}, cam[1]->timestamp_ns);
    auto out = h.run(*look, {verdict, cam[1], cam[3]}, cam[1]->timestamp_ns);
    command = out[0];
    loop.commands += command ? 1 : 0;
    loop.states.push_back(values_of(out[1])[0]);
  }
  return loop;
}
}  // namespace

TEST_CASE("active_view: closed loop, avoid_person turns the simulated camera off the person") {
  const Loop loop = closed_loop(
      {{"strategy", "avoid_person"}, {"step_deg", "45"}, {"settle_frames", "3"}}, 45);
  // The resident is in view at first (truth), so the view is rejected.
  CHECK(loop.rejected[0] == 1);
  CHECK(loop.pans[0] == 0);
  // She is to the left: the camera pans right to −45 (60°/s: 0.75 s), where she is out of view,
  // and the view is accepted; one command in all.
  CHECK(loop.commands == 1);
  CHECK(loop.pans.back() == doctest::Approx(-45));
  CHECK(loop.rejected.back() == 0);
  CHECK(loop.states.back() == kAccepted);
  // The pan went down monotonically at 2° per frame.
  for (size_t k = 1; k < loop.pans.size(); ++k) CHECK(loop.pans[k] <= loop.pans[k - 1]);
  CHECK(std::count(loop.pans.begin(), loop.pans.end(), -45.0f) >= 3);
}

TEST_CASE("active_view: closed loop, fixed_pan toward the person needs three attempts") {
  const Loop loop =
      closed_loop({{"strategy", "fixed_pan"}, {"step_deg", "15"}, {"settle_frames", "3"}}, 45);
  // Frames 0-2 at pan 0 are rejected; the command of frame 2 reaches the camera with frame 3
  // (the delay), which then moves 2° per frame (60°/s at 30 FPS): 15° from frame 10 on.
  CHECK(loop.states[1] == kIdle);
  CHECK(loop.states[2] == kMoving);
  CHECK(loop.pans[3] == 2);
  CHECK(loop.pans[10] == 15);
  // The truth has her in view at 15° and 30°, so those views are rejected and the camera goes
  // on, 15° each time (frames 12 and 22); at 45° she is out of view and the view is accepted.
  for (int k : {10, 11, 12}) CHECK((loop.pans[k] == 15 && loop.rejected[k] == 1));
  for (int k : {20, 21, 22}) CHECK((loop.pans[k] == 30 && loop.rejected[k] == 1));
  CHECK(loop.commands == 3);
  CHECK(loop.pans.back() == 45);
  CHECK(loop.rejected.back() == 0);
  CHECK(loop.states.back() == kAccepted);
  CHECK(loop.states[32] == kAccepted);
}
