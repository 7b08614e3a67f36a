// Tests of saccade.track.people through the plugin ABI on scripted scenes: people on the floor
// seen by a pinhole camera (f = 250 px, 320x240, at 1.2 m), each drawn with a skin-coloured
// head and a shirt of its own colour. Truth is the script: two people whose paths meet and turn
// back keep their ids with colour and swap them on position alone; a missed detection for fewer
// than max_misses frames keeps the track; MOTA and id switches on a sequence with entries,
// exits, missed detections and false alarms, against the values counted by hand.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <map>

using namespace saccade::test;

namespace {

const char* kId = "saccade.track.people";
constexpr double kFocal = 250, kCameraZ = 1.2;
constexpr int64_t kFrameNs = 100'000'000;  // 10 Hz

struct Person {
  float x, y;  // floor, m (x forward, y left)
  cv::Scalar shirt;
  bool face = true;
  float height = 1.75f;
};

// The head box of a person: 0.18 m wide, 0.25 m tall, top at the head top.
cv::Rect2f head_box(const Person& p) {
  const double s = kFocal / p.x;
  const double u = 160 - p.y * s, v = 120 - (p.height - kCameraZ) * s;
  return cv::Rect2f(float(u - 0.09 * s), float(v), float(0.18 * s), float(0.25 * s));
}

// Far people first, so nearer ones occlude them.
cv::Mat draw(const std::vector<Person>& people) {
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(90, 110, 100));
  std::vector<const Person*> order;
  for (const Person& p : people) order.push_back(&p);
  std::sort(order.begin(), order.end(),
            [](const Person* a, const Person* b) { return a->x > b->x; });
  for (const Person* p : order) {
    const cv::Rect2f head = head_box(*p);
    const double s = kFocal / p->x;
    const double cx = head.x + 0.5 * head.width;
    cv::rectangle(image, cv::Point(int(cx - 0.2 * s), int(head.y + 0.25 * s)),
                  cv::Point(int(cx + 0.2 * s), int(head.y + 0.8 * s)), p->shirt, cv::FILLED);
    cv::rectangle(image, head, cv::Scalar(120, 150, 200), cv::FILLED);
  }
  return image;
}

PacketRef detections(Harness& h, const std::vector<Person>& people) {
  PacketRef packet =
      h.packets->objects(h.next_pool++, uint32_t(std::max<size_t>(people.size(), 1)));
  saccade_objects_t& list = *packet.objects();
  for (size_t k = 0; k < people.size(); ++k) {
    saccade_object_t& o = list.items[k];
    o.id = -1;
    std::snprintf(o.label, sizeof o.label, "person");
    o.flags = SACCADE_OBJECT_HAS_BOX | SACCADE_OBJECT_HAS_POSITION;
    const cv::Rect2f b = head_box(people[k]);
    o.box[0] = b.x;
    o.box[1] = b.y;
    o.box[2] = b.width;
    o.box[3] = b.height;
    o.position[0] = people[k].x;
    o.position[1] = people[k].y;
    o.position[2] = people[k].height;
    o.attribute_count = 1;
    std::snprintf(o.attributes[0].name, SACCADE_NAME_SIZE, "face");
    o.attributes[0].value = people[k].face ? 1.0f : 0.0f;
  }
  list.count = uint32_t(people.size());
  return packet;
}

struct TrackOut {
  int64_t id;
  float x, y, vx, vy, missed;
};

std::vector<TrackOut> tracks_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.objects());
  std::vector<TrackOut> out;
  const saccade_objects_t& list = *p.objects();
  for (uint32_t k = 0; k < list.count; ++k) {
    const auto& o = *reinterpret_cast<const saccade_object_t*>(
        reinterpret_cast<const uint8_t*>(list.items) + size_t(k) * list.item_size);
    CHECK(std::string(o.label) == "person");
    CHECK((o.flags & SACCADE_OBJECT_HAS_POSITION) != 0);
    // distance and angle of the filtered position, by hand
    CHECK(attribute(o, "distance") ==
          doctest::Approx(std::sqrt(o.position[0] * o.position[0] + o.position[1] * o.position[1]))
              .epsilon(1e-5));
    CHECK(attribute(o, "angle") ==
          doctest::Approx(std::atan2(o.position[1], o.position[0]) * 57.29577951308232)
              .epsilon(1e-5));
    out.push_back({o.id, o.position[0], o.position[1], attribute(o, "vx"), attribute(o, "vy"),
                   attribute(o, "missed")});
  }
  return out;
}

