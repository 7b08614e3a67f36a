// The people detection front end of Aguirre et al. §2 on the simulator: configs/scenes/
// approach.yaml (four people approaching a Bumblebee 1.2 m up) through saccade.drivers.bumblebee
// (sim, 320x240, sensor noise on, its calibration file) → saccade.stereo.disparity (defaults) →
// saccade.stereo.reproject (the calibration's Q, the scene's mount at x = 0.1 m) →
// saccade.people.plan_view → saccade.people.candidates (defaults), against the truth people.
//
// A candidate matches a person when their floor positions are within 0.4 m: the candidate is the
// centroid of the visible front surface, about half a body depth (0.15 m) before the person's
// centre, and stereo depth at 5 m (f·B = 29.6 px·m at 320x240) moves by z²/(f·B) · 0.25 px =
// 0.21 m for a quarter-pixel disparity error; 0.15 + 0.21 < 0.4. Recall at least 0.85 of the
// people in full view (the rest: two people bridged into one object by disparities carried over
// the plain wall between them, or a far person broken up), precision at least 0.9. Heights: within 0.08 m of the
// scene's in the median (a pixel at 5 m is 2 cm; a point 0.6 m above the camera off by 0.25 px of
// disparity moves 2.5 cm) and within 0.3 m at worst: SGBM carries a head's disparity into the
// plain wall or ceiling above it (up to about 15 px at 4 m), which raises the highest point.
#include <saccade/test/harness.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <map>
#include <sstream>
#include <string>
#include <vector>

using namespace saccade::test;
using nlohmann::json;

TEST_CASE("pipeline: stereo plan-view candidates find the people of the approach scene") {
  Harness h(SACCADE_DRIVERS_PLUGIN);
  h.registry.add_library(SACCADE_STEREO_PLUGIN);
  h.registry.add_library(SACCADE_TEST_PLUGIN);
  const fs::path dir = scratch_dir("pipeline");
  const std::string calibration = (dir / "stereo.yml").string();
  // One frame every 2 s over the scene's 30 s.
  auto camera = h.make("saccade.drivers.bumblebee",
                       {{"scene", std::string(SACCADE_SOURCE_DIR) + "/configs/scenes/approach.yaml"},
                        {"resolution", "320x240"}, {"fps", "0.5"}, {"start", "1"},
                        {"calibration", calibration}});
  auto disparity = h.make("saccade.stereo.disparity");
  auto reproject = h.make("saccade.stereo.reproject",
                          {{"calibration", calibration}, {"height", "1.2"}, {"offset", "[0.1, 0]"}});
  auto plan = h.make("saccade.people.plan_view");
  auto candidates = h.make("saccade.people.candidates");
  // Every object with the tests switched off: printed when a person is missed.
  auto all_objects = h.make("saccade.people.candidates",
                            {{"area_range", "[0, 100]"}, {"min_occupancy", "0"},
                             {"height_range", "[0, 10]"}, {"head_width_range", "[0, 10]"}});
  const std::map<std::string, double> heights = {
      {"anna", 1.68}, {"ben", 1.85}, {"chen", 1.72}, {"dana", 1.60}};

  int frames = 0, visible = 0, found = 0, detections = 0, false_positives = 0;
  double worst_height = 0;
  std::vector<double> height_errors;
  for (;;) {
    auto r = camera->process({}, 0);
    if (r.status == SACCADE_END_OF_STREAM) break;
    REQUIRE(r.status == SACCADE_OK);
    ++frames;
    const auto d = h.run(*disparity, {r.outputs[0], r.outputs[1]});
    const auto points = h.run(*reproject, d[0]);
    const auto maps = h.run(*plan, {points[0], points[1]});
    const auto objects = h.run(*candidates, {maps[0], maps[1], maps[2], points[1]})[0];
    const auto unfiltered = h.run(*all_objects, {maps[0], maps[1], maps[2], points[1]})[0];
    const saccade_objects_t& o = *objects.objects();
    std::vector<const saccade_object_t*> items;
    for (uint32_t k = 0; k < o.count; ++k)
      items.push_back(reinterpret_cast<const saccade_object_t*>(
          reinterpret_cast<const uint8_t*>(o.items) + size_t(k) * o.item_size));
    detections += int(items.size());

    const json truth = json::parse(std::string(r.outputs[2].text()->data));
    std::vector<bool> matched(items.size(), false);
    for (const json& person : truth["people"]) {
      // The robot stands at (2, 5) facing +x: robot frame = world - (2, 5).
      const double x = person["position_world"][0].get<double>() - 2.0;
      const double y = person["position_world"][1].get<double>() - 5.0;
      // Counted: unoccluded, and the head in the part of the image the matcher searches
      // (right of the first 48 columns, its top below the upper border).
      const auto& head = person["head_camera"];
      const double hx = head[0].get<double>(), hy = head[1].get<double>(), hz = head[2].get<double>();
      const double u = 246.4 * hx / hz + 159.5, v_top = 246.4 * (hy - 0.12) / hz + 119.5;
      const bool counted = person["visibility"].get<double>() >= 0.8 && x < 7.5 && u >= 48 + 10 &&
                           u < 310 && v_top >= 0;
      for (size_t k = 0; k < items.size(); ++k)
        if (std::hypot(items[k]->position[0] - x, items[k]->position[1] - y) < 0.4) {
          matched[k] = true;
          if (counted) {
            const double dz = std::abs(items[k]->position[2] - heights.at(person["id"]));
            worst_height = std::max(worst_height, dz);
            height_errors.push_back(dz);
            CHECK_MESSAGE(dz < 0.3, "t = " << truth["t"] << " " << person["id"]);
          }
        }
      if (!counted) continue;
      ++visible;
      bool hit = false;
      for (const auto* item : items)
        hit = hit || std::hypot(item->position[0] - x, item->position[1] - y) < 0.4;
      found += hit;
      if (!hit) {
        std::ostringstream all;
        const saccade_objects_t& a = *unfiltered.objects();
        for (uint32_t k = 0; k < a.count; ++k) {
          const saccade_object_t& ob = a.items[k];
          if (std::hypot(ob.position[0] - x, ob.position[1] - y) > 1.0) continue;
          all << "\n  (" << ob.position[0] << ", " << ob.position[1] << ", " << ob.position[2]
              << ") occupancy " << attribute(ob, "occupancy") << " area " << attribute(ob, "area")
              << " head_width " << attribute(ob, "head_width");
        }
        MESSAGE("t = " << truth["t"] << ": " << person["id"] << " at " << x << ", " << y
                       << " missed; objects within 1 m:" << all.str());
      }
    }
    for (size_t k = 0; k < items.size(); ++k)
      if (!matched[k]) {
        ++false_positives;
        MESSAGE("t = " << truth["t"] << ": candidate at " << items[k]->position[0] << ", "
                       << items[k]->position[1] << " matches nobody");
      }
  }
  REQUIRE(frames == 14);
  REQUIRE(visible > 30);
  REQUIRE(!height_errors.empty());
  std::nth_element(height_errors.begin(), height_errors.begin() + height_errors.size() / 2,
                   height_errors.end());
  const double median_height = height_errors[height_errors.size() / 2];
  CHECK(median_height < 0.08);
  const double recall = double(found) / visible;
  const double precision = detections ? 1.0 - double(false_positives) / detections : 0.0;
  MESSAGE(frames << " frames: " << found << " of " << visible << " fully visible people found "
                 << "(recall " << recall << "), " << detections << " candidates, "
                 << false_positives << " matching nobody (precision " << precision
                 << "), height error median " << median_height << " m, worst " << worst_height << " m");
  CHECK(recall >= 0.85);
  CHECK(precision >= 0.9);
}

