// saccade.io.pcd_writer — writes each point cloud it receives to its own PCD file (PCL's
// writer), named by a pattern with the cloud's number.
//
// Ports: in `points`.
// Params:
//   path      path, required: file name pattern, e.g. "scans/cloud_{index:06}.pcd", with the
//             placeholders of saccade.io.image_writer ({index}, {seq}, {timestamp_ns}, an
//             optional width, or %06d); a pattern without one is refused; folders are created
//   encoding  enum binary|ascii|binary_compressed (default binary): the PCD DATA kind
// The file has float32 fields x y z, then `intensity` (float32) when the cloud has intensity,
// then `rgba` (PCL's packed uint32, alpha in the top byte) when it has colors; the ring field is
// not written. Width and height are the cloud's (organized clouds stay organized).
//
//   save_scans:
//     plugin: saccade.io.pcd_writer
//     inputs: { points: lidar.points }
//     params: { path: "out/scan_{seq:06}.pcd", encoding: binary_compressed }
#include "io_support.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>

namespace saccade::io {
namespace {

class PcdWriter : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.pcd_writer")
        .name("PCD file writer")
        .version("1.0.0")
        .summary("Writes each point cloud to a numbered PCD file (PCL)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"io", "sink", "points"})
        .input(Port::of("points", SACCADE_TYPE_POINTS).doc("Clouds to write."))
        .param(Param::Path("path").required().doc(
            "File name pattern with {index}, {seq} or {timestamp_ns} (optionally {seq:06}), "
            "or %06d; e.g. scans/cloud_{index:06}.pcd."))
        .param(Param::Enum("encoding", {"binary", "ascii", "binary_compressed"}, "binary")
                   .doc("PCD data encoding."));
  }

  explicit PcdWriter(const Params& p)
      : pattern_(p.get_path("path"), "pcd_writer"), encoding_(p.get_enum_label("encoding")) {
    if (lower_extension(fs::path(pattern_.pattern())) != ".pcd")
      throw std::invalid_argument("pcd_writer: '" + pattern_.pattern() +
                                  "': the file name must end in .pcd");
  }

  void reset() { index_ = 0; }

  void process(Context& ctx) {
    const Packet packet = ctx.input("points").latest();
    const saccade_points_t& in = packet.points();
    if (in.count != size_t(in.width) * in.height || (in.count > 0 && !in.data) ||
        in.point_stride < 12)
      throw Error(SACCADE_ERROR_BAD_INPUT, "pcd_writer: input 'points': inconsistent cloud "
                                           "(count " + std::to_string(in.count) + ", " +
                                               std::to_string(in.width) + "x" +
                                               std::to_string(in.height) + ", stride " +
                                               std::to_string(in.point_stride) + ")");
    const bool intensity = in.fields & SACCADE_POINT_INTENSITY;
    const bool rgb = in.fields & SACCADE_POINT_RGB;
    cloud_.fields.clear();
    uint32_t offset = 0;
    const auto add = [&](const char* name, uint8_t type) {
      pcl::PCLPointField f;
      f.name = name;
      f.offset = offset;
      f.datatype = type;
      f.count = 1;
      cloud_.fields.push_back(f);
      offset += 4;
    };
    add("x", pcl::PCLPointField::FLOAT32);
    add("y", pcl::PCLPointField::FLOAT32);
    add("z", pcl::PCLPointField::FLOAT32);
    if (intensity) add("intensity", pcl::PCLPointField::FLOAT32);
    if (rgb) add("rgba", pcl::PCLPointField::UINT32);
    cloud_.width = in.width;
    cloud_.height = in.height;
    cloud_.point_step = offset;
    cloud_.row_step = offset * in.width;
    cloud_.is_bigendian = false;
    cloud_.is_dense = true;
    cloud_.data.resize(size_t(in.count) * offset);
    for (uint32_t k = 0; k < in.count; ++k) {
      const uint8_t* src = in.data + size_t(k) * in.point_stride;
      uint8_t* dst = cloud_.data.data() + size_t(k) * offset;
      std::memcpy(dst, src, 12);
      float xyz[3];
      std::memcpy(xyz, src, sizeof xyz);
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
        cloud_.is_dense = false;
      uint32_t at = 12;
      if (intensity) {
        std::memcpy(dst + at, src + in.offset_intensity, 4);
        at += 4;
      }
      if (rgb) {
        const uint8_t* c = src + in.offset_rgb;  // r, g, b, a
        const uint32_t packed = uint32_t(c[3]) << 24 | uint32_t(c[0]) << 16 |
                                uint32_t(c[1]) << 8 | uint32_t(c[2]);
        std::memcpy(dst + at, &packed, 4);
      }
    }
    pattern_.format(index_, packet.seq(), packet.timestamp_ns(), file_);
    create_parent_directories(fs::path(file_), "pcd_writer");
    pcl::PCDWriter writer;
    int status = -1;
    std::string why;
    try {
      if (encoding_ == "ascii") status = writer.writeASCII(file_, cloud_);
      else if (encoding_ == "binary_compressed")
        status = writer.writeBinaryCompressed(file_, cloud_);
      else status = writer.writeBinary(file_, cloud_);
    } catch (const std::exception& e) {
      why = std::string(": ") + e.what();
    }
    if (status != 0)
      throw Error(SACCADE_ERROR_IO, "pcd_writer: cannot write '" + file_ + "'" + why);
    ++index_;
  }

 private:
  FilePattern pattern_;
  std::string encoding_;
  pcl::PCLPointCloud2 cloud_;
  std::string file_;
  uint64_t index_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(pcd_writer_node, PcdWriter)

}  // namespace saccade::io