// One frame: detections (and the drawn image when `with_image`) at frame k's timestamp.
std::vector<TrackOut> step(Harness& h, saccade::host::NodeInstance& node,
                           const std::vector<Person>& seen, const std::vector<Person>& drawn,
                           int k, bool with_image = true) {
  PacketRef image = with_image ? h.image(draw(drawn), SACCADE_PIXEL_BGR8) : PacketRef();
  auto out = h.run(node, {detections(h, seen), image}, int64_t(k) * kFrameNs);
  return tracks_of(out[0]);
}

// The truth person each output track is nearest to (within 0.5 m), greedily: the scenes keep
// people apart by more than 1 m except where a test says otherwise.
std::map<int, int64_t> match(const std::vector<Person>& truth, const std::vector<TrackOut>& out,
                             std::vector<bool>& used) {
  std::map<int, int64_t> m;
  used.assign(out.size(), false);
  for (size_t t = 0; t < truth.size(); ++t) {
    double best = 0.5;
    int pick = -1;
    for (size_t k = 0; k < out.size(); ++k) {
      const double d = std::hypot(out[k].x - truth[t].x, out[k].y - truth[t].y);
      if (!used[k] && d < best) {
        best = d;
        pick = int(k);
      }
    }
    if (pick >= 0) {
      used[size_t(pick)] = true;
      m[int(t)] = out[size_t(pick)].id;
    }
  }
  return m;
}

// Two people walk towards each other along y (A at x = 3.0 from y = -1.4, B at x = 3.1 from
// y = +1.4, 0.25 m per frame), come within 0.3 m and turn back. 1 if the id that follows A at the
// end is not the one it had at the start, else 0.
int a_switched_after_meeting(double colour_weight) {
  Harness h;
  auto node = h.make(kId, {{"colour_weight", std::to_string(colour_weight)},
                           {"acceleration", "20"}, {"confirm_hits", "2"}});
  const cv::Scalar red(40, 40, 220), blue(220, 60, 30);
  int64_t first_id_a = -1;
  std::vector<TrackOut> out;
  for (int k = 0; k <= 10; ++k) {
    // Closest at k = 5 (y = -0.15 and +0.15), then back the way they came.
    const int toward = k <= 5 ? k : 10 - k;
    const Person a{3.0f, float(-1.5 + 0.25 * toward + 0.1), red};
    const Person b{3.1f, float(1.5 - 0.25 * toward - 0.1), blue};
    out = step(h, *node, {a, b}, {a, b}, k);
    if (k == 2) {
      std::vector<bool> used;
      auto m = match({a, b}, out, used);
      REQUIRE(m.count(0));
      first_id_a = m[0];
    }
  }
  const Person a_end{3.0f, -1.4f, red};
  std::vector<bool> used;
  auto m = match({a_end}, out, used);
  REQUIRE(m.count(0));
  return m[0] == first_id_a ? 0 : 1;
}

}  // namespace

TEST_CASE("people: two people meeting and turning back keep their ids thanks to colour") {
  // Position alone cannot tell a meeting-and-turning-back from a crossing: the constant-velocity
  // prediction of each runs into the other, so the ids swap; the shirts' colours keep them.
  CHECK(a_switched_after_meeting(1.0) == 0);
  CHECK(a_switched_after_meeting(0.0) == 1);
}

