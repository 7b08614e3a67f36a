// Tests of saccade.classify.pca through the plugin ABI against scikit-learn's PCA (run by
// /usr/bin/python3): trained through the extension on correlated Gaussian samples (more samples
// than dimensions, and fewer), the saved FileStorage model read back by cv2 gives sklearn's
// mean, components (up to sign) and explained variances, and the node's projections are
// sklearn's transform (up to the same signs); a gray image is its pixels flattened row by row;
// rows with objects; save -> load; bad inputs, params and model files.
#include <saccade/test/harness.hpp>

#include <iomanip>
#include <sstream>

using namespace saccade::test;

namespace {
const char* kId = "saccade.classify.pca";

std::string text_of_file(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const saccade_ext_state_t* state_of(NodeInstance& node) {
  const saccade_node_t* raw = node.raw();
  return static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
}

// The train extension with the features input (port 0) and nothing else.
void train(NodeInstance& node, Harness& h, const std::vector<std::vector<float>>& samples) {
  const saccade_node_t* raw = node.raw();
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  REQUIRE(ext);
  const char* names[] = {"any", "other"};
  REQUIRE(ext->begin(raw, names, 2, uint32_t(samples.size())) == SACCADE_OK);
  for (size_t i = 0; i < samples.size(); ++i) {
    PacketRef v = h.vector(samples[i]);
    const saccade_packet_t* packets[] = {v.get()};
    const saccade_input_t inputs[3] = {{1, packets}, {0, nullptr}, {0, nullptr}};
    REQUIRE(ext->add(raw, inputs, 3, uint32_t(i % 2)) == SACCADE_OK);
  }
  REQUIRE_MESSAGE(ext->fit(raw) == SACCADE_OK, node.last_error());
}

// n samples of d correlated values: a random mixing of independent Gaussians of decreasing
// spread, plus an offset.
std::vector<std::vector<float>> correlated(int n, int d, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<std::vector<double>> mix(static_cast<size_t>(d), std::vector<double>(static_cast<size_t>(d)));
  for (auto& row : mix)
    for (double& v : row) v = gauss(rng);
  std::vector<std::vector<float>> out;
  for (int i = 0; i < n; ++i) {
    std::vector<double> z(static_cast<size_t>(d));
    for (int j = 0; j < d; ++j) z[size_t(j)] = gauss(rng) * 4.0 / (1.0 + j);
    std::vector<float> x(static_cast<size_t>(d));
    for (int a = 0; a < d; ++a) {
      double s = 3.0 + a;
      for (int b = 0; b < d; ++b) s += mix[size_t(a)][size_t(b)] * z[size_t(b)];
      x[size_t(a)] = float(s);
    }
    out.push_back(std::move(x));
  }
  return out;
}

void write_rows(const fs::path& file, const std::vector<std::vector<float>>& rows) {
  std::ofstream out(file);
  char v[32];
  for (const auto& r : rows) {
    for (size_t j = 0; j < r.size(); ++j) {
      std::snprintf(v, sizeof v, "%.17g", double(r[j]));  // the float exactly
      out << (j ? "," : "") << v;
    }
    out << "\n";
  }
  REQUIRE(out.good());
}

// sklearn's PCA on train.csv against the saved model and the node's projections of test.csv
// (projected.csv); prints the largest deviations.
const char* kReference = R"(
import cv2, numpy as np
from sklearn.decomposition import PCA
import sys
k = int(sys.argv[1]) if len(sys.argv) > 1 else 0
x = np.loadtxt('train.csv', delimiter=',', ndmin=2)
t = np.loadtxt('test.csv', delimiter=',', ndmin=2)
ours = np.loadtxt('projected.csv', delimiter=',', ndmin=2)
fs = cv2.FileStorage('model.yml', cv2.FILE_STORAGE_READ)
assert fs.getNode('format').string() == 'saccade_pca'
mean = fs.getNode('mean').mat()[0]
w = fs.getNode('eigenvectors').mat()
var = fs.getNode('variances').mat()[0]
k = w.shape[0]
ref = PCA(n_components=k, svd_solver='full').fit(x)
signs = np.sign(np.sum(w * ref.components_, axis=1))
print('mean', np.max(np.abs(mean - ref.mean_)))
print('components', np.max(np.abs(w - signs[:, None] * ref.components_)))
print('variances', np.max(np.abs(var - ref.explained_variance_) / ref.explained_variance_))
proj = ref.transform(t) * signs[None, :]
print('projection', np.max(np.abs(ours - proj)) / np.max(np.abs(proj)))
print('count', k)
print('dimension', w.shape[1])
print('samples', int(fs.getNode('samples').real()))
)";

std::map<std::string, double> figures(const std::string& output) {
  std::map<std::string, double> out;
  std::istringstream in(output);
  for (std::string key; in >> key;) {
    double v = 0;
    in >> v;
    out[key] = v;
  }
  return out;
}

// Trains on `samples`, projects `test` through a node that loaded the saved model, and compares
// with scikit-learn.
void check_against_sklearn(const std::string& name, int components,
                           const std::vector<std::vector<float>>& samples,
                           const std::vector<std::vector<float>>& test) {
  Harness h;
  const fs::path dir = scratch_dir(name);
  auto node = h.create(kId, {{"components", std::to_string(components)}});
  train(*node, h, samples);
  REQUIRE(state_of(*node)->save(node->raw(), (dir / "model.yml").string().c_str()) == SACCADE_OK);
  node->start();
  auto loaded = h.make(kId, {{"model", (dir / "model.yml").string()},
                             {"components", std::to_string(components)}});
  std::vector<std::vector<float>> projected;
  for (const auto& x : test) {
    const auto a = h.run(*node, {h.vector(x), PacketRef(), PacketRef()});
    const auto b = h.run(*loaded, {h.vector(x), PacketRef(), PacketRef()});
    CHECK(values_of(a[0]) == values_of(b[0]));  // the model as saved is the model trained
    projected.push_back(values_of(b[0]));
  }
  const size_t k = projected[0].size();
  CHECK(names_of(h.run(*loaded, {h.vector(test[0]), PacketRef(), PacketRef()})[0]).back() ==
        "pc" + std::to_string(k));
  write_rows(dir / "train.csv", samples);
  write_rows(dir / "test.csv", test);
  write_rows(dir / "projected.csv", projected);
  const auto f = figures(run_python(dir, kReference));
  MESSAGE(name << ": mean " << f.at("mean") << ", components " << f.at("components")
               << ", variances (relative) " << f.at("variances") << ", projections (relative) "
               << f.at("projection"));
  CHECK(f.at("count") == double(k));
  CHECK(f.at("samples") == double(samples.size()));
  CHECK(f.at("mean") < 1e-12);
  CHECK(f.at("components") < 1e-10);
  CHECK(f.at("variances") < 1e-10);
  CHECK(f.at("projection") < 1e-6);  // float outputs
}
}  // namespace

