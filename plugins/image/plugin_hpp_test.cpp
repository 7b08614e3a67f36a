// Tests of the C++ authoring layer (sdk/include/saccade/plugin.hpp) and the cv::Mat views
// (opencv.hpp), through the real ABI: the probe library built from plugin_hpp_probe.cpp and the
// saccade_image library are loaded with saccade::host::Library like any plugin.
#include <saccade/plugin.hpp>
#include <saccade/test/harness.hpp>

#include <cmath>
#include <cstring>
#include <functional>

using namespace saccade::test;
using saccade::host::Library;
using saccade::host::NodeError;

namespace {
const char* kProbe = "org.saccade.test.probe";

std::string error_of(const std::function<void()>& f, saccade_status_t* status = nullptr) {
  try {
    f();
  } catch (const NodeError& e) {
    if (status) *status = e.status();
    return e.what();
  }
  FAIL("expected a NodeError");
  return "";
}
}  // namespace

TEST_CASE("plugin.hpp: the macro's descriptors pass the host's checks, with every field set") {
  for (const char* path : {SACCADE_SDK_PROBE_PLUGIN, SACCADE_TEST_PLUGIN}) {
    CAPTURE(path);
    auto lib = Library::open(path);
    CHECK(lib->entry().struct_size == sizeof(saccade_entry_t));
    CHECK(lib->entry().abi_version.major == SACCADE_ABI_MAJOR);
    CHECK(lib->factory().struct_size == sizeof(saccade_node_factory_t));
    REQUIRE(!lib->descriptors().empty());
    for (const saccade_node_descriptor_t* d : lib->descriptors()) {
      CAPTURE(d->id);
      CHECK(saccade::host::check_descriptor(*d).empty());
      CHECK(d->struct_size == sizeof(saccade_node_descriptor_t));
      for (uint32_t k = 0; k < d->port_count; ++k)
        CHECK(d->ports[k]->struct_size == sizeof(saccade_port_desc_t));
      for (uint32_t k = 0; k < d->param_count; ++k) {
        CHECK(d->params[k]->struct_size == sizeof(saccade_param_desc_t));
        CHECK(std::strlen(d->params[k]->doc) > 0);
      }
    }
  }
  auto lib = Library::open(SACCADE_TEST_PLUGIN);
  CHECK(std::string(lib->entry().library_name) == "saccade-image");
  CHECK(lib->descriptors().size() == 5);
}

TEST_CASE("plugin.hpp: description data reaches the C descriptor unchanged") {
  auto lib = Library::open(SACCADE_SDK_PROBE_PLUGIN);
  REQUIRE(lib->descriptors().size() == 2);
  const saccade_node_descriptor_t& d = *lib->descriptors()[0];
  CHECK(std::string(d.id) == kProbe);
  CHECK(std::string(d.version) == "1.2.3");
  CHECK(d.kind == SACCADE_KIND_FILTER);
  CHECK(d.flags == SACCADE_NODE_DETERMINISTIC);
  CHECK(d.paper == nullptr);  // none given
  REQUIRE(d.tag_count == 2);
  CHECK(std::string(d.tags[1]) == "sdk");
  REQUIRE(d.port_count == 5);
  CHECK(d.ports[0]->direction == SACCADE_PORT_INPUT);
  CHECK(d.ports[0]->flags == SACCADE_PORT_OPTIONAL);
  REQUIRE(d.ports[0]->format_count == 1);
  CHECK(d.ports[0]->formats[0] == SACCADE_PIXEL_GRAY8);
  CHECK(d.ports[2]->direction == SACCADE_PORT_OUTPUT);
  CHECK(std::string(d.ports[2]->type) == SACCADE_TYPE_VECTOR);
  CHECK(d.ports[2]->format_count == 0);

  REQUIRE(d.param_count == 9);
  const saccade_param_desc_t& gain = *d.params[4];
  CHECK(std::string(gain.name) == "gain");
  CHECK(gain.type == SACCADE_PARAM_FLOAT);
  CHECK(gain.default_value.f == 0.5);
  CHECK(gain.flags == (SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX));
  CHECK(gain.max == 1.0);
  CHECK(gain.step == doctest::Approx(0.1));
  CHECK(std::string(gain.unit) == "m");
  const saccade_param_desc_t& weights = *d.params[6];
  CHECK(weights.default_value.count == 2);
  CHECK(weights.default_value.list[1] == 2.0);
  CHECK(weights.list_min_count == 1);
  CHECK(weights.list_max_count == 4);
  const saccade_param_desc_t& color = *d.params[8];
  CHECK(color.enum_count == 3);
  CHECK(color.default_value.i == 1);
  CHECK(std::string(color.enum_labels[2]) == "blue");
}