// Cost per call of each node on one frame of the approach scene at 320x240 (thread CPU time,
// OpenCV on one thread; printed for docs/nodes/people.md, never asserted). The repeated calls
// must give the outputs of the first ones (no state leaks from call to call).
TEST_CASE("pipeline: cost per call of each node at 320x240") {
  Harness h(SACCADE_DRIVERS_PLUGIN);
  h.registry.add_library(SACCADE_STEREO_PLUGIN);
  h.registry.add_library(SACCADE_TEST_PLUGIN);
  const fs::path dir = scratch_dir("cost");
  const std::string calibration = (dir / "stereo.yml").string();
  auto camera = h.make("saccade.drivers.bumblebee",
                       {{"scene", std::string(SACCADE_SOURCE_DIR) + "/configs/scenes/approach.yaml"},
                        {"resolution", "320x240"}, {"start", "4"}, {"calibration", calibration}});
  auto disparity = h.make("saccade.stereo.disparity");
  auto reproject = h.make("saccade.stereo.reproject",
                          {{"calibration", calibration}, {"offset", "[0.1, 0]"}});
  auto plan = h.make("saccade.people.plan_view");
  auto candidates = h.make("saccade.people.candidates");
  const auto frame = camera->process({}, 0).outputs;
  const auto d = h.run(*disparity, {frame[0], frame[1]});
  const auto points = h.run(*reproject, d[0]);
  const auto maps = h.run(*plan, {points[0], points[1]});
  const auto objects = h.run(*candidates, {maps[0], maps[1], maps[2], points[1]})[0];
  const double sgbm = cpu_us_per_call([&](int) { h.run(*disparity, {frame[0], frame[1]}); }, 10);
  const double rep = cpu_us_per_call([&](int) { h.run(*reproject, d[0]); });
  const double pv = cpu_us_per_call([&](int) { h.run(*plan, {points[0], points[1]}); });
  const double cand = cpu_us_per_call(
      [&](int) { h.run(*candidates, {maps[0], maps[1], maps[2], points[1]}); });
  MESSAGE("us per call: disparity (sgbm) " << sgbm << ", reproject " << rep << ", plan_view "
                                           << pv << ", candidates " << cand);
  CHECK(count_differences(mat_of(h.run(*disparity, {frame[0], frame[1]})[0]), mat_of(d[0])) == 0);
  const auto maps2 = h.run(*plan, {h.run(*reproject, d[0])[0], points[1]});
  CHECK(count_differences(mat_of(maps2[0]), mat_of(maps[0])) == 0);
  CHECK(count_differences(mat_of(maps2[1]), mat_of(maps[1])) == 0);
  const auto objects2 = h.run(*candidates, {maps[0], maps[1], maps[2], points[1]})[0];
  REQUIRE(objects2.objects()->count == objects.objects()->count);
  CHECK(objects.objects()->count >= 2);
  CHECK(std::memcmp(objects2.objects()->items, objects.objects()->items,
                    size_t(objects.objects()->count) * objects.objects()->item_size) == 0);
}
