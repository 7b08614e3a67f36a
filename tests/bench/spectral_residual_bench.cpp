// Spectral residual benchmark: saccade.saliency.spectral_residual (called through the plugin
// ABI, as the runner calls it) against OpenCV contrib's cv::saliency::
// StaticSaliencySpectralResidual on the same gray frames, both on one thread. Prints the median
// time per call of each and their ratio, and the Pearson correlation of the two maps per frame
// (OpenCV's map, which it returns at the input's size, area-resized back to 64x64). Two inputs:
// the full 640x480 gray frame (each resizes it itself), and the frame already resized to 64x64
// (the transform alone); and the full frame with `magnitude: amplitude`, as configs/
// ratajczak2016.yaml runs the node (not squared, so its correlation with OpenCV's squared map
// is lower by design). A benchmark, not a test: it never fails because the machine is slow.
#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/saliency.hpp>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace host = saccade::host;
namespace fs = std::filesystem;

constexpr const char* kNodeId = "saccade.saliency.spectral_residual";
constexpr int kMapSize = 64;  // the node's default size, and OpenCV contrib's working size

struct Options {
  std::string frames_dir;
  std::string plugin = SACCADE_SALIENCY_PLUGIN;
  int repetitions = 5;
  int max_frames = 0;  // 0 = all
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// This thread's CPU time and the wall clock, in microseconds.
double thread_cpu_us() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) * 1e6 + double(t.tv_nsec) * 1e-3;
}
double wall_us() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double correlation(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat da, db;
  a.convertTo(da, CV_64F);
  b.convertTo(db, CV_64F);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(da, ma, sa);
  cv::meanStdDev(db, mb, sb);
  if (sa[0] == 0 || sb[0] == 0) return 0;
  return cv::mean((da - ma[0]).mul(db - mb[0]))[0] / (sa[0] * sb[0]);
}

// Per-call times of one implementation.
struct Timing {
  std::vector<double> cpu, wall;
  template <class F>
  void add(F&& f) {
    const double w0 = wall_us(), c0 = thread_cpu_us();
    f();
    cpu.push_back(thread_cpu_us() - c0);
    wall.push_back(wall_us() - w0);
  }
};

// The node through the host API: one instance with its default (the paper's) params, or with
// `magnitude` set.
class Node {
 public:
  explicit Node(const std::string& plugin, const std::string& magnitude = "")
      : packets_(std::make_shared<host::PacketFactory>()) {
    registry_.add_library(plugin);
    auto info = registry_.find(kNodeId);
    if (!info) throw std::runtime_error(plugin + ": no node '" + kNodeId + "'");
    host::ParamValues params(*info->descriptor);
    if (!magnitude.empty()) {
      const std::string error = params.set("magnitude", magnitude);
      if (!error.empty()) throw std::runtime_error(plugin + ": " + error);
    }
    host::InstanceOptions options;
    options.name = "saliency";
    instance_ = std::make_unique<host::NodeInstance>(info, params.c_values(), packets_, options);
    instance_->start();
    inputs_.assign(1, std::vector<host::PacketRef>(1));
  }
  // A GRAY8 packet holding `gray` (made before timing).
  host::PacketRef packet(const cv::Mat& gray) {
    host::PacketRef p = packets_->image(1, uint32_t(gray.cols), uint32_t(gray.rows),
                                        SACCADE_PIXEL_GRAY8);
    gray.copyTo(saccade::cv_view(*p.image()));
    return p;
  }
  // Runs the node on `in`; the map stays valid until the next call.
  const saccade_image_t& run(const host::PacketRef& in) {
    inputs_[0][0] = in;
    instance_->process_into(inputs_, 0, outputs_);
    inputs_[0][0] = host::PacketRef();
    if (outputs_.empty() || !outputs_[0] || !outputs_[0].image())
      throw std::runtime_error(std::string(kNodeId) + " gave no map");
    return *outputs_[0].image();
  }

 private:
  host::Registry registry_;
  std::shared_ptr<host::PacketFactory> packets_;
  std::unique_ptr<host::NodeInstance> instance_;
  std::vector<std::vector<host::PacketRef>> inputs_;
  std::vector<host::PacketRef> outputs_;
};

struct Comparison {
  Timing saccade, opencv;
  std::vector<double> correlations;  // per frame, first repetition
};

// Alternates the two implementations frame by frame so that the machine's load hits both alike.
Comparison compare(Node& node, const std::vector<host::PacketRef>& packets,
                   const std::vector<cv::Mat>& images, int repetitions) {
  auto opencv = cv::saliency::StaticSaliencySpectralResidual::create();
  Comparison c;
  cv::Mat opencv_map, opencv_small;
  for (int r = -1; r < repetitions; ++r) {  // r = -1: warm-up, not timed
    for (size_t i = 0; i < images.size(); ++i) {
      const saccade_image_t* map = nullptr;
      auto run_node = [&] { map = &node.run(packets[i]); };
      auto run_opencv = [&] {
        if (!opencv->computeSaliency(images[i], opencv_map))
          throw std::runtime_error("StaticSaliencySpectralResidual::computeSaliency failed");
      };
      if (r < 0) {
        run_node();
        run_opencv();
      } else {
        c.saccade.add(run_node);
        c.opencv.add(run_opencv);
      }
      if (r == 0) {
        if (opencv_map.size() == cv::Size(kMapSize, kMapSize))
          opencv_small = opencv_map;
        else
          cv::resize(opencv_map, opencv_small, cv::Size(kMapSize, kMapSize), 0, 0,
                     cv::INTER_AREA);
        c.correlations.push_back(correlation(saccade::cv_view(*map), opencv_small));
      }
    }
  }
  return c;
}

