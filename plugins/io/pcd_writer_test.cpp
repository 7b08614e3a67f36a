// Tests of saccade.io.pcd_writer through the plugin ABI: the files it writes are read back with
// PCL's own reader and compared point for point; bad patterns give messages naming them.
#include <saccade/test/harness.hpp>

#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <cmath>
#include <cstring>

using namespace saccade::test;

namespace {
const char* kPcdWriterId = "saccade.io.pcd_writer";

PacketRef make_cloud(Harness& h, uint32_t width, uint32_t height, uint32_t fields) {
  PacketRef p = h.packets->points(h.next_pool++, width, height, fields);
  saccade_points_t& c = *p.points();
  for (uint32_t k = 0; k < c.count; ++k) {
    uint8_t* pt = c.data + size_t(k) * c.point_stride;
    const float xyz[3] = {0.25f * k, -0.5f * k, 1.0f + k};
    std::memcpy(pt, xyz, sizeof xyz);
    if (fields & SACCADE_POINT_INTENSITY) {
      const float v = 100.0f + k;
      std::memcpy(pt + c.offset_intensity, &v, sizeof v);
    }
    if (fields & SACCADE_POINT_RGB) {
      const uint8_t rgba[4] = {uint8_t(k), uint8_t(2 * k), uint8_t(3 * k), 255};
      std::memcpy(pt + c.offset_rgb, rgba, sizeof rgba);
    }
  }
  return p;
}
}  // namespace

TEST_CASE("pcd_writer: XYZI clouds in each encoding read back with PCL") {
  const fs::path dir = scratch_dir("pcd_write");
  for (const std::string encoding : {"ascii", "binary", "binary_compressed"}) {
    Harness h;
    auto node = h.make(kPcdWriterId, {{"path", (dir / encoding / "c_{index:03}.pcd").string()},
                             {"encoding", encoding}});
    node->process({{make_cloud(h, 12, 1, SACCADE_POINT_INTENSITY)}}, 0);
    pcl::PointCloud<pcl::PointXYZI> back;
    REQUIRE(pcl::io::loadPCDFile((dir / encoding / "c_000.pcd").string(), back) == 0);
    REQUIRE(back.size() == 12);
    for (uint32_t k = 0; k < 12; ++k) {
      CHECK(back[k].x == 0.25f * k);
      CHECK(back[k].y == -0.5f * k);
      CHECK(back[k].z == 1.0f + k);
      CHECK(back[k].intensity == 100.0f + k);
    }
  }
}

TEST_CASE("pcd_writer: an organized colored cloud stays organized, colors intact") {
  const fs::path dir = scratch_dir("pcd_write_rgb");
  Harness h;
  auto node = h.make(kPcdWriterId, {{"path", (dir / "rgb_%02d.pcd").string()}});
  node->process({{make_cloud(h, 3, 2, SACCADE_POINT_RGB)}}, 0);
  pcl::PointCloud<pcl::PointXYZRGBA> back;
  REQUIRE(pcl::io::loadPCDFile((dir / "rgb_00.pcd").string(), back) == 0);
  CHECK(back.width == 3);
  CHECK(back.height == 2);
  for (uint32_t k = 0; k < 6; ++k) {
    CHECK(back[k].z == 1.0f + k);
    CHECK(back[k].r == k);
    CHECK(back[k].g == 2 * k);
    CHECK(back[k].b == 3 * k);
    CHECK(back[k].a == 255);
  }
}

TEST_CASE("pcd_writer: a pattern without a number or with another extension is refused") {
  const fs::path dir = scratch_dir("pcd_write_bad");
  Harness h;
  const std::string fixed = (dir / "cloud.pcd").string();
  CHECK(contains(h.create_error(kPcdWriterId, {{"path", fixed}}),
                 "path pattern '" + fixed + "' has no number placeholder"));
  CHECK(contains(h.create_error(kPcdWriterId, {{"path", (dir / "c_{index}.ply").string()}}),
                 "the file name must end in .pcd"));
  write_text(dir / "plain", "a file");
  auto node = h.make(kPcdWriterId, {{"path", (dir / "plain/c_{index}.pcd").string()}});
  try {
    node->process({{make_cloud(h, 2, 1, 0)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), "cannot create directory '" + (dir / "plain").string() + "'"));
  }
}