TEST_CASE("plugin.hpp: typed param accessors read what the host passed") {
  Harness h(SACCADE_SDK_PROBE_PLUGIN);
  auto node = h.make(kProbe, {{"count", "7"},
                              {"gain", "0.25"},
                              {"label", "kitchen"},
                              {"weights", "[3, 4.5, 6]"},
                              {"color", "blue"},
                              {"model", "/tmp/model.yml"}});
  auto out = node->process({}, 0).outputs;
  const std::vector<float> v = values_of(out[0]);
  // flag, count, gain, color index, weights..., image packets, audio packets, audio frames
  const std::vector<float> expected = {1, 7, 0.25f, 2, 3, 4.5f, 6, 0, 0, 0};
  CHECK(v == expected);
  REQUIRE(out[1].text());
  CHECK(std::string(out[1].text()->data) == "kitchen|blue|/tmp/model.yml");
  CHECK(!out[2]);  // optional image absent: nothing forwarded

  bool logged = false;
  for (const auto& line : h.logs)
    logged = logged || line == std::to_string(SACCADE_LOG_INFO) + ":probe created with label kitchen";
  CHECK(logged);
}

TEST_CASE("plugin.hpp: a cross-param rule thrown from the constructor fails create with it") {
  Harness h(SACCADE_SDK_PROBE_PLUGIN);
  const std::string m = error_of([&] { h.make(kProbe, {{"flag", "false"}}); });
  CHECK(contains(m, "param 'count' must be 0 when 'flag' is false"));
  CHECK_NOTHROW(h.make(kProbe, {{"flag", "false"}, {"count", "0"}}));
}

TEST_CASE("plugin.hpp: exceptions become statuses with their message, at every call") {
  Harness h(SACCADE_SDK_PROBE_PLUGIN);
  const struct {
    const char* fail;
    saccade_status_t status;
    const char* message;
  } cases[] = {
      {"invalid_argument", SACCADE_ERROR_INVALID_ARGUMENT, "bad argument in "},
      {"saccade_error", SACCADE_ERROR_DEVICE, "device gone in "},
      {"runtime_error", SACCADE_ERROR_INTERNAL, "oops in "},
      {"bad_alloc", SACCADE_ERROR_OUT_OF_MEMORY, "out of memory"},
      {"unknown", SACCADE_ERROR_INTERNAL, "unknown exception"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.fail);
    const std::string detail = std::string(c.message).back() == ' ' ? "process" : "";
    saccade_status_t status = 0;
    // process: the status is the exception's; the instance stays usable.
    auto node = h.make(kProbe, {{"fail", c.fail}, {"where", "process"}});
    std::string m = error_of([&] { node->process({}, 0); }, &status);
    CHECK(status == c.status);
    CHECK(contains(m, std::string(c.message) + detail));
    node->reset();
    // create: no instance, the message comes through.
    m = error_of([&] { h.make(kProbe, {{"fail", c.fail}, {"where", "create"}}); });
    CHECK(contains(m, c.message));
    // start, reset, stop.
    for (const char* where : {"reset", "stop"}) {
      CAPTURE(where);
      auto n = h.make(kProbe, {{"fail", c.fail}, {"where", where}});
      m = error_of(
          [&] {
            if (std::string(where) == "reset") n->reset(); else n->stop();
          },
          &status);
      CHECK(status == c.status);
    }
    m = error_of([&] { h.make(kProbe, {{"fail", c.fail}, {"where", "start"}}); }, &status);
    CHECK(status == c.status);
  }
}

TEST_CASE("plugin.hpp: author mistakes are reported as internal errors naming the culprit") {
  Harness h(SACCADE_SDK_PROBE_PLUGIN);
  std::string m = error_of([&] { h.make(kProbe, {{"fail", "wrong_accessor"}}); });
  CHECK(contains(m, "reads param 'gain' with get_int, which does not match its declared type"));

  auto node = h.make(kProbe, {{"fail", "unknown_port"}});
  saccade_status_t status = 0;
  m = error_of([&] { node->process({}, 0); }, &status);
  CHECK(status == SACCADE_ERROR_INTERNAL);
  CHECK(contains(m, "has no input port 'nope' (inputs: image, audio)"));
}