void print_row(const char* what, const Comparison& c) {
  const double s = median(c.saccade.cpu), o = median(c.opencv.cpu);
  std::printf("  %-34s %10.1f %10.1f %10.1f %10.1f %8.2f %8.3f\n", what, s,
              median(c.saccade.wall), o, median(c.opencv.wall), o > 0 ? s / o : 0.0,
              median(c.correlations));
}

int parse_positive(const std::string& flag, const char* text) {
  char* end = nullptr;
  const long v = std::strtol(text, &end, 10);
  if (!text[0] || *end || v <= 0 || v > 1000000)
    throw std::invalid_argument(flag + " expects a positive integer, got '" + text + "'");
  return int(v);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) throw std::invalid_argument(a + " expects a value");
      return argv[++i];
    };
    if (a == "--frames-dir") o.frames_dir = value();
    else if (a == "--plugin") o.plugin = value();
    else if (a == "--repetitions") o.repetitions = parse_positive(a, value());
    else if (a == "--max-frames") o.max_frames = parse_positive(a, value());
    else if (a == "--help" || a == "-h") {
      std::printf(
          "usage: saccade_bench_spectral_residual --frames-dir DIR [--repetitions R]\n"
          "                                       [--max-frames N] [--plugin LIB]\n"
          "  --frames-dir DIR  folder of color images (a recording's color/ folder)\n"
          "  --repetitions R   timed passes over the frames (default 5); medians per call\n"
          "  --max-frames N    use the first N images only (default: all)\n"
          "  --plugin LIB      the saccade_saliency library (default: the one built with this)\n");
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument '" + a + "' (see --help)");
    }
  }
  if (o.frames_dir.empty()) throw std::invalid_argument("--frames-dir is required (see --help)");
  return o;
}

// The folder's images, in name order, as 8-bit gray.
std::vector<cv::Mat> read_gray_frames(const Options& o) {
  std::error_code ec;
  if (!fs::is_directory(o.frames_dir, ec))
    throw std::invalid_argument("--frames-dir '" + o.frames_dir + "': no such directory");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(o.frames_dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file(ec) && (ext == ".png" || ext == ".jpg" || ext == ".bmp"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (o.max_frames > 0 && files.size() > size_t(o.max_frames)) files.resize(size_t(o.max_frames));
  if (files.empty())
    throw std::invalid_argument("--frames-dir '" + o.frames_dir + "': no .png, .jpg or .bmp file");
  std::vector<cv::Mat> gray;
  for (const auto& f : files) {
    const cv::Mat color = cv::imread(f.string(), cv::IMREAD_COLOR);
    if (color.empty()) throw std::runtime_error("'" + f.string() + "': cannot read it as an image");
    cv::Mat g;
    cv::cvtColor(color, g, cv::COLOR_BGR2GRAY);
    gray.push_back(g);
  }
  return gray;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    cv::setNumThreads(1);  // OpenCV inside the node and OpenCV contrib alike
    const std::vector<cv::Mat> full = read_gray_frames(o);
    std::vector<cv::Mat> small;
    for (const auto& g : full) {
      cv::Mat s;
      cv::resize(g, s, cv::Size(kMapSize, kMapSize), 0, 0, cv::INTER_LINEAR);
      small.push_back(s);
    }
    Node node(o.plugin);
    std::vector<host::PacketRef> full_packets, small_packets;
    for (const auto& g : full) full_packets.push_back(node.packet(g));
    for (const auto& s : small) small_packets.push_back(node.packet(s));

    const Comparison at_full = compare(node, full_packets, full, o.repetitions);
    const Comparison at_small = compare(node, small_packets, small, o.repetitions);
    Node amplitude(o.plugin, "amplitude");
    const Comparison at_full_amplitude = compare(amplitude, full_packets, full, o.repetitions);

    std::printf("spectral residual benchmark: %s vs cv::saliency::StaticSaliencySpectralResidual\n",
                kNodeId);
    std::printf("  %zu gray frames %dx%d, %d repetitions, one thread, medians per call (us)\n",
                full.size(), full[0].cols, full[0].rows, o.repetitions);
    std::printf("  %-34s %10s %10s %10s %10s %8s %8s\n", "input", "saccade", "saccade",
                "opencv", "opencv", "ratio", "corr");
    std::printf("  %-34s %10s %10s %10s %10s %8s %8s\n", "", "CPU us", "wall us", "CPU us",
                "wall us", "CPU", "median");
    const std::string full_what = std::to_string(full[0].cols) + "x" +
                                  std::to_string(full[0].rows) + " gray (each resizes)";
    print_row(full_what.c_str(), at_full);
    print_row("64x64 gray (transform only)", at_small);
    print_row((full_what.substr(0, full_what.find(' ')) + ", magnitude: amplitude").c_str(),
              at_full_amplitude);
    std::printf("\n");
    const double s = median(at_full.saccade.cpu), c = median(at_full.opencv.cpu);
    std::printf("spectral residual time: saccade %.1f us, opencv %.1f us per call (median CPU "
                "time, %dx%d gray input)\n",
                s, c, full[0].cols, full[0].rows);
    std::printf("spectral residual ratio: %.2f (saccade / opencv)\n", c > 0 ? s / c : 0.0);
    const auto [lo, hi] =
        std::minmax_element(at_full.correlations.begin(), at_full.correlations.end());
    std::printf("spectral residual correlation: median %.3f, min %.3f, max %.3f over %zu frames "
                "(64x64 maps)\n",
                median(at_full.correlations), *lo, *hi, at_full.correlations.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saccade_bench_spectral_residual: %s\n", e.what());
    return 1;
  }
}
