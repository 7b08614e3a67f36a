// saccade.features.haar and saccade.classify.adaboost together, through the plugin ABI, as
// BILAS §6 uses them: the classifier trained on every Haar feature of labeled patches, then
// both nodes given the saved model, so that only the used features are computed; the compact
// rows must give exactly the scores of the full rows.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

using namespace saccade::test;

namespace {
// A 40x40 noisy patch with a bright bar, vertical (class 0) or horizontal (class 1).
cv::Mat bar_patch(int cls, std::mt19937& rng) {
  cv::Mat img(40, 40, CV_8UC1);
  cv::randn(img, 120, 30);
  std::uniform_int_distribution<int> at(8, 27), width(4, 8);
  const int p = at(rng), w = width(rng);
  if (cls == 0)
    img(cv::Rect(p, 0, w, 40)).setTo(230);
  else
    img(cv::Rect(0, p, 40, w)).setTo(230);
  return img;
}
}  // namespace

TEST_CASE("haar + adaboost: trained on all features, run on the model's features only") {
  Harness h(SACCADE_TEST_PLUGIN);
  h.registry.add_library(SACCADE_FEATURES_PLUGIN);
  std::mt19937 rng(4);
  cv::setRNGSeed(4);
  auto haar = h.make("saccade.features.haar");
  auto classifier = h.create("saccade.classify.adaboost", {{"rounds", "20"}});
  const saccade_node_t* raw = classifier->raw();
  const auto* train =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  const auto* state =
      static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
  REQUIRE(train);
  REQUIRE(state);
  const char* classes[] = {"vertical", "horizontal"};
  REQUIRE(train->begin(raw, classes, 2, 80) == SACCADE_OK);
  for (int i = 0; i < 80; ++i) {
    const PacketRef features = h.run(*haar, h.image(bar_patch(i % 2, rng), SACCADE_PIXEL_GRAY8))[0];
    const saccade_packet_t* packets[] = {features.get()};
    const saccade_input_t inputs[2] = {{1, packets}, {0, nullptr}};
    REQUIRE(train->add(raw, inputs, 2, uint32_t(i % 2)) == SACCADE_OK);
  }
  REQUIRE(train->fit(raw) == SACCADE_OK);
  const fs::path dir = scratch_dir("haar_adaboost");
  const std::string model = (dir / "model.txt").string();
  REQUIRE(state->save(raw, model.c_str()) == SACCADE_OK);
  classifier->start();

  auto haar_used = h.make("saccade.features.haar", {{"model", model}});
  auto classifier_used = h.make("saccade.classify.adaboost", {{"model", model}});
  // Five regions of a scene: bars of both kinds pasted on noise.
  cv::Mat scene(120, 300, CV_8UC1);
  cv::randn(scene, 120, 30);
  std::vector<Harness::Box> regions;
  std::vector<int> truth;
  for (int k = 0; k < 5; ++k) {
    const int cls = k % 2;
    bar_patch(cls, rng).copyTo(scene(cv::Rect(10 + 58 * k, 40, 40, 40)));
    regions.push_back({"focus", float(10 + 58 * k), 40.0f, 40.0f, 40.0f});
    truth.push_back(cls);
  }
  const PacketRef image = h.image(scene, SACCADE_PIXEL_GRAY8);
  const PacketRef objects = h.objects(regions);
  const PacketRef full = h.run(*haar, {image, objects})[0];
  const PacketRef compact = h.run(*haar_used, {image, objects})[0];
  CHECK(values_of(full).size() == 5 * 10344);
  CHECK(values_of(compact).size() <= 5 * 20);  // one feature per round at most (class 0 mirrors 1)
  const auto a = h.run(*classifier, {full, objects});
  const auto b = h.run(*classifier_used, {compact, objects});
  CHECK(values_of(a[1]) == values_of(b[1]));
  CHECK(values_of(a[2]) == values_of(b[2]));
  const saccade_objects_t& labeled = *b[3].objects();
  REQUIRE(labeled.count == 5);
  for (uint32_t k = 0; k < 5; ++k) {
    CAPTURE(k);
    CHECK(std::string(labeled.items[k].label) == classes[truth[k]]);
    CHECK(labeled.items[k].score > 0.0f);
  }
  const double us = cpu_us_per_call([&](int) {
    const PacketRef f = h.run(*haar_used, {image, objects})[0];
    h.run(*classifier_used, {f, objects});
  });
  MESSAGE("5 regions, " << values_of(compact).size() / 5
                        << " used features: haar + adaboost " << us << " us per call");
}