TEST_CASE("plugin.hpp: inputs by name and index, window packets, format checks, forwarding") {
  Harness h(SACCADE_SDK_PROBE_PLUGIN);
  auto node = h.make(kProbe);
  PacketRef image = h.image(cv::Mat(2, 3, CV_8UC1, cv::Scalar(9)), SACCADE_PIXEL_GRAY8);
  std::vector<PacketRef> audio = {h.packets->audio(1, 16000, 1, 160),
                                  h.packets->audio(1, 16000, 1, 100),
                                  h.packets->audio(1, 16000, 1, 50)};
  auto out = node->process({{image}, audio}, 0).outputs;
  const std::vector<float> v = values_of(out[0]);
  CHECK(v[v.size() - 3] == 1);    // image packets
  CHECK(v[v.size() - 2] == 3);    // audio packets in the window
  CHECK(v[v.size() - 1] == 310);  // their frames
  CHECK(out[2].get() == image.get());  // forwarded, not copied

  PacketRef wrong = h.image(cv::Mat(2, 3, CV_16UC1), SACCADE_PIXEL_GRAY16);
  saccade_status_t status = 0;
  std::string m = error_of([&] { node->process({{wrong}}, 0); }, &status);
  CHECK(status == SACCADE_ERROR_BAD_INPUT);
  CHECK(contains(m, "input 'image': pixel format GRAY16 is not accepted (GRAY8)"));

  // An informational status passes through.
  auto quiet = h.make(kProbe, {{"count", "0"}});
  CHECK(quiet->process({}, 0).status == SACCADE_NO_OUTPUT);
}

TEST_CASE("plugin.hpp: Retained keeps a packet across calls and releases it") {
  Harness h(SACCADE_SDK_PROBE_PLUGIN);
  {
    auto node = h.make("org.saccade.test.keeper");
    PacketRef a = h.image(cv::Mat(2, 2, CV_8UC1, cv::Scalar(1)), SACCADE_PIXEL_GRAY8);
    PacketRef b = h.image(cv::Mat(2, 2, CV_8UC1, cv::Scalar(2)), SACCADE_PIXEL_GRAY8);
    const saccade_packet_t* first = a.get();
    CHECK(!h.run(*node, a)[0]);
    a = PacketRef();  // only the node holds it now
    CHECK(h.packets->total_stats().live == 2);
    CHECK(h.run(*node, b)[0].get() == first);
    node->reset();  // drops the kept packet
    CHECK(h.packets->total_stats().live == 1);
    CHECK(!h.run(*node, b)[0]);
  }
  CHECK(h.packets->total_stats().live == 0);  // destroy released everything
}

TEST_CASE("plugin.hpp: init/deinit are refcounted; unknown factory and node ids are refused") {
  auto lib = Library::open(SACCADE_SDK_PROBE_PLUGIN);
  const saccade_entry_t& e = lib->entry();
  CHECK(e.get_factory("saccade.factory.other/1") == nullptr);
  CHECK(e.init("again"));
  e.deinit();
  CHECK(e.get_factory(SACCADE_NODE_FACTORY_ID) == &lib->factory());  // still initialized once

  static std::string last;
  saccade_host_t host{};
  host.struct_size = sizeof host;
  host.set_error = [](const saccade_host_t*, const char* m) { last = m; };
  const saccade_node_factory_t& f = lib->factory();
  CHECK(f.create(&f, "org.saccade.test.nope", &host, nullptr, 0) == nullptr);
  CHECK(last == "this library has no node 'org.saccade.test.nope'");
  CHECK(f.descriptor(&f, 2) == nullptr);
  // A wrong number of param values is refused, not read out of bounds.
  CHECK(f.create(&f, kProbe, &host, nullptr, 0) == nullptr);
  CHECK(contains(last, "expected 9 param values, got 0"));
}

