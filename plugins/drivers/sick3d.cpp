// saccade.drivers.sick3d — a SICK 2D laser scanner on a tilting (nodding) mount: 181/361/721
// points per slice over 180°, 210/420 slices over 120°, range and reflectance in one pass; one
// packet per full scan, rendered from a scene (`sim`) or read from organized PCD files (`file`).
//
// Ports (outputs, one packet each per scan, timestamp = the scan's start):
//   range        GRAY32F slices × points, metres; 0 = no reading. Row r has tilt
//                60° − r·120°/(slices−1) (row 0 looks up), column c azimuth 90° − c·180°/(points−1)
//                (column 0 is the scanner's left)
//   reflectance  GRAY32F, [0, 1]; 0 = no reading
//   points       organized cloud (width = points, height = slices) in the scanner's frame at the
//                scan start (x forward, y left, z up), intensity = reflectance, ring = slice;
//                NaN x, y, z where there is no reading
//   truth        text: truth of the scan (boxes in range-image pixels: column, row)
//   truth_objects  objects, as saccade.drivers.xtion (position in the scanner frame)
// Params:
//   backend      sim|file|device (default sim)
//   scene, seed, mount ("sick3d"), noise, loop, start, end: the sim backend's; scan k starts at
//                scene time start + k·scan_time
//   points       enum 181|361|721 (default 181);  slices  enum 210|420 (default 210)
//   scan_time    s per full scan (default 1.2; the real device takes 1.2 to 15 s)
//   max_range    m (default 30): no reading beyond
//   pcd          file: a .pcd file, a folder of them or a glob, in name order: organized clouds
//                (width × height = points × slices) with fields x y z intensity, as
//                saccade.io.pcd_writer writes them (DATA ascii or binary)
//   truth        file: JSON lines of the truth port (jsonl_writer)
// File backend: range = |(x, y, z)| (the beam starts at the scanner's origin), reflectance =
// intensity; timestamps are the recorded truth timestamps if given, else k·scan_time.
// The PCD reader is written here rather than taken from PCL to keep PCL's headers and VTK out
// of this library; it reads DATA ascii and binary (not binary_compressed).
//
//   laser:
//     plugin: saccade.drivers.sick3d
//     params: { scene: ../scenes/office_corridor.yaml, points: 361, slices: 210, scan_time: 2.0 }
#include "driver_support.hpp"

#include <cstring>
#include <sstream>

