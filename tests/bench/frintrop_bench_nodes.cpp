// saccade.bench.scan_replay — laser scans (range and reflectance, as saccade.drivers.sick3d
// outputs them) loaded from 32-bit float TIFFs at create and emitted from memory, one scan per
// tick, so that the System 3 (BILAS) benchmark times the attention nodes, not the simulator's
// ray casting or file reading. process only copies a scan into pool buffers, as a driver
// delivers one.
//
// Ports (outputs, one packet each per scan, timestamp k · 1e9 / rate, frame id "sick3d"):
//   range        GRAY32F, metres, 0 = no reading (the TIFF's values as they are)
//   reflectance  GRAY32F, [0, 1], 0 = no reading
// Params:
//   range        path, required: a 32-bit float single-channel TIFF, or a folder of them (name
//                order), as saccade.io.image_writer writes the scanner's range
//   reflectance  path, required: the same for the reflectance; as many scans as `range`, each
//                of its scan's size
//   rate         float Hz (default 1): scans per second, for the timestamps
//   frames       int ≥ 0 (default 0): ticks before the end; 0 = the number of scans; more loops
//
//   scanner:
//     plugin: saccade.bench.scan_replay
//     params: { range: scans/range, reflectance: scans/reflectance }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

class ScanReplay : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.scan_replay")
        .name("Laser scan replay from memory")
        .version("1.0.0")
        .summary("Range and reflectance scans loaded at create and replayed from memory")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"test", "benchmark", "laser"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(saccade::Port::image("range", {SACCADE_PIXEL_GRAY32F})
                    .doc("Recorded range in metres; 0 = no reading."))
        .output(saccade::Port::image("reflectance", {SACCADE_PIXEL_GRAY32F})
                    .doc("Recorded reflectance in [0, 1]; 0 = no reading."))
        .param(saccade::Param::Path("range").required().doc(
            "A 32-bit float TIFF of range (m) or a folder of them (name order)."))
        .param(saccade::Param::Path("reflectance").required().doc(
            "A 32-bit float TIFF of reflectance or a folder of them (name order)."))
        .param(saccade::Param::Float("rate", 1).range(1e-6, 1e6).unit("Hz").doc("scan rate"))
        .param(saccade::Param::Int("frames", 0)
                   .range(0, 1e12)
                   .doc("ticks before the end; 0 = the number of scans, more loops them"));
  }

  explicit ScanReplay(const saccade::Params& p)
      : range_(load(p.get_path("range"), "range")),
        reflectance_(load(p.get_path("reflectance"), "reflectance")),
        rate_(p.get_float("rate")),
        frames_(p.get_int("frames")) {
    if (range_.size() != reflectance_.size())
      throw saccade::Error(SACCADE_ERROR_IO,
                           "saccade.bench.scan_replay: " + std::to_string(range_.size()) +
                               " range scans but " + std::to_string(reflectance_.size()) +
                               " reflectance scans (expected one of each per scan)");
    for (size_t i = 0; i < range_.size(); ++i)
      if (range_[i].size() != reflectance_[i].size())
        throw saccade::Error(SACCADE_ERROR_IO, "saccade.bench.scan_replay: scan " +
                                                   std::to_string(i) +
                                                   ": range and reflectance differ in size");
    if (frames_ == 0) frames_ = int64_t(range_.size());
  }

  saccade_status_t process(saccade::Context& ctx) {
    if (frame_ >= frames_) return SACCADE_END_OF_STREAM;
    const size_t i = size_t(frame_) % range_.size();
    const int64_t ts = std::llround(double(frame_) * 1e9 / rate_);
    emit(ctx, "range", range_[i], ts);
    emit(ctx, "reflectance", reflectance_[i], ts);
    ++frame_;
    return SACCADE_OK;
  }
  void reset() { frame_ = 0; }

 private:
  static std::vector<cv::Mat> load(const std::string& path, const std::string& what) {
    namespace fs = std::filesystem;
    std::error_code ec;
    std::vector<std::string> files;
    if (fs::is_directory(path, ec)) {
      for (const auto& e : fs::directory_iterator(path, ec)) {
        const std::string ext = e.path().extension().string();
        if (e.is_regular_file(ec) && (ext == ".tif" || ext == ".tiff"))
          files.push_back(e.path().string());
      }
      std::sort(files.begin(), files.end());
    } else if (fs::is_regular_file(path, ec)) {
      files.push_back(path);
    }
    if (files.empty())
      throw saccade::Error(SACCADE_ERROR_IO, "saccade.bench.scan_replay: " + what + " '" + path +
                                                 "': no such TIFF file or folder of TIFFs");
    std::vector<cv::Mat> scans;
    for (const auto& f : files) {
      cv::Mat m = cv::imread(f, cv::IMREAD_UNCHANGED);
      if (m.type() != CV_32FC1)
        throw saccade::Error(SACCADE_ERROR_IO,
                             "saccade.bench.scan_replay: " + what + " '" + f + "': " +
                                 (m.empty() ? std::string("cannot read it as an image")
                                            : "an image of type " + cv::typeToString(m.type())) +
                                 " (expected a 32-bit float single-channel TIFF)");
      scans.push_back(std::move(m));
    }
    return scans;
  }

  static void emit(saccade::Context& ctx, const char* port, const cv::Mat& m, int64_t ts) {
    saccade::OutputImage out =
        ctx.alloc_image(port, uint32_t(m.cols), uint32_t(m.rows), SACCADE_PIXEL_GRAY32F);
    cv::Mat dst = saccade::cv_view(out);
    m.copyTo(dst);
    out.packet()->timestamp_ns = ts;
    std::snprintf(out.packet()->frame_id, SACCADE_FRAME_ID_SIZE, "%s", "sick3d");
  }

  std::vector<cv::Mat> range_, reflectance_;
  double rate_;
  int64_t frames_;
  int64_t frame_ = 0;
};

}  // namespace

SACCADE_PLUGIN("saccade-bench-laser", "1.0.0", ScanReplay);