TEST_CASE("opencv.hpp: views share the packet's memory and honour the stride") {
  saccade::host::PacketFactory f;
  PacketRef p = f.image(1, 5, 3, SACCADE_PIXEL_RGB8, 16);
  REQUIRE(p.image()->stride == 16);
  const cv::Mat m = saccade::cv_view(*p.image());
  CHECK(m.data == p.image()->data);
  CHECK(m.step[0] == 16);
  CHECK(m.type() == CV_8UC3);
  CHECK(m.cols == 5);
  CHECK(m.rows == 3);
  p.image()->data[16 * 2 + 3 * 4 + 1] = 77;  // row 2, pixel 4, channel 1
  CHECK(m.at<cv::Vec3b>(2, 4)[1] == 77);

  CHECK(saccade::cv_type(SACCADE_PIXEL_GRAY8) == CV_8UC1);
  CHECK(saccade::cv_type(SACCADE_PIXEL_DEPTH16) == CV_16UC1);
  CHECK(saccade::cv_type(SACCADE_PIXEL_GRAY16) == CV_16UC1);
  CHECK(saccade::cv_type(SACCADE_PIXEL_DEPTH32F) == CV_32FC1);
  CHECK(saccade::cv_type(SACCADE_PIXEL_BGR8) == CV_8UC3);
  CHECK(saccade::pixel_format_of(CV_16UC1, true) == SACCADE_PIXEL_DEPTH16);
  CHECK(saccade::pixel_format_of(CV_32FC1) == SACCADE_PIXEL_GRAY32F);
  try {
    saccade::cv_type(42);
    FAIL("expected an error");
  } catch (const saccade::Error& e) {
    CHECK(e.status() == SACCADE_ERROR_UNSUPPORTED);
    CHECK(contains(e.what(), "pixel format 42 has no OpenCV type"));
  }
  CHECK_THROWS_AS(saccade::pixel_format_of(CV_64FC2), saccade::Error);
}

TEST_CASE("opencv.hpp: create sizes OpenCV's worker pool to the host's thread budget") {
  Harness h;  // saccade_image, whose nodes include opencv.hpp
  const auto info = h.registry.find("saccade.image.temporal_blend");
  REQUIRE(info);
  auto create_with = [&](uint32_t threads) {
    saccade::host::InstanceOptions options;
    options.name = "blend";
    options.threads = threads;
    saccade::host::ParamValues values(*info->descriptor);
    return std::make_unique<NodeInstance>(info, values.c_values(), h.packets, options);
  };
  const int before = cv::getNumThreads();
  cv::setNumThreads(5);
  {
    auto untouched = create_with(0);  // no budget: saccade.ext.threads/1 is not offered
    CHECK(cv::getNumThreads() == 5);
    auto one = create_with(1);  // `--threads 1`: OpenCV works on the calling thread
    CHECK(cv::getNumThreads() == 1);
    auto two = create_with(2);
    CHECK(cv::getNumThreads() == 2);
  }
  cv::setNumThreads(before);
}

TEST_CASE("plugin.hpp: set_attribute overwrites by name, appends, and refuses a full object") {
  saccade_object_t o{};
  o.id = 7;
  saccade::set_attribute(o, "distance", 2.5f);
  saccade::set_attribute(o, "angle", -10.0f);
  saccade::set_attribute(o, "distance", 3.0f);
  REQUIRE(o.attribute_count == 2);
  CHECK(std::string(o.attributes[0].name) == "distance");
  CHECK(o.attributes[0].value == 3.0f);
  CHECK(std::string(o.attributes[1].name) == "angle");
  // A name of SACCADE_NAME_SIZE characters or more is cut and stays NUL-terminated.
  const std::string long_name(SACCADE_NAME_SIZE + 5, 'x');
  saccade::set_attribute(o, long_name.c_str(), 1.0f);
  CHECK(std::string(o.attributes[2].name) == long_name.substr(0, SACCADE_NAME_SIZE - 1));
  for (int k = 3; k < SACCADE_OBJECT_MAX_ATTRIBUTES; ++k)
    saccade::set_attribute(o, ("a" + std::to_string(k)).c_str(), float(k));
  REQUIRE(o.attribute_count == SACCADE_OBJECT_MAX_ATTRIBUTES);
  saccade::set_attribute(o, "a3", 30.0f);  // overwriting still works on a full object
  CHECK(o.attributes[3].value == 30.0f);
  try {
    saccade::set_attribute(o, "interest", 0.5f);
    FAIL("expected an Error");
  } catch (const saccade::Error& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(std::string(e.what()) == "object 7 already has 8 attributes, no room for 'interest'");
  }
  CHECK(o.attribute_count == SACCADE_OBJECT_MAX_ATTRIBUTES);
}