namespace saccade::drivers {
namespace {

constexpr const char* kSick3d = "saccade.drivers.sick3d";

// An organized point cloud read from a PCD file: x, y, z and intensity per point.
struct PcdCloud {
  int width = 0, height = 0;
  std::vector<float> xyzi;  // 4 floats per point
};

PcdCloud read_pcd(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  auto fail = [&](const std::string& what) {
    return Error(SACCADE_ERROR_IO, std::string(kSick3d) + ": '" + path + "': " + what);
  };
  if (!in) throw fail("cannot open it");
  std::vector<std::string> fields;
  std::vector<int> sizes, counts;
  std::vector<char> types;
  PcdCloud cloud;
  std::string data, line;
  long points = -1;
  while (data.empty() && std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string key;
    s >> key;
    if (key == "FIELDS") {
      for (std::string f; s >> f;) fields.push_back(f);
    } else if (key == "SIZE") {
      for (int v; s >> v;) sizes.push_back(v);
    } else if (key == "TYPE") {
      for (char v; s >> v;) types.push_back(v);
    } else if (key == "COUNT") {
      for (int v; s >> v;) counts.push_back(v);
    } else if (key == "WIDTH") {
      s >> cloud.width;
    } else if (key == "HEIGHT") {
      s >> cloud.height;
    } else if (key == "POINTS") {
      s >> points;
    } else if (key == "DATA") {
      s >> data;
    }
  }
  if (data.empty()) throw fail("cannot read it as a PCD file (no DATA line in the header)");
  if (counts.empty()) counts.assign(fields.size(), 1);
  if (sizes.size() != fields.size() || types.size() != fields.size() || counts.size() != fields.size())
    throw fail("cannot read it as a PCD file (FIELDS, SIZE, TYPE and COUNT differ in length)");
  if (cloud.width <= 0 || cloud.height <= 0 || points != long(cloud.width) * cloud.height)
    throw fail("cannot read it as a PCD file (WIDTH × HEIGHT must equal POINTS)");
  int index[4] = {-1, -1, -1, -1};
  const char* wanted[4] = {"x", "y", "z", "intensity"};
  std::vector<int> offsets;
  int stride = 0, columns = 0;
  std::vector<int> first_column;
  for (size_t k = 0; k < fields.size(); ++k) {
    for (int w = 0; w < 4; ++w)
      if (fields[k] == wanted[w]) index[w] = int(k);
    offsets.push_back(stride);
    first_column.push_back(columns);
    stride += sizes[k] * counts[k];
    columns += counts[k];
  }
  for (int w = 0; w < 4; ++w) {
    if (index[w] < 0)
      throw fail(std::string("the cloud has no field '") + wanted[w] +
                 "' (expected x y z intensity, as saccade.io.pcd_writer writes a scan)");
    if (types[size_t(index[w])] != 'F' || sizes[size_t(index[w])] != 4)
      throw fail(std::string("field '") + wanted[w] + "' is not float32 (TYPE F, SIZE 4)");
  }
  cloud.xyzi.resize(size_t(points) * 4);
  if (data == "ascii") {
    std::vector<double> row(static_cast<size_t>(columns));
    for (long p = 0; p < points; ++p) {
      for (int c = 0; c < columns; ++c) {
        std::string token;
        if (!(in >> token)) throw fail("ascii data ends at point " + std::to_string(p));
        row[size_t(c)] = (token == "nan" || token == "NaN") ? NAN : std::strtod(token.c_str(), nullptr);
      }
      for (int w = 0; w < 4; ++w)
        cloud.xyzi[size_t(p) * 4 + size_t(w)] = float(row[size_t(first_column[size_t(index[w])])]);
    }
  } else if (data == "binary") {
    std::vector<char> buffer(size_t(points) * size_t(stride));
    if (!in.read(buffer.data(), std::streamsize(buffer.size())))
      throw fail("binary data is shorter than " + std::to_string(points) + " points");
    for (long p = 0; p < points; ++p)
      for (int w = 0; w < 4; ++w)
        std::memcpy(&cloud.xyzi[size_t(p) * 4 + size_t(w)],
                    buffer.data() + size_t(p) * size_t(stride) + size_t(offsets[size_t(index[w])]), 4);
  } else {
    throw fail("DATA " + data + " is not read here (write the scans with encoding ascii or binary)");
  }
  return cloud;
}

class Sick3d : public Node {
 public:
  static Description describe() {
    Description d("saccade.drivers.sick3d");
    d.name("SICK laser scanner on a tilting mount")
        .version("1.0.0")
        .summary("3D laser scans (range, reflectance, organized points): simulated or from PCD")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"driver", "laser", "points", "sim"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::image("range", {SACCADE_PIXEL_GRAY32F})
                    .doc("Range in metres, slices x points; 0 = no reading."))
        .output(Port::image("reflectance", {SACCADE_PIXEL_GRAY32F})
                    .doc("Reflectance in [0, 1]; 0 = no reading."))
        .output(Port::of("points", SACCADE_TYPE_POINTS)
                    .doc("Organized cloud, intensity = reflectance, ring = slice."))
        .output(Port::of("truth", SACCADE_TYPE_TEXT).doc("Truth of the scan as JSON."))
        .output(Port::of("truth_objects", SACCADE_TYPE_OBJECTS)
                    .doc("Truth as objects, boxes in range-image pixels."))
        .param(backend_param());
    add_sim_params(d, 0.0, "sick3d");
    d.param(Param::Enum("points", {"181", "361", "721"}, "181").doc("Readings per slice over 180°."))
        .param(Param::Enum("slices", {"210", "420"}, "210").doc("Slices over 120° of tilt."))
        .param(Param::Float("scan_time", 1.2).range(0.05, 60).unit("s")
                   .doc("Duration of one full scan (also the packet period)."))
        .param(Param::Float("max_range", 30.0).range(0.5, 200).unit("m")
                   .doc("No reading beyond this range."))
        .param(Param::Path("pcd").doc("file: organized PCD scans (a file, a folder or a glob)."))
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."));
    return d;
  }

  explicit Sick3d(const Params& p)
      : backend_(read_backend(p, kSick3d)),
        mount_(p.get_string("mount")),
        loop_(p.get_bool("loop")) {
    scanner_.points = std::stoi(p.get_enum_label("points"));
    scanner_.slices = std::stoi(p.get_enum_label("slices"));
    scanner_.scan_time = p.get_float("scan_time");
    scanner_.max_range = p.get_float("max_range");
    scanner_.noise = p.get_bool("noise");
    if (backend_ == Backend::sim) {
      scene_ = load_scene_for(p, kSick3d);
      clock_ = FrameClock(1.0 / scanner_.scan_time, p.get_float("start"), p.get_float("end"),
                          scene_.duration, loop_, kSick3d);
      try {
        (void)sim::mount_pose(scene_, mount_, 0.0);
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string(kSick3d) + ": " + e.what());
      }
    } else {
      const std::string pcd = p.get_path("pcd");
      if (pcd.empty())
        throw std::invalid_argument(std::string(kSick3d) +
                                    ": backend 'file' needs param 'pcd' (organized PCD scans)");
      files_ = io::list_files(pcd, {".pcd"}, std::string(kSick3d) + ": pcd");
      if (!p.get_path("truth").empty())
        truth_ = read_records(p.get_path("truth"), "text", std::string(kSick3d) + ": truth");
    }
  }

  void reset() {
    clock_.rewind();
    frame_ = passes_ = 0;
  }

