// The state and train extensions end to end through the host: NodeInstance's calls into the
// C++ layer's adapters of the test nearest-centroid node (train_plugin.cpp), against centroids
// and distances computed by hand, the save → load round trip, and every error message.
#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace saccade::host;

namespace {

std::shared_ptr<Library> library() {
  static std::shared_ptr<Library> lib = Library::open(SACCADE_TRAIN_TEST_PLUGIN);
  return lib;
}

std::shared_ptr<const NodeInfo> info(const std::string& id) {
  for (const auto* d : library()->descriptors())
    if (id == d->id) {
      auto n = std::make_shared<NodeInfo>();
      n->descriptor = d;
      n->library = library();
      return n;
    }
  FAIL("no node " << id);
  return nullptr;
}

struct Fixture {
  std::shared_ptr<PacketFactory> packets = std::make_shared<PacketFactory>();
  std::vector<std::pair<double, std::string>> progress;

  std::unique_ptr<NodeInstance> make(const std::string& id, const std::string& model = "") {
    auto n = info(id);
    ParamValues values(*n->descriptor);
    if (!model.empty()) REQUIRE(values.set("model", model) == "");
    InstanceOptions options;
    options.name = "classifier";
    options.progress = [this](double f, const std::string& m) { progress.emplace_back(f, m); };
    return std::make_unique<NodeInstance>(n, values.c_values(), packets, options);
  }
  std::vector<std::vector<PacketRef>> vector_input(std::vector<float> values) {
    PacketRef p = packets->vector(1u << 30, uint32_t(values.size()), false);
    std::memcpy(p.vector()->data, values.data(), values.size() * sizeof(float));
    std::vector<std::vector<PacketRef>> in(1);
    in[0].push_back(std::move(p));
    return in;
  }
  std::vector<float> scores(NodeInstance& node, std::vector<float> x) {
    NodeInstance::Result r = node.process(vector_input(std::move(x)), 0);
    REQUIRE(r.outputs.size() == 1);
    REQUIRE(r.outputs[0]);
    const saccade_vector_t* v = r.outputs[0].vector();
    return std::vector<float>(v->data, v->data + v->count);
  }
  // a: (0,0) (2,0) -> centroid (1,0); b: (4,4) (6,4) -> centroid (5,4).
  void train_two_classes(NodeInstance& node) {
    node.train_begin({"a", "b"}, 4);
    node.train_add(vector_input({0, 0}), 0);
    node.train_add(vector_input({4, 4}), 1);
    node.train_add(vector_input({2, 0}), 0);
    node.train_add(vector_input({6, 4}), 1);
    node.train_fit();
  }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const NodeError& e) {
    return e.what();
  }
  return "(no error)";
}

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("saccade_train_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

}  // namespace

TEST_CASE("the C++ layer offers state and train for a node defining the methods") {
  Fixture f;
  auto node = f.make("test.train.nearest_centroid");
  const saccade_ext_state_t* state = node->state_extension();
  const saccade_ext_train_t* train = node->train_extension();
  REQUIRE(state);
  REQUIRE(train);
  CHECK(std::string(state->model_param) == "model");
  CHECK(train->flags == 0);  // learns in fit, not incrementally
  CHECK(node->raw()->get_extension(node->raw(), "saccade.ext.nothing/1") == nullptr);

  auto plain = f.make("test.train.image_stats");
  CHECK(plain->state_extension() == nullptr);
  CHECK(plain->train_extension() == nullptr);
}

