// saccade.io.pcd_source — reads point clouds from PCD files (PCL's reader: ascii, binary and
// binary_compressed), one file per packet, organized or not.
//
// Ports: out `points` (x, y, z; plus intensity and rgb when the file has them).
// Params:
//   path        path, required: a .pcd file, a folder of .pcd files, or a glob in the file
//               name ("scans/cloud_*.pcd")
//   fps         float > 0 (default 10): rate of the timestamps for timestamps = fps
//   timestamps  enum fps|name_ns|name_us|name_ms (default fps): as saccade.io.image_sequence_
//               source — fps: file k at round(k · 1e9 / fps) ns, files in name order; name_*:
//               the last run of digits in the file name, files in timestamp order
//   frame_id    string (default "lidar")
//   loop        bool (default false): start again at the first file after the last one
// Fields: x, y, z (float32 or float64 in the file) are required; `intensity` (any numeric type)
// sets SACCADE_POINT_INTENSITY; `rgb` or `rgba` (PCL's packed float/uint32) sets
// SACCADE_POINT_RGB (alpha 255 for `rgb`). Other fields are ignored. An organized cloud
// (HEIGHT > 1) keeps its width and height; its invalid points keep their NaN coordinates. The
// file list, and so the frame count, is known at create. After the last file (loop = false)
// process returns SACCADE_END_OF_STREAM.
//
//   lidar:
//     plugin: saccade.io.pcd_source
//     params: { path: "scans/*.pcd", timestamps: name_us }
#include "io_support.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <cmath>
#include <cstring>

namespace saccade::io {
namespace {

// Reads field `index` of one point as a double, whatever its PCL datatype.
double read_number(const uint8_t* point, const pcl::PCLPointField& f) {
  const uint8_t* p = point + f.offset;
  auto get = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  switch (f.datatype) {
    case pcl::PCLPointField::INT8: return get(int8_t{});
    case pcl::PCLPointField::UINT8: return get(uint8_t{});
    case pcl::PCLPointField::INT16: return get(int16_t{});
    case pcl::PCLPointField::UINT16: return get(uint16_t{});
    case pcl::PCLPointField::INT32: return get(int32_t{});
    case pcl::PCLPointField::UINT32: return get(uint32_t{});
    case pcl::PCLPointField::FLOAT64: return get(double{});
    default: return get(float{});
  }
}

class PcdSource : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.pcd_source")
        .name("PCD file source")
        .version("1.0.0")
        .summary("Point clouds from PCD files (PCL), one file per packet")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"io", "source", "points"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::of("points", SACCADE_TYPE_POINTS)
                    .doc("x, y, z, with intensity and rgb when the file has them."))
        .param(Param::Path("path").required().doc(
            "A .pcd file, a folder of them, or a glob in the file name (scans/*.pcd)."))
        .param(Param::Float("fps", 10.0)
                   .min(1e-6)
                   .unit("Hz")
                   .doc("Rate of the timestamps when timestamps = fps."))
        .param(Param::Enum("timestamps", {"fps", "name_ns", "name_us", "name_ms"}, "fps")
                   .doc("fps: a constant rate; name_*: the last number in each file name, in "
                        "ns, us or ms."))
        .param(Param::String("frame_id", "lidar").doc("Frame id of every packet."))
        .param(Param::Bool("loop", false).doc("Start again at the first file after the last."));
  }

  explicit PcdSource(const Params& p)
      : frame_id_(p.get_string("frame_id")),
        files_(p.get_path("path"), {".pcd"}, p.get_enum_label("timestamps"), p.get_float("fps"),
               p.get_bool("loop"), "pcd_source") {}

  void start() { info("pcd_source: " + std::to_string(files_.size()) + " clouds"); }
  void reset() { files_.rewind(); }

  saccade_status_t process(Context& ctx) {
    const auto frame = files_.next();
    if (!frame) return SACCADE_END_OF_STREAM;
    const std::string file = frame->file->string();
    pcl::PCDReader reader;
    // PCL 1.13 crashes reading the body of a file whose header has no fields: check it first.
    Eigen::Vector4f origin;
    Eigen::Quaternionf orientation;
    int version = 0, data_type = 0;
    unsigned int data_index = 0;
    if (reader.readHeader(file, cloud_, origin, orientation, version, data_type, data_index) < 0 ||
        cloud_.fields.empty())
      throw Error(SACCADE_ERROR_IO, "pcd_source: '" + file + "': cannot read it as a PCD file "
                                    "(no valid header)");
    if (reader.read(file, cloud_) < 0)
      throw Error(SACCADE_ERROR_IO, "pcd_source: '" + file + "': cannot read it as a PCD file");
    const auto field = [this](const char* name) -> const pcl::PCLPointField* {
      for (const auto& f : cloud_.fields)
        if (f.name == name) return &f;
      return nullptr;
    };
    const pcl::PCLPointField *fx = field("x"), *fy = field("y"), *fz = field("z");
    if (!fx || !fy || !fz)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "pcd_source: '" + file + "': the cloud has no x, y and z fields");
    const pcl::PCLPointField* fi = field("intensity");
    const pcl::PCLPointField* frgb = field("rgba");
    const bool has_alpha = frgb != nullptr;
    if (!frgb) frgb = field("rgb");
    const uint32_t width = cloud_.width, height = std::max<uint32_t>(cloud_.height, 1);
    if (size_t(width) * height * cloud_.point_step > cloud_.data.size())
      throw Error(SACCADE_ERROR_BAD_INPUT, "pcd_source: '" + file + "': truncated point data");
    const uint32_t fields = (fi ? uint32_t(SACCADE_POINT_INTENSITY) : 0u) |
                            (frgb ? uint32_t(SACCADE_POINT_RGB) : 0u);
    auto out = ctx.alloc_points("points", width, height, fields);
    for (uint32_t r = 0; r < height; ++r)
      for (uint32_t c = 0; c < width; ++c) {
        const size_t k = size_t(r) * width + c;
        const uint8_t* src = cloud_.data.data() + size_t(r) * cloud_.row_step +
                             size_t(c) * cloud_.point_step;
        uint8_t* dst = out->data + k * out->point_stride;
        const float xyz[3] = {float(read_number(src, *fx)), float(read_number(src, *fy)),
                              float(read_number(src, *fz))};
        std::memcpy(dst, xyz, sizeof xyz);
        if (fi) {
          const float v = float(read_number(src, *fi));
          std::memcpy(dst + out->offset_intensity, &v, sizeof v);
        }
        if (frgb) {
          uint32_t packed;
          std::memcpy(&packed, src + frgb->offset, sizeof packed);
          const uint8_t rgba[4] = {uint8_t(packed >> 16), uint8_t(packed >> 8), uint8_t(packed),
                                   has_alpha ? uint8_t(packed >> 24) : uint8_t(255)};
          std::memcpy(dst + out->offset_rgb, rgba, sizeof rgba);
        }
      }
    out.packet->timestamp_ns = frame->timestamp_ns;
    set_frame_id(out.packet, frame_id_);
    return SACCADE_OK;
  }

 private:
  std::string frame_id_;
  FileSequence files_;
  pcl::PCLPointCloud2 cloud_;
};

}  // namespace

SACCADE_NODE_CLASS(pcd_source_node, PcdSource)

}  // namespace saccade::io