TEST_CASE("people: two people crossing in the image with different shirts keep their ids") {
  // A walks left to right at 3 m, B right to left at 3.6 m: they pass each other in the image
  // at k = 15, where A hides B's shirt and face (B is then detected without a face, as the
  // cascade would).
  Harness h;
  auto node = h.make(kId);
  const cv::Scalar green(40, 200, 40), yellow(30, 220, 230);
  std::map<int, int64_t> first;
  int switches = 0, occluded = 0;
  for (int k = 0; k < 30; ++k) {
    const Person a{3.0f, float(-1.5 + 0.1 * k), green};
    Person b{3.6f, float(1.5 - 0.1 * k), yellow};
    const cv::Rect2f ha = head_box(a), hb = head_box(b);
    if (std::abs((ha.x + ha.width / 2) - (hb.x + hb.width / 2)) < 20) {
      b.face = false;
      ++occluded;
    }
    auto out = step(h, *node, {a, b}, {a, b}, k);
    std::vector<bool> used;
    auto m = match({a, b}, out, used);
    for (auto [person, id] : m) {
      if (first.count(person) && first[person] != id) ++switches;
      first[person] = id;
    }
  }
  CHECK(occluded >= 2);
  REQUIRE(first.size() == 2);
  CHECK(first[0] != first[1]);
  CHECK(switches == 0);
}

TEST_CASE("people: the Kalman velocity converges to the walking speed") {
  Harness h;
  auto node = h.make(kId, {{"acceleration", "0.5"}});
  std::vector<TrackOut> out;
  for (int k = 0; k < 40; ++k) {
    const Person p{float(4.0 - 0.08 * k), float(-1.0 + 0.05 * k), cv::Scalar(200, 0, 0)};
    out = step(h, *node, {p}, {p}, k);
  }
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == 1);
  CHECK(out[0].vx == doctest::Approx(-0.8).epsilon(0.01));  // m/s at 10 Hz
  CHECK(out[0].vy == doctest::Approx(0.5).epsilon(0.01));
  CHECK(out[0].x == doctest::Approx(4.0 - 0.08 * 39).epsilon(0.01));
}

TEST_CASE("people: fewer than max_misses missed frames keep the track; max_misses ends it") {
  for (int gap : {1, 2, 3}) {
    CAPTURE(gap);
    Harness h;
    auto node = h.make(kId, {{"max_misses", "3"}, {"confirm_hits", "2"}});
    int k = 0;
    auto person = [&](int frame) {
      return Person{3.0f, float(-1.0 + 0.05 * frame), cv::Scalar(0, 0, 200)};
    };
    std::vector<TrackOut> out;
    for (; k < 5; ++k) out = step(h, *node, {person(k)}, {person(k)}, k);
    REQUIRE(out.size() == 1);
    const int64_t id = out[0].id;
    for (int g = 0; g < gap; ++g, ++k) {
      out = step(h, *node, {}, {person(k)}, k);
      if (g + 1 < 3) {
        // Coasting on the prediction.
        REQUIRE(out.size() == 1);
        CHECK(out[0].id == id);
        CHECK(out[0].missed == float(g + 1));
        CHECK(out[0].y == doctest::Approx(person(k).y).epsilon(0.05));
      } else {
        CHECK(out.empty());
      }
    }
    out = step(h, *node, {person(k)}, {person(k)}, k);
    ++k;
    if (gap < 3) {
      REQUIRE(out.size() == 1);
      CHECK(out[0].id == id);
      CHECK(out[0].missed == 0);
    } else {
      CHECK(out.empty());  // a new, tentative track
      out = step(h, *node, {person(k)}, {person(k)}, k);
      REQUIRE(out.size() == 1);
      CHECK(out[0].id == id + 1);
    }
  }
}

TEST_CASE("people: only detections with a face start tracks (birth_attribute)") {
  for (const std::string birth : {"face", ""}) {
    CAPTURE(birth);
    Harness h;
    auto node = h.make(kId, {{"birth_attribute", birth}, {"confirm_hits", "1"}});
    Person p{3.0f, 0.0f, cv::Scalar(0, 200, 0)};
    p.face = false;
    auto out = step(h, *node, {p}, {p}, 0);
    CHECK(out.size() == (birth.empty() ? 1u : 0u));
    // Once started, a track follows the person without a face.
    p.face = true;
    out = step(h, *node, {p}, {p}, 1);
    REQUIRE(out.size() == 1);
    p.face = false;
    p.y = 0.05f;
    out = step(h, *node, {p}, {p}, 2);
    REQUIRE(out.size() == 1);
    CHECK(out[0].missed == 0);
  }
}