TEST_CASE("fit gives the class means; process the negative distances to them") {
  Fixture f;
  auto node = f.make("test.train.nearest_centroid");
  f.train_two_classes(*node);
  node->start();
  // (1,1): distance 1 to (1,0), sqrt(16 + 9) = 5 to (5,4).
  const std::vector<float> s = f.scores(*node, {1, 1});
  REQUIRE(s.size() == 2);
  CHECK(s[0] == doctest::Approx(-1.0));
  CHECK(s[1] == doctest::Approx(-5.0));
  NodeInstance::Result r = node->process(f.vector_input({5, 5}), 0);
  const saccade_vector_t* v = r.outputs[0].vector();
  REQUIRE(v->names);
  CHECK(std::string(v->names) == "a");
  CHECK(std::string(v->names + SACCADE_NAME_SIZE) == "b");
  CHECK(v->data[1] == doctest::Approx(-1.0));  // (5,5) to (5,4)
  // The fit reported its progress through the host.
  REQUIRE_FALSE(f.progress.empty());
  CHECK(f.progress.back().first == 1.0);
  CHECK(f.progress.back().second == "centroids computed");
}

TEST_CASE("save then load (by the extension and by the model param) gives the same outputs") {
  Fixture f;
  auto trained = f.make("test.train.nearest_centroid");
  f.train_two_classes(*trained);
  const fs::path model = temp_file("model.txt");
  trained->save_model(model.string());
  trained->start();

  auto loaded = f.make("test.train.nearest_centroid");
  loaded->load_model(model.string());
  loaded->start();
  auto by_param = f.make("test.train.nearest_centroid", model.string());
  by_param->start();
  for (const std::vector<float>& x : std::vector<std::vector<float>>{
           {1, 1}, {0.3f, -7.25f}, {1e6f, 3}, {5, 4}}) {
    const auto expected = f.scores(*trained, x);
    CHECK(f.scores(*loaded, x) == expected);
    CHECK(f.scores(*by_param, x) == expected);
  }
}

TEST_CASE("errors name the call, the node and what was wrong") {
  Fixture f;
  auto node = f.make("test.train.nearest_centroid");

  CHECK(error_of([&] { node->save_model(temp_file("never.txt").string()); }) ==
        "classifier: save failed: save: no model to save yet");

  node->train_begin({"a", "b"}, 0);
  node->train_add(f.vector_input({0, 0}), 0);
  CHECK(error_of([&] { node->train_add(f.vector_input({1, 2, 3}), 1); }) ==
        "classifier: add failed: input 'features': 3 values, expected 2");
  CHECK(error_of([&] { node->train_add(f.vector_input({1, 2}), 2); }) ==
        "classifier: add failed: train add: label 2 is not below the 2 classes given to begin");
  CHECK(error_of([&] { node->train_fit(); }) ==
        "classifier: fit failed: fit: class 'b' has no samples");
  CHECK(error_of([&] { node->train_begin({"only"}, 0); }) ==
        "classifier: begin failed: train begin: need at least 2 classes, got 1");

  // A file that is not a model: refused, and the previous model stays in use.
  f.train_two_classes(*node);
  const fs::path bogus = temp_file("bogus.txt");
  std::ofstream(bogus) << "not a model\n";
  CHECK(error_of([&] { node->load_model(bogus.string()); }) ==
        "classifier: load failed: load: '" + bogus.string() +
            "' is not a saccade-test-nearest-centroid 1 model");
  CHECK(error_of([&] { node->load_model("/nonexistent/model.txt"); }) ==
        "classifier: load failed: load: cannot read '/nonexistent/model.txt'");
  node->start();
  CHECK(f.scores(*node, {1, 1})[0] == doctest::Approx(-1.0));

  // A node without the extensions.
  auto plain = f.make("test.train.image_stats");
  try {
    plain->train_begin({"a", "b"}, 0);
    FAIL("train_begin on a node without the extension");
  } catch (const NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_UNSUPPORTED);
    CHECK(std::string(e.what()) ==
          "classifier: node 'test.train.image_stats' does not offer saccade.ext.train/1 "
          "(training)");
  }
  CHECK(error_of([&] { plain->save_model("x"); }) ==
        "classifier: node 'test.train.image_stats' does not offer saccade.ext.state/1 (saving a "
        "model)");
}
