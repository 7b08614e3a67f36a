// System 4 (gist place recognition) micro-benchmark: saccade.features.gist and
// saccade.classify.adaboost called through the plugin ABI, as the runner calls them, on one
// thread, on BGR8 frames of 320x240 and 640x480. Each is timed alone and chained (features +
// classification per frame), with all 1196 features and with those the model reads (the gist
// paper's setting, §3.1–3.2); then the rest of configs/biron_places.yaml's per-frame chain
// (saccade.filter.majority_vote, saccade.classify.reject, saccade.control.active_view, §3.2–3.3).
//
// Two cases:
// - BM_places_*: the trained place model (configs/models/biron_places.txt: 4 rooms × 50 rounds;
//   --model=PATH picks another) on real frames, rendered once at start by
//   saccade.drivers.pantilt (sim backend) from configs/scenes/apartment.yaml: 8 frames along the
//   tour (every 15 s from 5 s, at pan 0), cycled through by the timing loops. The rest of the
//   chain runs on the inputs the chain gave on those frames. The rejection is biron_places.yaml's
//   perceptron (configs/models/biron_reject.txt) with the default model; with --model, the
//   threshold scheme (the perceptron is trained on the default model's confidence).
// - BM_gist, BM_adaboost, BM_gist_adaboost: a timing model written at start: 4 classes × 50
//   stumps on 200 distinct features drawn with a fixed seed (the most such a model can read),
//   thresholds at the features' values on a synthetic frame. Its cost equals a trained model's
//   with the same used features (the stumps' work does not depend on their values).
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
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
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
    const host::PacketRef& out = run_all({in})[0];
    if (!out) throw std::runtime_error("node '" + instance_->name() + "' gave no output");
    return out;
  }
  // Runs the node with one packet on each of its first inputs.size() input ports (an empty
  // handle: nothing on that port); returns all its outputs, valid until the next call.
  const std::vector<host::PacketRef>& run_all(const std::vector<host::PacketRef>& in,
                                              int64_t timestamp_ns = 0) {
    for (size_t i = 0; i < in.size(); ++i)
      if (in[i]) inputs_[i].assign(1, in[i]);
    instance_->process_into(inputs_, timestamp_ns, outputs_);
    for (auto& port : inputs_) port.clear();
    return outputs_;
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

std::string places_model_path = SACCADE_SOURCE_DIR "/configs/models/biron_places.txt";
bool places_model_is_default = true;

// The trained model's case: real frames and the chain's inputs recorded on them.
struct Places {
  std::map<int, std::vector<host::PacketRef>> frames;  // by width, along the tour
  std::vector<uint32_t> used;                           // the model's selected features
  // The chain's packets on the 320x240 frames, frame after frame: each node's inputs.
  std::vector<host::PacketRef> all_features, used_features, label, confidence, voted,
      mean_confidence, rejection, state, people;

  Places() {
    Setup& s = setup();
    s.registry.add_library(SACCADE_DRIVERS_PLUGIN);
    s.registry.add_library(SACCADE_FILTER_PLUGIN);
    s.registry.add_library(SACCADE_CONTROL_PLUGIN);
    used = read_used(places_model_path);
    std::string rooms;
    for (int width : {320, 640}) {
      Node camera(s.registry, s.packets, "saccade.drivers.pantilt",
                  {{"backend", "sim"},
                   {"scene", SACCADE_SOURCE_DIR "/configs/scenes/apartment.yaml"},
                   {"fps", std::to_string(1.0 / kTourStepS)},
                   {"start", "5"},
                   {"width", std::to_string(width)},
                   {"height", std::to_string(width * 3 / 4)}},
                  1);
      for (int k = 0; k < kTourFrames; ++k) {
        const std::vector<host::PacketRef>& out = camera.run_all({}, k);
        if (!out[0]) throw std::runtime_error("the pan-tilt camera gave no frame " +
                                              std::to_string(k));
        frames[width].push_back(out[0]);
        if (width != 320) continue;
        state.push_back(out[1]);
        people.push_back(out[3]);
        rooms += (k ? ", " : "") + room_of(out[2]);
      }
    }
    benchmark::AddCustomContext("places_frames", std::to_string(kTourFrames) +
                                                     " of scenes/apartment.yaml, in: " + rooms);
    benchmark::AddCustomContext(
        "places_model", (places_model_is_default ? std::string("models/biron_places.txt")
                                                 : places_model_path) +
                            ", " + std::to_string(used.size()) + " features");
    const saccade::features::GistExtractor plan(cv::Size(160, 120), used);
    benchmark::AddCustomContext("places_model_channels",
                                std::to_string(plan.channels_needed()) + " of 13");
    benchmark::AddCustomContext("places_model_work_fraction", std::to_string(plan.work_fraction()));
    // One pass of biron_places.yaml's chain over the frames records each node's inputs.
    Node all(s.registry, s.packets, "saccade.features.gist", {}, 1);
    Node gist(s.registry, s.packets, "saccade.features.gist", gist_params(), 1);
    Node boost(s.registry, s.packets, "saccade.classify.adaboost", boost_params(), 3);
    Node vote(s.registry, s.packets, "saccade.filter.majority_vote", vote_params(), 2);
    Node reject(s.registry, s.packets, "saccade.classify.reject", reject_params(), 2);
    Node look(s.registry, s.packets, "saccade.control.active_view", look_params(), 4);
    std::string labels;
    for (int k = 0; k < kTourFrames; ++k) {
      const int64_t t = k;
      all_features.push_back(all.run(frames[320][size_t(k)]));
      used_features.push_back(gist.run(frames[320][size_t(k)]));
      const auto& b = boost.run_all({used_features.back()}, t);
      label.push_back(b[0]);
      confidence.push_back(b[2]);
      labels += (k ? ", " : "") + std::string(b[0].text()->data, b[0].text()->length);
      const auto& v = vote.run_all({label.back(), confidence.back()}, t);
      voted.push_back(v[0]);
      mean_confidence.push_back(v[2]);
      const auto& r = reject.run_all({mean_confidence.back(), voted.back()}, t);
      rejection.push_back(r[2]);
      look.run_all({rejection.back(), state[size_t(k)], people[size_t(k)]}, t);
    }
    benchmark::AddCustomContext("places_frames_recognized", labels);  // adaboost's, one frame
  }

  static constexpr int kTourFrames = 8;
  static constexpr double kTourStepS = 15.0;

  static std::map<std::string, std::string> gist_params() {
    return {{"width", "160"}, {"height", "120"}, {"model", places_model_path}};
  }
  static std::map<std::string, std::string> boost_params() {
    return {{"model", places_model_path}};
  }
  static std::map<std::string, std::string> vote_params() { return {{"windows", "[5, 10, 20]"}}; }
  static std::map<std::string, std::string> reject_params() {
    if (!places_model_is_default) return {{"mode", "threshold"}, {"reject_label", "unknown"}};
    return {{"mode", "perceptron"},
            {"model", SACCADE_SOURCE_DIR "/configs/models/biron_reject.txt"},
            {"reject_label", "unknown"}};
  }
  static std::map<std::string, std::string> look_params() {
    return {{"strategy", "avoid_person"}, {"step_deg", "30"},       {"max_attempts", "3"},
            {"settle_frames", "5"},       {"home_after_s", "3"}};
  }

  // The model file's `used` line: the features the gist node computes for it.
  static std::vector<uint32_t> read_used(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("--model: cannot read '" + path + "'");
    std::string line;
    while (std::getline(in, line)) {
      std::istringstream words(line);
      std::string key;
      size_t count = 0;
      if (!(words >> key) || key != "used" || !(words >> count)) continue;
      std::vector<uint32_t> used(count);
      for (uint32_t& i : used)
        if (!(words >> i)) throw std::runtime_error("--model '" + path + "': short 'used' line");
      return used;
    }
    throw std::runtime_error("--model '" + path + "': no 'used' line (not an adaboost model?)");
  }

  // The truth document's "room" (docs/drivers.md), for the context line.
  static std::string room_of(const host::PacketRef& truth) {
    const std::string_view doc(truth.text()->data, truth.text()->length);
    const std::string_view key = "\"room\":\"";
    const size_t at = doc.find(key);
    if (at == std::string_view::npos) return "?";
    const size_t from = at + key.size();
    return std::string(doc.substr(from, doc.find('"', from) - from));
  }
};

Places& places() {
  static Places p;
  return p;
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

// The trained model on the tour's frames, cycled through (range(0), range(1) as above).
void places_label(benchmark::State& state) {
  state.SetLabel(std::to_string(state.range(0)) + "x" + std::to_string(state.range(0) * 3 / 4) +
                 (state.range(1) ? " selected " + std::to_string(places().used.size())
                                 : std::string(" all 1196")) +
                 ", " + std::to_string(Places::kTourFrames) + " tour frames");
}

std::map<std::string, std::string> places_gist_params(const benchmark::State& state) {
  if (state.range(1)) return Places::gist_params();
  return {{"width", "160"}, {"height", "120"}};
}

void BM_places_gist(benchmark::State& state) {
  Places& p = places();
  Node gist(setup().registry, setup().packets, "saccade.features.gist", places_gist_params(state),
            1);
  const std::vector<host::PacketRef>& frames = p.frames.at(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(gist.run(frames[k++ % frames.size()]).vector());
  places_label(state);
}

void BM_places_adaboost(benchmark::State& state) {
  Places& p = places();
  Node boost(setup().registry, setup().packets, "saccade.classify.adaboost", Places::boost_params(),
             3);
  const std::vector<host::PacketRef>& rows = state.range(1) ? p.used_features : p.all_features;
  size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(boost.run(rows[k++ % rows.size()]).text());
  state.SetLabel(state.range(1) ? std::to_string(p.used.size()) + "-value rows"
                                : std::string("1196-value rows"));
}

void BM_places_gist_adaboost(benchmark::State& state) {
  Places& p = places();
  Node gist(setup().registry, setup().packets, "saccade.features.gist", places_gist_params(state),
            1);
  Node boost(setup().registry, setup().packets, "saccade.classify.adaboost", Places::boost_params(),
             3);
  const std::vector<host::PacketRef>& frames = p.frames.at(int(state.range(0)));
  size_t k = 0;
  for (auto _ : state) {
    const host::PacketRef features = gist.run(frames[k++ % frames.size()]);
    benchmark::DoNotOptimize(boost.run(features).text());
  }
  places_label(state);
}

// The rest of biron_places.yaml's chain, each node alone on the inputs the chain gave it.
void BM_places_vote(benchmark::State& state) {
  Places& p = places();
  Node vote(setup().registry, setup().packets, "saccade.filter.majority_vote",
            Places::vote_params(), 2);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ % p.label.size();
    benchmark::DoNotOptimize(vote.run_all({p.label[i], p.confidence[i]}, int64_t(k))[0].get());
  }
  state.SetLabel("windows 5, 10, 20");
}

void BM_places_reject(benchmark::State& state) {
  Places& p = places();
  Node reject(setup().registry, setup().packets, "saccade.classify.reject",
              Places::reject_params(), 2);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ % p.voted.size();
    benchmark::DoNotOptimize(
        reject.run_all({p.mean_confidence[i], p.voted[i]}, int64_t(k))[2].get());
  }
  state.SetLabel(places_model_is_default ? "perceptron" : "threshold");
}

void BM_places_active_view(benchmark::State& state) {
  Places& p = places();
  Node look(setup().registry, setup().packets, "saccade.control.active_view",
            Places::look_params(), 4);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k++ % p.rejection.size();
    benchmark::DoNotOptimize(
        look.run_all({p.rejection[i], p.state[i], p.people[i]}, int64_t(k))[1].get());
  }
  state.SetLabel("avoid_person");
}