  saccade_status_t process(Context& ctx) {
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

 private:
  // Writes range, reflectance and points from a slices × points grid of (x, y, z, intensity).
  void write_scan(Context& ctx, const cv::Mat& range, const cv::Mat& reflectance,
                  const cv::Mat& xyz, int64_t ts) {
    write_image(ctx, "range", range, SACCADE_PIXEL_GRAY32F, ts, mount_);
    write_image(ctx, "reflectance", reflectance, SACCADE_PIXEL_GRAY32F, ts, mount_);
    auto pts = ctx.alloc_points("points", uint32_t(range.cols), uint32_t(range.rows),
                                SACCADE_POINT_INTENSITY | SACCADE_POINT_RING);
    pts.packet->timestamp_ns = ts;
    set_frame_id(pts.packet, mount_);
    for (int r = 0; r < range.rows; ++r)
      for (int c = 0; c < range.cols; ++c) {
        uint8_t* point = pts->data + (size_t(r) * range.cols + c) * pts->point_stride;
        const cv::Vec3f v = xyz.at<cv::Vec3f>(r, c);
        std::memcpy(point, &v[0], 12);
        const float i = reflectance.at<float>(r, c);
        std::memcpy(point + pts->offset_intensity, &i, 4);
        const uint16_t ring = uint16_t(r);
        std::memcpy(point + pts->offset_ring, &ring, 2);
      }
  }

  saccade_status_t process_sim(Context& ctx) {
    const auto tick = clock_.next();
    if (!tick) return SACCADE_END_OF_STREAM;
    sim::scan_laser(scene_, mount_, tick->t, scanner_,
                    sim::stream_seed(scene_.seed, "sick3d.scan", tick->scene_index), scan_);
    const int64_t ts = tick->timestamp_ns;
    write_scan(ctx, scan_.range, scan_.reflectance, scan_.points, ts);
    const json doc = sim::to_json(sim::laser_truth(scene_, mount_, tick->t, scanner_, scan_));
    write_text(ctx, "truth", doc.dump(), ts, mount_);
    write_truth_objects(ctx, "truth_objects", doc, ts, mount_);
    return SACCADE_OK;
  }

  saccade_status_t process_file(Context& ctx) {
    if (frame_ >= files_.size() || (!truth_.empty() && frame_ >= truth_.size())) {
      if (!loop_ || frame_ == 0) return SACCADE_END_OF_STREAM;
      passes_ += frame_;
      frame_ = 0;
    }
    const uint64_t i = frame_++;
    const std::string file = files_[i].string();
    const PcdCloud cloud = read_pcd(file);
    if (cloud.width != scanner_.points || cloud.height != scanner_.slices)
      warn(std::string(kSick3d) + ": '" + file + "' is " + std::to_string(cloud.width) + " x " +
           std::to_string(cloud.height) + " (params points x slices say " +
           std::to_string(scanner_.points) + " x " + std::to_string(scanner_.slices) +
           "): the file's size is used");
    range_.create(cloud.height, cloud.width, CV_32F);
    reflectance_.create(cloud.height, cloud.width, CV_32F);
    xyz_.create(cloud.height, cloud.width, CV_32FC3);
    for (int r = 0; r < cloud.height; ++r)
      for (int c = 0; c < cloud.width; ++c) {
        const float* p = &cloud.xyzi[(size_t(r) * cloud.width + c) * 4];
        const bool valid = std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
        xyz_.at<cv::Vec3f>(r, c) = valid ? cv::Vec3f(p[0], p[1], p[2]) : cv::Vec3f(NAN, NAN, NAN);
        range_.at<float>(r, c) =
            valid ? std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) : 0.0f;
        reflectance_.at<float>(r, c) = valid && std::isfinite(p[3]) ? p[3] : 0.0f;
      }
    int64_t ts = 0;
    const uint64_t k = passes_ + i;
    if (truth_.empty()) {
      ts = int64_t(std::llround(double(k) * scanner_.scan_time * 1e9));
    } else {
      const uint64_t n = truth_.size();
      const int64_t span = truth_.back().timestamp_ns - truth_.front().timestamp_ns;
      const int64_t step = n > 1 ? span / int64_t(n - 1) : int64_t(scanner_.scan_time * 1e9);
      ts = truth_[k % n].timestamp_ns + int64_t(k / n) * (span + step);
    }
    write_scan(ctx, range_, reflectance_, xyz_, ts);
    if (!truth_.empty()) {
      const std::string& text = truth_[i].text;
      write_text(ctx, "truth", text, ts, mount_);
      write_truth_objects(ctx, "truth_objects",
                          parse_truth(text, std::string(kSick3d) + ": truth record " +
                                                std::to_string(i + 1)),
                          ts, mount_);
    }
    return SACCADE_OK;
  }

  Backend backend_;
  std::string mount_;
  bool loop_;
  sim::LaserScanner scanner_;

  sim::Scene scene_;
  FrameClock clock_;
  sim::LaserScan scan_;

  std::vector<fs::path> files_;
  std::vector<Record> truth_;
  cv::Mat range_, reflectance_, xyz_;
  uint64_t frame_ = 0, passes_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(sick3d_node, Sick3d)

}  // namespace saccade::drivers
