// Tests of saccade.io.pcd_source through the plugin ABI: clouds saved with PCL's own writer
// (ascii and binary, organized and not, with intensity or color) come back point for point.
#include <saccade/test/harness.hpp>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>

using namespace saccade::test;

namespace {
const char* kPcdSourceId = "saccade.io.pcd_source";

float field(const saccade_points_t& p, uint32_t k, uint32_t offset) {
  float v;
  std::memcpy(&v, p.data + size_t(k) * p.point_stride + offset, sizeof v);
  return v;
}
}  // namespace

TEST_CASE("pcd_source: unorganized XYZI clouds in ascii and binary, in order, at a rate") {
  const fs::path dir = scratch_dir("pcd_read");
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (int k = 0; k < 10; ++k) {
    pcl::PointXYZI p;
    p.x = 0.5f * k;
    p.y = -1.25f * k;
    p.z = 3.0f + k;
    p.intensity = 10.0f * k + 0.5f;
    cloud.push_back(p);
  }
  REQUIRE(pcl::io::savePCDFileASCII((dir / "a_0.pcd").string(), cloud) == 0);
  REQUIRE(pcl::io::savePCDFileBinary((dir / "a_1.pcd").string(), cloud) == 0);
  Harness h;
  auto node = h.make(kPcdSourceId, {{"path", dir.string()}, {"fps", "5"}, {"frame_id", "velo"}});
  auto clouds = h.drain(*node);
  REQUIRE(clouds.size() == 2);
  for (size_t c = 0; c < 2; ++c) {
    const saccade_points_t* p = clouds[c].points();
    REQUIRE(p);
    CHECK(p->count == 10);
    CHECK(p->height == 1);
    CHECK(p->fields == SACCADE_POINT_INTENSITY);
    CHECK(clouds[c]->timestamp_ns == int64_t(c) * 200000000);
    CHECK(std::string(clouds[c]->frame_id) == "velo");
    for (uint32_t k = 0; k < 10; ++k) {
      CHECK(field(*p, k, 0) == cloud[k].x);
      CHECK(field(*p, k, 4) == cloud[k].y);
      CHECK(field(*p, k, 8) == cloud[k].z);
      CHECK(field(*p, k, p->offset_intensity) == cloud[k].intensity);
    }
  }
}

TEST_CASE("pcd_source: an organized XYZRGB cloud keeps its shape, NaN points and colors") {
  const fs::path dir = scratch_dir("pcd_organized");
  pcl::PointCloud<pcl::PointXYZRGB> cloud(4, 3);
  for (uint32_t r = 0; r < 3; ++r)
    for (uint32_t c = 0; c < 4; ++c) {
      auto& p = cloud.at(c, r);
      p.x = float(c);
      p.y = float(r);
      p.z = (r == 1 && c == 2) ? std::nanf("") : 2.0f;
      p.r = uint8_t(10 * c);
      p.g = uint8_t(20 * r);
      p.b = 200;
    }
  cloud.is_dense = false;
  REQUIRE(pcl::io::savePCDFileBinary((dir / "scan_1700.pcd").string(), cloud) == 0);
  Harness h;
  auto node = h.make(kPcdSourceId, {{"path", (dir / "scan_*.pcd").string()}, {"timestamps", "name_us"}});
  auto clouds = h.drain(*node);
  REQUIRE(clouds.size() == 1);
  const saccade_points_t* p = clouds[0].points();
  CHECK(clouds[0]->timestamp_ns == 1700000);
  CHECK(p->width == 4);
  CHECK(p->height == 3);
  CHECK(p->fields == SACCADE_POINT_RGB);
  for (uint32_t r = 0; r < 3; ++r)
    for (uint32_t c = 0; c < 4; ++c) {
      const uint32_t k = r * 4 + c;
      CHECK(field(*p, k, 0) == float(c));
      if (r == 1 && c == 2) CHECK(std::isnan(field(*p, k, 8)));
      const uint8_t* rgba = p->data + size_t(k) * p->point_stride + p->offset_rgb;
      CHECK(rgba[0] == 10 * c);
      CHECK(rgba[1] == 20 * r);
      CHECK(rgba[2] == 200);
      CHECK(rgba[3] == 255);
    }
}

TEST_CASE("pcd_source: missing paths and broken files give messages naming them") {
  const fs::path dir = scratch_dir("pcd_bad");
  Harness h;
  const std::string missing = (dir / "none.pcd").string();
  CHECK(contains(h.create_error(kPcdSourceId, {{"path", missing}}),
                 "'" + missing + "': no such file or directory"));
  write_text(dir / "broken.pcd", "this is no point cloud\n");
  auto node = h.make(kPcdSourceId, {{"path", (dir / "broken.pcd").string()}});
  try {
    node->process({}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), (dir / "broken.pcd").string() + "': cannot read it as a PCD file"));
  }
}
