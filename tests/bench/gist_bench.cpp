// System 4 (gist place recognition) micro-benchmark: saccade.features.gist and
// saccade.classify.adaboost called through the plugin ABI, as the runner calls them, on one
// thread, on BGR8 frames of 320x240 and 640x480. Each is timed alone and chained (features +
// classification per frame), with all 1196 features and with the 200 features a 4-room,
// 50-round one-vs-all model reads (the gist paper's setting, §3.1–3.2).
//
// The model is a timing model, written at start: 4 classes × 50 stumps on 200 distinct features
// drawn with a fixed seed, thresholds at the features' values on the frame. Its cost equals a
// trained model's with the same used features (the stumps' work does not depend on their
// values), and it reads the most features such a model can (no feature shared by two classes).
// A benchmark, not a test: it never fails because the machine is slow. Medians over the
// repetitions (9 unless --benchmark_repetitions=N says otherwise).
#include "gist_features.hpp"

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace host = saccade::host;
namespace fs = std::filesystem;

constexpr int kFeatures = 1196, kClasses = 4, kRounds = 50;

// One node instance through the host API with its packets.
class Node {
 public:
  Node(host::Registry& registry, const std::shared_ptr<host::PacketFactory>& packets,
       const std::string& id, const std::map<std::string, std::string>& params,
       size_t input_ports) {
    auto info = registry.find(id);
    if (!info) throw std::runtime_error("no node '" + id + "'");
    host::ParamValues values(*info->descriptor);
    for (const auto& [name, text] : params) {
      const std::string problem = values.set(name, text);
      if (!problem.empty()) throw std::runtime_error(problem);
    }
    host::InstanceOptions options;
    options.name = id;
    instance_ = std::make_unique<host::NodeInstance>(info, values.c_values(), packets, options);
    instance_->start();
    inputs_.assign(input_ports, {});
  }
  // Runs the node on `in` (its first input; the others, optional, stay unconnected); its first
  // output stays valid until the next call.
  const host::PacketRef& run(const host::PacketRef& in) {
    inputs_[0].assign(1, in);
    instance_->process_into(inputs_, 0, outputs_);
    inputs_[0].clear();
    if (outputs_.empty() || !outputs_[0]) throw std::runtime_error("a node gave no output");
    return outputs_[0];
  }

 private:
  std::unique_ptr<host::NodeInstance> instance_;
  std::vector<std::vector<host::PacketRef>> inputs_;
  std::vector<host::PacketRef> outputs_;
};

struct Setup {
  host::Registry registry;
  std::shared_ptr<host::PacketFactory> packets = std::make_shared<host::PacketFactory>();
  std::map<int, host::PacketRef> frames;  // by width
  std::string model;
  std::vector<float> all_features, used_features;  // of the 320x240 frame

  Setup() {
    cv::setNumThreads(1);
    registry.add_library(SACCADE_FEATURES_PLUGIN);
    registry.add_library(SACCADE_CLASSIFY_PLUGIN);
    for (int width : {320, 640}) frames[width] = frame(width, width * 3 / 4);
    Node gist(registry, packets, "saccade.features.gist", {}, 1);
    const saccade_vector_t* v = gist.run(frames[320]).vector();
    all_features.assign(v->data, v->data + v->count);
    model = write_model();
    Node selected(registry, packets, "saccade.features.gist", {{"model", model}}, 1);
    v = selected.run(frames[320]).vector();
    used_features.assign(v->data, v->data + v->count);
    // How much of the full filtering the model's selection needs (the node's own plan).
    std::vector<uint32_t> used(order_.begin(), order_.end());
    std::sort(used.begin(), used.end());
    const saccade::features::GistExtractor plan(cv::Size(160, 120), used);
    benchmark::AddCustomContext("model_channels",
                                std::to_string(plan.channels_needed()) + " of 13");
    benchmark::AddCustomContext("model_work_fraction", std::to_string(plan.work_fraction()));
  }

  // A room-like BGR frame: blurred noise, a window, shelves, a slanted edge.
  host::PacketRef frame(int width, int height) {
    cv::Mat m(height, width, CV_8UC3);
    cv::randu(m, cv::Scalar::all(0), cv::Scalar::all(255));
    cv::GaussianBlur(m, m, cv::Size(7, 7), 2.0);
    cv::rectangle(m, cv::Rect(width / 5, height / 6, width / 3, height / 3),
                  cv::Scalar(230, 220, 200), -1);
    for (int k = 0; k < 4; ++k)
      cv::line(m, cv::Point(width * 3 / 5, height / 3 + k * height / 10),
               cv::Point(width - 5, height / 3 + k * height / 10), cv::Scalar(40, 60, 90), 3);
    cv::line(m, cv::Point(0, height - 1), cv::Point(width / 2, height / 2), cv::Scalar(20, 20, 20),
             4);
    host::PacketRef p = packets->image(1, uint32_t(width), uint32_t(height), SACCADE_PIXEL_BGR8);
    m.copyTo(saccade::cv_view(*p.image()));
    return p;
  }