// The whole per-frame chain: gist (selected features) -> adaboost -> majority_vote -> reject ->
// active_view, on the 320x240 frames (biron_places.yaml's camera).
void BM_places_chain(benchmark::State& state) {
  Places& p = places();
  Setup& s = setup();
  Node gist(s.registry, s.packets, "saccade.features.gist", Places::gist_params(), 1);
  Node boost(s.registry, s.packets, "saccade.classify.adaboost", Places::boost_params(), 3);
  Node vote(s.registry, s.packets, "saccade.filter.majority_vote", Places::vote_params(), 2);
  Node reject(s.registry, s.packets, "saccade.classify.reject", Places::reject_params(), 2);
  Node look(s.registry, s.packets, "saccade.control.active_view", Places::look_params(), 4);
  const std::vector<host::PacketRef>& frames = p.frames.at(320);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k % frames.size();
    const int64_t t = int64_t(k++);
    const host::PacketRef features = gist.run(frames[i]);
    const std::vector<host::PacketRef> b = boost.run_all({features}, t);
    const std::vector<host::PacketRef> v = vote.run_all({b[0], b[2]}, t);
    const host::PacketRef rejected = reject.run_all({v[2], v[0]}, t)[2];
    benchmark::DoNotOptimize(look.run_all({rejected, p.state[i], p.people[i]}, t)[1].get());
  }
  state.SetLabel("320x240 selected " + std::to_string(p.used.size()) + ", " +
                 std::to_string(Places::kTourFrames) + " tour frames");
}