TEST_CASE("pca node: trained = scikit-learn's PCA (more samples than dimensions)") {
  check_against_sklearn("pca_tall", 4, correlated(300, 12, 3), correlated(20, 12, 4));
}

TEST_CASE("pca node: trained = scikit-learn's PCA (fewer samples than dimensions; K = 0: all)") {
  // 15 samples of 40 values: the Gram-matrix path, min(n - 1, D) = 14 components.
  check_against_sklearn("pca_wide", 0, correlated(15, 40, 5), correlated(5, 40, 6));
}

TEST_CASE("pca node: images are their pixels row by row; rows with objects; hand-computed") {
  Harness h;
  const fs::path dir = scratch_dir("pca_image");
  // A hand-written model of 6 values (a 3x2 image): mean 1, components e1 and (e2 + e3)/sqrt 2.
  const double r = 1 / std::sqrt(2.0);
  std::ostringstream model;
  model << "%YAML:1.0\n---\nformat: saccade_pca\nversion: 1\ndimension: 6\ncomponents: 2\n"
        << "samples: 10\nmean: !!opencv-matrix\n   rows: 1\n   cols: 6\n   dt: d\n"
        << "   data: [ 1., 1., 1., 1., 1., 1. ]\neigenvectors: !!opencv-matrix\n   rows: 2\n"
        << "   cols: 6\n   dt: d\n   data: [ 1., 0., 0., 0., 0., 0., 0., " << std::setprecision(17)
        << r << ", " << r << ", 0., 0., 0. ]\nvariances: !!opencv-matrix\n   rows: 1\n"
        << "   cols: 2\n   dt: d\n   data: [ 4., 1. ]\n";
  write_text(dir / "model.yml", model.str());
  auto node = h.make(kId, {{"model", (dir / "model.yml").string()}, {"components", "0"}});
  // Pixels 5 1 3 / 9 9 9: x - 1 = (4, 0, 2, 8, 8, 8): pc1 = 4, pc2 = 2 / sqrt 2.
  cv::Mat im = (cv::Mat_<uint8_t>(2, 3) << 5, 1, 3, 9, 9, 9);
  auto out = h.run(*node, {PacketRef(), h.image(im, SACCADE_PIXEL_GRAY8, 8), PacketRef()});
  auto v = values_of(out[0]);
  REQUIRE(v.size() == 2);
  CHECK(v[0] == doctest::Approx(4.0));
  CHECK(v[1] == doctest::Approx(std::sqrt(2.0)));
  CHECK(names_of(out[0]) == std::vector<std::string>{"pc1", "pc2"});
  // The same values as a vector, and as GRAY32F.
  CHECK(values_of(h.run(*node, {h.vector({5, 1, 3, 9, 9, 9}), PacketRef(), PacketRef()})[0]) == v);
  cv::Mat f;
  im.convertTo(f, CV_32F);
  CHECK(values_of(h.run(*node, {PacketRef(), h.image(f, SACCADE_PIXEL_GRAY32F), PacketRef()})[0]) == v);
  // Two crops stacked vertically with two objects: rows of 6 values each.
  cv::Mat two = (cv::Mat_<uint8_t>(4, 3) << 5, 1, 3, 9, 9, 9, 1, 1, 1, 1, 1, 1);
  out = h.run(*node, {PacketRef(), h.image(two, SACCADE_PIXEL_GRAY8),
                      h.objects({{"a", 0, 0, 1, 1}, {"b", 0, 0, 1, 1}})});
  v = values_of(out[0]);
  REQUIRE(v.size() == 4);
  CHECK(v[0] == doctest::Approx(4.0));
  CHECK(v[2] == 0.0f);
  CHECK(v[3] == 0.0f);
  // components 1: the first only.
  auto first = h.make(kId, {{"model", (dir / "model.yml").string()}, {"components", "1"}});
  CHECK(values_of(h.run(*first, {h.vector({5, 1, 3, 9, 9, 9}), PacketRef(), PacketRef()})[0]) ==
        std::vector<float>{4.0f});
  // save writes what load reads.
  REQUIRE(state_of(*node)->save(node->raw(), (dir / "copy.yml").string().c_str()) == SACCADE_OK);
  auto copy = h.make(kId, {{"model", (dir / "copy.yml").string()}, {"components", "0"}});
  CHECK(values_of(h.run(*copy, {h.vector({5, 1, 3, 9, 9, 9}), PacketRef(), PacketRef()})[0]) ==
        values_of(h.run(*node, {h.vector({5, 1, 3, 9, 9, 9}), PacketRef(), PacketRef()})[0]));
  CHECK(contains(text_of_file(dir / "copy.yml"), "format: saccade_pca"));

  // Bad inputs.
  auto fails = [&](const std::vector<PacketRef>& in, const std::string& expected) {
    try {
      h.run(*node, in);
      FAIL("accepted: " << expected);
    } catch (const saccade::host::NodeError& e) {
      CHECK_MESSAGE(contains(e.what(), expected), e.what());
    }
  };
  fails({h.vector({1, 2, 3}), PacketRef(), PacketRef()},
        "input 'features': 3 values for 1 row(s); the model projects 6 per row");
  fails({PacketRef(), h.image(cv::Mat(4, 4, CV_8UC1, cv::Scalar(1)), SACCADE_PIXEL_GRAY8), PacketRef()},
        "the image is 4x4");
  fails({h.vector({1, 2, 3, 4, 5, 6}), h.image(im, SACCADE_PIXEL_GRAY8), PacketRef()},
        "both inputs 'features' and 'image'");
  fails({PacketRef(), PacketRef(), PacketRef()}, "no packet on 'features' or 'image'");
  fails({PacketRef(), h.image(cv::Mat(2, 3, CV_8UC3), SACCADE_PIXEL_BGR8), PacketRef()},
        "input 'image': pixel format BGR8 is not accepted");
}