  std::vector<int> order_;  // the stumps' features, class after class

  std::string write_model() {
    std::vector<int>& order = order_;
    order.resize(kFeatures);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(8));
    order.resize(size_t(kClasses) * kRounds);
    std::vector<int> used = order;
    std::sort(used.begin(), used.end());
    const fs::path path = fs::temp_directory_path() / "saccade_gist_bench_model.txt";
    std::ofstream out(path);
    out << "saccade_adaboost 1\nfeature_count " << kFeatures << "\nused " << used.size();
    for (int i : used) out << ' ' << i;
    out << "\nclasses " << kClasses << '\n';
    for (int c = 0; c < kClasses; ++c) out << "class room" << c << '\n';
    out.precision(9);
    for (int c = 0; c < kClasses; ++c) {
      out << "strong " << c << ' ' << kRounds << '\n';
      for (int r = 0; r < kRounds; ++r) {
        const int feature = order[size_t(c) * kRounds + r];
        out << "stump " << feature << ' ' << all_features[size_t(feature)] << ' '
            << (r % 2 ? -1 : 1) << " 1\n";
      }
    }
    if (!out) throw std::runtime_error("cannot write " + path.string());
    return path.string();
  }

  host::PacketRef vector_packet(const std::vector<float>& values) {
    host::PacketRef p = packets->vector(2, uint32_t(values.size()), false);
    std::copy(values.begin(), values.end(), p.vector()->data);
    return p;
  }
};

Setup& setup() {
  static Setup s;
  return s;
}

// range(0): frame width (320, 640); range(1): 1 = the model's features only, 0 = all.
std::map<std::string, std::string> gist_params(const benchmark::State& state) {
  if (state.range(1)) return {{"model", setup().model}};
  return {};
}

void label(benchmark::State& state) {
  state.SetLabel(std::to_string(state.range(0)) + "x" + std::to_string(state.range(0) * 3 / 4) +
                 (state.range(1) ? " selected 200" : " all 1196"));
}

void BM_gist(benchmark::State& state) {
  Setup& s = setup();
  Node gist(s.registry, s.packets, "saccade.features.gist", gist_params(state), 1);
  const host::PacketRef& frame = s.frames.at(int(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(gist.run(frame).vector()->data);
  label(state);
}

void BM_adaboost(benchmark::State& state) {
  Setup& s = setup();
  Node boost(s.registry, s.packets, "saccade.classify.adaboost", {{"model", s.model}}, 2);
  const host::PacketRef features =
      s.vector_packet(state.range(1) ? s.used_features : s.all_features);
  for (auto _ : state) benchmark::DoNotOptimize(boost.run(features).text());
  state.SetLabel(state.range(1) ? "200-value rows" : "1196-value rows");
}

void BM_gist_adaboost(benchmark::State& state) {
  Setup& s = setup();
  Node gist(s.registry, s.packets, "saccade.features.gist", gist_params(state), 1);
  Node boost(s.registry, s.packets, "saccade.classify.adaboost", {{"model", s.model}}, 2);
  const host::PacketRef& frame = s.frames.at(int(state.range(0)));
  for (auto _ : state) {
    const host::PacketRef features = gist.run(frame);
    benchmark::DoNotOptimize(boost.run(features).text());
  }
  label(state);
}

void frame_args(benchmark::internal::Benchmark* b) {
  for (int selected : {1, 0})
    for (int width : {320, 640}) b->Args({width, selected});
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_gist)->Apply(frame_args);
BENCHMARK(BM_adaboost)
    ->Args({320, 1})
    ->Args({320, 0})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_gist_adaboost)->Apply(frame_args);

}  // namespace

// Setup first: its model's plan goes into the context printed before the figures. Defaults of
// 9 repetitions reported as aggregates (median) come before the command line's flags, which
// override them.
int main(int argc, char** argv) {
  setup();
  std::vector<char*> args = {argv[0]};
  std::string repetitions = "--benchmark_repetitions=9",
              aggregates = "--benchmark_report_aggregates_only=true";
  args.push_back(repetitions.data());
  args.push_back(aggregates.data());
  args.insert(args.end(), argv + 1, argv + argc);
  int count = int(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