TEST_CASE("people: MOTA and id switches on a scripted sequence, as counted by hand") {
  // 30 frames. P1 walks from frame 0 to 24 then leaves, P2 walks all along but is missed at
  // frames 15 and 16, P3 enters at frame 10. A false alarm without a face at frame 5 and one
  // with a face at frame 20 (a single frame: never confirmed).
  // By hand, with confirm_hits 3 and max_misses 5: misses FN = 2 unreported frames per person
  // (6); P2's gap is coasted over (no FN); P1's track coasts 4 frames after it left (FP = 4)
  // and is deleted at the 5th; no false track, no id switch. GT = 25 + 30 + 20 = 75, so
  // MOTA = 1 - (6 + 4 + 0) / 75.
  Harness h;
  auto node = h.make(kId);
  int fn = 0, fp = 0, idsw = 0, gt = 0;
  std::map<int, int64_t> last;
  for (int k = 0; k < 30; ++k) {
    std::vector<Person> truth_people, seen;
    std::vector<int> truth_ids;
    if (k <= 24) {
      truth_people.push_back({float(2.0 + 0.04 * k), -1.5f, cv::Scalar(0, 0, 200)});
      truth_ids.push_back(1);
    }
    truth_people.push_back({3.5f, float(1.5 - 0.05 * k), cv::Scalar(200, 0, 0)});
    truth_ids.push_back(2);
    if (k >= 10) {
      truth_people.push_back({float(5.0 - 0.05 * (k - 10)), 0.2f, cv::Scalar(0, 200, 0)});
      truth_ids.push_back(3);
    }
    for (size_t t = 0; t < truth_people.size(); ++t)
      if (!(truth_ids[t] == 2 && (k == 15 || k == 16))) seen.push_back(truth_people[t]);
    if (k == 5) {
      Person ghost{4.5f, -2.5f, cv::Scalar(100, 100, 100)};
      ghost.face = false;
      seen.push_back(ghost);
    }
    if (k == 20) seen.push_back({6.0f, 2.5f, cv::Scalar(100, 100, 100)});

    auto out = step(h, *node, seen, truth_people, k);
    std::vector<bool> used;
    auto m = match(truth_people, out, used);
    gt += int(truth_people.size());
    fn += int(truth_people.size() - m.size());
    fp += int(std::count(used.begin(), used.end(), false));
    for (auto [t, id] : m) {
      const int person = truth_ids[size_t(t)];
      if (last.count(person) && last[person] != id) ++idsw;
      last[person] = id;
    }
  }
  CHECK(gt == 75);
  CHECK(fn == 6);
  CHECK(fp == 4);
  CHECK(idsw == 0);
  const double mota = 1.0 - double(fn + fp + idsw) / gt;
  CHECK(mota == doctest::Approx(65.0 / 75.0));
  // Three people, three ids.
  CHECK(last.size() == 3);
  CHECK(last[1] != last[2]);
  CHECK(last[2] != last[3]);
}

TEST_CASE("people: reset forgets every track and restarts the ids") {
  Harness h;
  auto node = h.make(kId, {{"confirm_hits", "1"}});
  const Person p{3.0f, 0.0f, cv::Scalar(0, 0, 200)};
  auto out = step(h, *node, {p}, {p}, 0);
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == 1);
  const Person q{3.0f, 1.5f, cv::Scalar(0, 200, 0)};
  out = step(h, *node, {p, q}, {p, q}, 1);
  CHECK(out.size() == 2);
  node->reset();
  out = step(h, *node, {q}, {q}, 2);
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == 1);
}

TEST_CASE("people: bad params and inputs are refused with a message") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"birth_attribute", std::string(40, 'a')}}),
                 "param 'birth_attribute'"));
  auto node = h.make(kId);
  auto packet = detections(h, {{3.0f, 0.0f, cv::Scalar(0)}});
  packet.objects()->item_size = 8;
  try {
    h.run(*node, {packet, PacketRef()});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "input 'detections': malformed objects packet"));
  }
  // Still usable afterwards; detections without a position are ignored.
  auto no_position = detections(h, {{3.0f, 0.0f, cv::Scalar(0)}});
  no_position.objects()->items[0].flags = SACCADE_OBJECT_HAS_BOX;
  auto out = h.run(*node, {no_position, PacketRef()});
  CHECK(out[0].objects()->count == 0);
}
