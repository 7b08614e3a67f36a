// saccade.drivers.sick3d — a SICK 2D laser scanner on a tilting (nodding) mount: 181/361/721
// points per slice over 180°, 210/420 slices over 120°, range and reflectance in one pass; one
// packet per full scan, rendered from a scene (`sim`), read from organized PCD files (`file`),
// or measured by a SICK LMS 2xx (binary telegrams) or LMS1xx/5xx (CoLa-A) on a tilt axis driven
// through the pan-tilt protocol (`device`).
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
//   protocol     device: lms2xx (default: the LMS 2xx binary telegrams) or cola (CoLa-A, the
//                LMS1xx/5xx over TCP, port 2111)
//   address      device: the scanner: tcp://HOST:PORT (the LMS1xx/5xx, a serial-to-Ethernet
//                adapter, the emulator) or a serial port (serial:/dev/ttyUSB0?baud=9600,
//                /dev/ttyUSB0: opened at 9600 Bd)
//   baud         device, lms2xx: serial session rate the scanner is switched to (9600, 19200,
//                38400, 500000; default 38400; not on tcp, where the adapter sets the line rate)
//   scan_frequency  device, cola: the scanner's rotation in Hz (default 25; an LMS1xx allows
//                0.25° at 25 Hz and 0.5° at 25 or 50 Hz, an LMS5xx more: the scanner decides)
//   tilt_address device: the tilt axis (FLIR/DP PTU protocol), tcp://… or a serial port
//   tilt_speed   device: deg/s (default 60);  latency: s subtracted from the reception time
//   reconnect_max  device: s, the longest wait between reconnection attempts (default 5)
// Device backend: a reader thread sets up the scanner — LMS 2xx: variant 180° at the resolution
// of `points`, continuous ranges + reflectance, mode 0x50 (ranges only with reflectance 0 where
// the scanner lacks it); CoLa-A: login, scan_frequency at the resolution of `points` over the
// scanner's own field, output range 0°–180° (the half circle in front), distances and 16-bit
// remission, measurement started, continuous LMDscandata (distances only, reflectance 0, where
// the data content is refused) — then for each slice r commands the tilt to row r's tilt, waits until
// the axis reports that position in counts, and takes the second slice telegram that begins
// after arrival (the LMS sends a slice at the end of its sweep: the first may have been swept
// while the axis moved). Points use the tilt reached (within half a count of the row's). The timestamp
// is the host's steady clock at the reception of slice 0 minus `latency`. No truth ports.
// The scanner's reading 0 is its right (azimuth −90°; CoLa-A's angle 0°): column c is reading
// points − 1 − c. A CoLa-A scan must have `points` distances from 0° at the resolution set, with
// device status 0; others are counted (malformed, status_errors) and skipped.
// A device that cannot be set up at start fails start with one line; later losses are
// survived: process returns TRY_AGAIN, the node logs the loss and the reconnection once each
// and reconnects with exponential backoff. Counters: see counters().
// File backend: range = |(x, y, z)| (the beam starts at the scanner's origin), reflectance =
// intensity; timestamps are the recorded truth timestamps if given, else k·scan_time.
// The PCD reader is written here rather than taken from PCL to keep PCL's headers and VTK out
// of this library; it reads DATA ascii and binary (not binary_compressed).
//
//   laser:
//     plugin: saccade.drivers.sick3d
//     params: { scene: ../scenes/office_corridor.yaml, points: 361, slices: 210, scan_time: 2.0 }
#include "device/ptu_protocol.hpp"
#include "device/sick_cola.hpp"
#include "device/sick_lms2xx.hpp"
#include "driver_support.hpp"

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <sstream>
#include <thread>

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
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."))
        .param(Param::Enum("protocol", {"lms2xx", "cola"}, "lms2xx").doc(
            "device: lms2xx (LMS 2xx binary telegrams) or cola (CoLa-A of the LMS1xx/5xx, TCP "
            "port 2111)."))
        .param(Param::String("address", "").doc(
            "device: the scanner: tcp://HOST:PORT or a serial port (serial:/dev/ttyUSB0?baud=9600 "
            "or /dev/ttyUSB0, opened at 9600 Bd)."))
        .param(Param::Int("baud", 38400).min(9600).max(500000).unit("Bd").doc(
            "device, lms2xx: serial session rate (9600, 19200, 38400, 500000) the scanner is "
            "switched to."))
        .param(Param::Float("scan_frequency", 25.0).range(1, 100).unit("Hz").doc(
            "device, cola: the scanner's rotation frequency (which resolutions it allows at "
            "each is the scanner's: an LMS1xx has 0.25° at 25 Hz, 0.5° at 25 or 50 Hz)."))
        .param(Param::String("tilt_address", "").doc(
            "device: the tilt axis (pan-tilt unit protocol): tcp://HOST:PORT or a serial port."))
        .param(Param::Float("tilt_speed", 60.0).range(1, 1000).unit("deg/s")
                   .doc("device: speed of the tilt axis between slices."))
        .param(latency_param())
        .param(Param::Float("reconnect_max", 5.0).range(0.1, 60).unit("s")
                   .doc("device: longest wait between reconnection attempts."));
    return d;
  }

  explicit Sick3d(const Params& p)
      : backend_(read_backend(p, kSick3d, /*device_supported=*/true)),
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
    } else if (backend_ == Backend::device) {
      setup_device_params(p);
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
    if (backend_ == Backend::device) return process_device(ctx);
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

  void start() {
    if (backend_ != Backend::device) return;
    stopping_ = false;
    {
      std::lock_guard lock(scan_mutex_);
      ready_.reset();  // a scan of an earlier run
    }
    lms_link_->clear_interrupt();
    tilt_link_->clear_interrupt();
    try {
      connect_device();
    } catch (const std::exception& e) {
      close_device();
      throw Error(SACCADE_ERROR_DEVICE, std::string(kSick3d) + ": backend device: " +
                                            connecting_ + ": " + e.what() +
                                            (cola_protocol_
                                                 ? "; check the params address, tilt_address, "
                                                   "protocol and scan_frequency"
                                                 : "; check the params address, tilt_address and "
                                                   "baud"));
    }
    info("sick3d: connected to " + lms_link_->address().text + " (tilt " +
         tilt_link_->address().text + ")");
    reader_ = std::thread([this] { reader_main(); });
  }

  void stop() {
    if (backend_ != Backend::device) return;
    {
      std::lock_guard lock(wake_mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    lms_link_->interrupt();
    tilt_link_->interrupt();
    if (reader_.joinable()) reader_.join();
    // Leave the scanner quiet (continuous output off); best effort, it may be gone.
    lms_link_->clear_interrupt();
    tilt_link_->clear_interrupt();
    try {
      if (lms_link_->is_open()) {
        const auto bytes = cola_protocol_ ? device::cola::frame("sEN LMDscandata 0")
                                          : device::lms2xx::build_stop_stream();
        lms_link_->write_all(bytes.data(), bytes.size(), std::chrono::milliseconds(100));
      }
    } catch (const std::exception&) {
    }
    close_device();
  }

  ~Sick3d() override {
    if (reader_.joinable()) stop();
  }

  std::vector<Counter> counters() const override {
    if (backend_ != Backend::device) return {};
    return {
        {"scans", scans_.load(), "complete scans assembled"},
        {"dropped_scans", dropped_scans_.load(),
         "scans lost: not taken before the next one, or cut by a lost connection"},
        {"bad_crc", bad_crc_.load(), "telegrams dropped for a wrong CRC-16 (LMS 2xx)"},
        {"truncated", truncated_.load(), "telegrams cut short (a new one began, or bytes stopped)"},
        {"garbage_bytes", garbage_bytes_.load(), "bytes skipped outside any telegram"},
        {"nak", nak_.load(),
         "requests refused: NAK (LMS 2xx, then sent again) or sFA (CoLa-A)"},
        {"timeouts", timeouts_.load(), "requests or slices that got no reply in time"},
        {"status_errors", status_errors_.load(),
         "slices dropped for an error status (error class, implausible values; CoLa-A: device "
         "status not 0)"},
        {"malformed", malformed_.load(),
         "measured-value telegrams whose counts or angles do not fit"},
        {"reconnects", reconnects_.load(), "connections re-established after a loss"},
    };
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


  // --- device backend ------------------------------------------------------------------------

  void setup_device_params(const Params& p) {
    const std::string address = p.get_string("address");
    const std::string tilt = p.get_string("tilt_address");
    if (address.empty() || tilt.empty())
      throw std::invalid_argument(std::string(kSick3d) + ": backend 'device' needs params "
                                  "'address' (the scanner: tcp://HOST:PORT or a serial port such "
                                  "as /dev/ttyUSB0) and 'tilt_address' (the tilt unit)");
    cola_protocol_ = p.get_enum_label("protocol") == "cola";
    scan_frequency_ = p.get_float("scan_frequency");
    baud_ = int(p.get_int("baud"));
    try {
      if (!cola_protocol_) (void)device::lms2xx::baud_mode(baud_);
      // The LMS 2xx and the PTU both power up at 9600 Bd.
      lms_link_ = std::make_unique<device::ByteLink>(device::parse_link_address(address, 9600));
      tilt_link_ = std::make_unique<device::ByteLink>(device::parse_link_address(tilt, 9600));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(kSick3d) + ": " + e.what());
    }
    tilt_speed_ = p.get_float("tilt_speed");
    latency_ns_ = latency_ns(p);
    reconnect_max_ = std::chrono::milliseconds(int64_t(p.get_float("reconnect_max") * 1000));
  }

  // Tilt of row r in degrees (row 0 looks up), as the sim backend renders it.
  double row_tilt_deg(int r) const {
    return scanner_.slices > 1 ? 60.0 - r * 120.0 / (scanner_.slices - 1) : 0.0;
  }

  // Opens both links and sets up the tilt unit and the scanner; throws with what failed.
  void connect_device() {
    namespace lms = device::lms2xx;
    using std::chrono::milliseconds;
    close_device();
    connecting_ = "the tilt unit (tilt_address)";
    tilt_link_->open(milliseconds(2000));
    ptu_.emplace(*tilt_link_, milliseconds(500));
    ptu_->initialize();
    const int32_t top = ptu_->tilt_counts(row_tilt_deg(0));
    const int32_t bottom = ptu_->tilt_counts(row_tilt_deg(scanner_.slices - 1));
    if (top > ptu_->tilt_max() || bottom < ptu_->tilt_min())
      throw std::runtime_error("the tilt unit at " + tilt_link_->address().text + " reaches " +
                               std::to_string(ptu_->tilt_deg(ptu_->tilt_min())) + "° to " +
                               std::to_string(ptu_->tilt_deg(ptu_->tilt_max())) +
                               "°; the scan needs -60° to 60° (counts " + std::to_string(bottom) +
                               " to " + std::to_string(top) + ")");
    ptu_->set_speed_deg(tilt_speed_, tilt_speed_);
    tilt_cps_ = std::max(1.0, tilt_speed_ * 3600.0 / ptu_->tilt_resolution_arcsec());

    seen_ = {};
    if (cola_protocol_) return connect_cola();
    connecting_ = "the LMS 2xx (address)";
    lms_link_->open(milliseconds(2000));
    lms_.emplace(*lms_link_, milliseconds(500), 3);
    const bool serial = lms_link_->address().kind == device::LinkAddress::Kind::serial;
    const int opened_at = serial ? lms_link_->address().baud : 0;
    if (serial && opened_at != baud_) {
      // The scanner powers up at 9600 Bd; switch it to the session rate.
      bool answered = true;
      try {
        lms_->change_mode(lms::build_stop_stream(), "continuous output off");
      } catch (const lms::LmsTimeout&) {
        answered = false;  // maybe still at the session rate of an earlier run: tried below
      }
      if (answered) lms_->change_mode(lms::build_baud(baud_), "baud " + std::to_string(baud_));
      lms_link_->set_baud(baud_);
      lms_->reset();
    }
    lms_->change_mode(lms::build_stop_stream(), "continuous output off");
    const int resolution = lms::resolution_for_readings(scanner_.points);
    const lms::VariantReply variant = lms_->set_variant(180, resolution);
    if (!variant.accepted || lms::readings_for(variant.angle_deg, variant.resolution_centideg) !=
                                 scanner_.points)
      throw std::runtime_error("the LMS 2xx at " + lms_link_->address().text + " refused the "
                               "variant 180° at " + std::to_string(resolution / 100.0) +
                               "° for points " + std::to_string(scanner_.points) +
                               " (it is at " + std::to_string(variant.angle_deg) + "°, " +
                               std::to_string(variant.resolution_centideg / 100.0) +
                               "°; an LMS 2xx has 0.25° only over 100°: use points 181 or 361)");
    try {
      lms_->change_mode(lms::build_stream_range_reflectance(1, uint16_t(scanner_.points)),
                        "continuous ranges + reflectance (mode 0x50)");
      reflectance_ok_ = true;
    } catch (const lms::LmsError& e) {
      if (!warned_no_reflectance_)
        warn(std::string("sick3d: ") + e.what() +
             ": ranges only (mode 0x24), reflectance 0 (an LMS 211/221/291 has the combined mode)");
      warned_no_reflectance_ = true;
      reflectance_ok_ = false;
      lms_->change_mode(lms::build_stream_ranges(), "continuous ranges (mode 0x24)");
    }
    sync_counters();
  }

  // The LMS1xx/5xx over CoLa-A: the scan frequency and resolution over the scanner's own
  // field (kept as it reports it: −45°–225° on an LMS1xx, −5°–185° on an LMS5xx), then the
  // output range 0°–180° and the data content.
  void connect_cola() {
    namespace cola = device::cola;
    using std::chrono::milliseconds;
    connecting_ = "the LMS1xx/5xx (address)";
    lms_link_->open(milliseconds(2000));
    cola_.emplace(*lms_link_, milliseconds(1000), 3);
    cola_->set_streaming(false);  // from an earlier session, maybe
    cola_->login();
    const uint32_t resolution = cola::resolution_for_readings(scanner_.points);
    const cola::ColaClient::ScanConfig field = cola_->scan_config();
    cola_->set_scan_config(uint32_t(std::lround(scan_frequency_ * 100)), resolution, field.start,
                           field.stop);
    cola_->set_output_range(resolution, cola::kFrontStart, cola::kFrontStop);
    try {
      cola_->set_data_content(true);
      reflectance_ok_ = true;
    } catch (const cola::ColaError& e) {
      if (!warned_no_reflectance_)
        warn(std::string("sick3d: ") + e.what() + ": distances only, reflectance 0");
      warned_no_reflectance_ = true;
      reflectance_ok_ = false;
    }
    cola_->start_measurement();
    cola_->run();
    // After a setting the scanner may need a while (the motor reaching its frequency).
    const auto ready_by = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (int state; (state = cola_->device_state()) != 1;) {
      if (state == 2 || std::chrono::steady_clock::now() > ready_by)
        throw std::runtime_error("the LMS1xx/5xx at " + lms_link_->address().text +
                                 (state == 2 ? " reports an error state (SCdevicestate 2)"
                                             : " is not ready after 30 s (SCdevicestate 0)"));
      std::this_thread::sleep_for(milliseconds(100));
    }
    cola_->set_streaming(true);
    sync_counters();
  }

  void close_device() {
    if (lms_ || cola_) sync_counters();
    lms_.reset();
    cola_.reset();
    ptu_.reset();
    if (lms_link_) lms_link_->close();
    if (tilt_link_) tilt_link_->close();
  }

  // Adds what the current connection's client counted since the last call.
  void sync_counters() {
    ClientCounts now;
    if (lms_) {
      const auto& st = lms_->stats();
      now = {st.bad_crc, st.truncated, st.garbage_bytes, lms_->naks(), lms_->timeouts(),
             lms_->bad_values()};
    } else if (cola_) {
      const auto& st = cola_->stats();
      now = {0, st.truncated + st.overlong, st.garbage_bytes, cola_->errors(), cola_->timeouts(),
             cola_->bad_scans()};
    } else {
      return;
    }
    bad_crc_ += now.bad_crc - seen_.bad_crc;
    truncated_ += now.truncated - seen_.truncated;
    garbage_bytes_ += now.garbage - seen_.garbage;
    nak_ += now.naks - seen_.naks;
    timeouts_ += now.timeouts - seen_.timeouts;
    malformed_ += now.malformed - seen_.malformed;
    seen_ = now;
  }

  void reader_main() {
    device::Backoff backoff(std::chrono::milliseconds(100), reconnect_max_);
    bool connected = true;  // start() connected
    while (!stopping_) {
      try {
        if (!connected) {
          connect_device();
          connected = true;
          ++reconnects_;
          backoff.reset();
          info("sick3d: connected to " + lms_link_->address().text + " (tilt " +
               tilt_link_->address().text + ")");
        }
        scan_forever();
      } catch (const std::exception& e) {
        if (stopping_) break;
        if (connected)
          warn("sick3d: lost " + lms_link_->address().text + " (tilt " +
               tilt_link_->address().text + "): " + e.what() + "; reconnecting");
        connected = false;
      }
      close_device();
      if (!connected) {
        std::unique_lock lock(wake_mutex_);
        wake_.wait_for(lock, backoff.next(), [&] { return stopping_.load(); });
      }
    }
  }

  // Waits until the tilt axis reports `target` (integer counts).
  void wait_tilt(int32_t target) {
    const auto start = std::chrono::steady_clock::now();
    int32_t at = ptu_->position_counts().second;
    const double travel_s = std::abs(double(target) - at) / tilt_cps_;
    const auto deadline = start + std::chrono::milliseconds(int64_t(1000 + 3000 * travel_s));
    while (at != target) {
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("the tilt axis at " + tilt_link_->address().text +
                                 " did not reach count " + std::to_string(target) + " (it is at " +
                                 std::to_string(at) + ")");
      std::this_thread::sleep_for(std::chrono::microseconds(300));
      at = ptu_->position_counts().second;
    }
  }

  // One slice as either protocol delivers it: readings from the scanner's right.
  struct Slice {
    enum class Verdict { usable, error_status, malformed };
    std::vector<float> range_m, reflectance;  // reflectance empty: none
    std::chrono::steady_clock::time_point received;
    Verdict verdict = Verdict::usable;
  };

  // The next usable slice: skips error statuses and wrong sizes; throws after 4 timeouts in a
  // row (the scanner went quiet: reconnect).
  Slice next_slice() {
    int silent = 0;
    for (;;) {
      std::optional<Slice> s = cola_ ? read_cola_slice() : read_lms_slice();
      sync_counters();
      if (!s) {
        ++timeouts_;
        if (++silent >= 4)
          throw std::runtime_error("no measured values for 2 s");
        continue;
      }
      if (s->verdict == Slice::Verdict::error_status) {
        ++status_errors_;
        continue;
      }
      if (s->verdict == Slice::Verdict::malformed || int(s->range_m.size()) != scanner_.points) {
        ++malformed_;
        continue;
      }
      return std::move(*s);
    }
  }

  // nullopt on timeout.
  std::optional<Slice> read_lms_slice() {
    auto s = lms_->read_scan(std::chrono::milliseconds(500));
    if (!s) return std::nullopt;
    if (device::lms2xx::status_is_error(s->values.status))
      return Slice{{}, {}, s->received, Slice::Verdict::error_status};
    return Slice{std::move(s->values.range_m), std::move(s->values.reflectance), s->received};
  }

  std::optional<Slice> read_cola_slice() {
    namespace cola = device::cola;
    auto s = cola_->read_scan(std::chrono::milliseconds(500));
    if (!s) return std::nullopt;
    Slice slice{{}, {}, s->received};
    if (s->data.device_status != 0) {
      slice.verdict = Slice::Verdict::error_status;
      return slice;
    }
    const cola::Channel* dist = s->data.channel("DIST1");
    if (!dist || dist->start_angle != cola::kFrontStart ||
        dist->step != cola::resolution_for_readings(scanner_.points)) {
      slice.verdict = Slice::Verdict::malformed;
      return slice;
    }
    slice.range_m = cola::distances_m(*dist);
    const cola::Channel* rssi = s->data.channel("RSSI1");
    if (reflectance_ok_ && rssi && rssi->raw.size() == dist->raw.size())
      slice.reflectance = cola::remission_unit(*rssi, s->data.is_8bit(rssi));
    return slice;
  }

  void scan_forever() {
    const int rows = scanner_.slices, cols = scanner_.points;
    for (;;) {
      DeviceScan scan;
      scan.range = cv::Mat::zeros(rows, cols, CV_32F);
      scan.reflectance = cv::Mat::zeros(rows, cols, CV_32F);
      scan.xyz.create(rows, cols, CV_32FC3);
      bool started = false;
      try {
        for (int r = 0; r < rows; ++r) {
          const int32_t target = ptu_->tilt_counts(row_tilt_deg(r));
          ptu_->move_tilt_counts(target);
          wait_tilt(target);
          // The LMS sends a slice when its sweep ends: the first telegram after arrival may
          // have been swept while the axis moved, the second was swept at the target.
          if (cola_)
            cola_->drain();
          else
            lms_->drain();
          (void)next_slice();
          const auto slice = next_slice();
          if (r == 0)
            scan.timestamp_ns = device::steady_ns(slice.received) - latency_ns_;
          started = true;
          const double tilt = ptu_->tilt_deg(target) * kDeg;
          const double ct = std::cos(tilt), st = std::sin(tilt);
          for (int c = 0; c < cols; ++c) {
            const size_t reading = size_t(cols - 1 - c);
            float range = slice.range_m[reading];
            if (!(range > 0.0f && range <= scanner_.max_range)) range = 0.0f;
            const bool has_reflectance = reflectance_ok_ && !slice.reflectance.empty();
            const float refl = range > 0 && has_reflectance ? slice.reflectance[reading] : 0.0f;
            scan.range.at<float>(r, c) = range;
            scan.reflectance.at<float>(r, c) = refl;
            const double az = (90.0 - c * 180.0 / (cols - 1)) * kDeg;
            scan.xyz.at<cv::Vec3f>(r, c) =
                range > 0 ? cv::Vec3f(float(range * std::cos(az) * ct), float(range * std::sin(az)),
                                      float(range * std::cos(az) * st))
                          : cv::Vec3f(NAN, NAN, NAN);
          }
        }
      } catch (...) {
        if (started) ++dropped_scans_;
        throw;
      }
      std::lock_guard lock(scan_mutex_);
      if (ready_) ++dropped_scans_;
      ready_ = std::move(scan);
      ++scans_;
    }
  }

  saccade_status_t process_device(Context& ctx) {
    std::optional<DeviceScan> scan;
    {
      std::lock_guard lock(scan_mutex_);
      scan.swap(ready_);
    }
    if (!scan) return SACCADE_TRY_AGAIN;
    write_scan(ctx, scan->range, scan->reflectance, scan->xyz, scan->timestamp_ns);
    return SACCADE_OK;
  }

  struct DeviceScan {
    cv::Mat range, reflectance, xyz;
    int64_t timestamp_ns = 0;
  };
  struct ClientCounts {
    uint64_t bad_crc = 0, truncated = 0, garbage = 0, naks = 0, timeouts = 0, malformed = 0;
  };

  int baud_ = 38400;
  std::string connecting_;  // which device connect_device was setting up, for messages
  double tilt_speed_ = 60, tilt_cps_ = 1;
  int64_t latency_ns_ = 0;
  std::chrono::milliseconds reconnect_max_{5000};
  std::unique_ptr<device::ByteLink> lms_link_, tilt_link_;
  bool cola_protocol_ = false;
  double scan_frequency_ = 25;
  std::optional<device::lms2xx::LmsClient> lms_;  // reader thread only (and start)
  std::optional<device::cola::ColaClient> cola_;  // the same, for CoLa-A
  std::optional<device::PtuClient> ptu_;
  ClientCounts seen_;
  bool reflectance_ok_ = true, warned_no_reflectance_ = false;
  std::thread reader_;
  std::atomic<bool> stopping_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::mutex scan_mutex_;
  std::optional<DeviceScan> ready_;
  std::atomic<uint64_t> scans_{0}, dropped_scans_{0}, bad_crc_{0}, truncated_{0},
      garbage_bytes_{0}, nak_{0}, timeouts_{0}, status_errors_{0}, malformed_{0}, reconnects_{0};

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