TEST_CASE("pca node: bad params, sessions and model files are refused with what was wrong") {
  Harness h;
  const fs::path dir = scratch_dir("pca_errors");
  auto untrained = h.create(kId, {{"components", "5"}});
  try {
    untrained->start();
    h.run(*untrained, {h.vector({1, 2}), PacketRef(), PacketRef()});
    FAIL("an untrained node projected");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "no model: give param 'model'"));
  }
  untrained->stop();
  // 4 samples span at most 3 dimensions.
  const saccade_node_t* raw = untrained->raw();
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  const char* names[] = {"a", "b"};
  REQUIRE(ext->begin(raw, names, 2, 0) == SACCADE_OK);
  for (int i = 0; i < 4; ++i) {
    PacketRef v = h.vector({float(i), float(i * i), 1, 2, 3, 4, 5, 6});
    const saccade_packet_t* p[] = {v.get()};
    const saccade_input_t in[3] = {{1, p}, {0, nullptr}, {0, nullptr}};
    REQUIRE(ext->add(raw, in, 3, 0) == SACCADE_OK);
  }
  PacketRef short_v = h.vector({1, 2});
  const saccade_packet_t* ps[] = {short_v.get()};
  const saccade_input_t ins[3] = {{1, ps}, {0, nullptr}, {0, nullptr}};
  CHECK(ext->add(raw, ins, 3, 0) == SACCADE_ERROR_BAD_INPUT);
  CHECK(contains(untrained->last_error(), "input 'features': 2 values, the first sample had 8"));
  CHECK(ext->fit(raw) == SACCADE_ERROR_INVALID_ARGUMENT);
  CHECK(contains(untrained->last_error(), "param 'components' 5 is more than the 3 components"));
  CHECK(state_of(*untrained)->save(raw, (dir / "x.yml").string().c_str()) == SACCADE_ERROR_INVALID_ARGUMENT);

  CHECK(contains(h.create_error(kId, {{"model", (dir / "none.yml").string()}}),
                 "param 'model': cannot read the model file"));
  write_text(dir / "other.yml", "%YAML:1.0\n---\nformat: something_else\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "other.yml").string()}}),
                 "not a PCA model (expected 'format: saccade_pca')"));
  write_text(dir / "short.yml",
             "%YAML:1.0\n---\nformat: saccade_pca\nversion: 1\ndimension: 3\ncomponents: 1\n"
             "mean: !!opencv-matrix\n   rows: 1\n   cols: 2\n   dt: d\n   data: [ 1., 1. ]\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "short.yml").string()}}),
                 "'mean' must be a 1x3 matrix of doubles"));
  write_text(dir / "garbage.yml", "\x01\x02 not yaml: [ {");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "garbage.yml").string()}}), "garbage.yml"));
  CHECK(state_of(*untrained)->load(raw, (dir / "other.yml").string().c_str()) == SACCADE_ERROR_BAD_INPUT);
}