BENCHMARK(BM_places_gist)->Apply(frame_args);
BENCHMARK(BM_places_adaboost)->Args({320, 1})->Args({320, 0})->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_places_gist_adaboost)->Apply(frame_args);
BENCHMARK(BM_places_vote)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_places_reject)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_places_active_view)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_places_chain)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_gist)->Apply(frame_args);
BENCHMARK(BM_adaboost)
    ->Args({320, 1})
    ->Args({320, 0})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_gist_adaboost)->Apply(frame_args);

}  // namespace

// Setups first: their models' plans and frames go into the context printed before the
// figures. Defaults of 9 repetitions reported as aggregates (median) come before the command
// line's flags, which override them; --model=PATH (this bench's own flag) picks the place model.
int main(int argc, char** argv) {
  std::vector<char*> args = {argv[0]};
  std::string repetitions = "--benchmark_repetitions=9",
              aggregates = "--benchmark_report_aggregates_only=true";
  args.push_back(repetitions.data());
  args.push_back(aggregates.data());
  const std::string model_flag = "--model=";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind(model_flag, 0) == 0) {
      places_model_path = arg.substr(model_flag.size());
      places_model_is_default = false;
    } else {
      args.push_back(argv[i]);
    }
  }
  try {
    setup();
    places();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saccade_bench_gist: %s\n", e.what());
    return 1;
  }
  int count = int(args.size());
  benchmark::Initialize(&count, args.data());
  if (benchmark::ReportUnrecognizedArguments(count, args.data())) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
