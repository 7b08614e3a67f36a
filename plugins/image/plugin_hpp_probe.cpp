// A test-only plugin library (saccade_sdk_probe, not installed, not on the plugin path) that
// exercises sdk/include/saccade/plugin.hpp: every param type through the typed accessors, a
// cross-param rule, every kind of exception at every lifecycle call, optional and window
// inputs, forwarding and keeping packets across calls. Used by plugin_hpp_test.cpp.
#include <saccade/plugin.hpp>

#include <stdexcept>

namespace {

using namespace saccade;

const std::vector<std::string> kFailures = {"none",         "invalid_argument", "saccade_error",
                                            "runtime_error", "bad_alloc",        "unknown",
                                            "wrong_accessor", "unknown_port"};
const std::vector<std::string> kWhere = {"create", "start", "stop", "reset", "process"};

class Probe : public Node {
 public:
  static Description describe() {
    return Description("org.saccade.test.probe")
        .name("SDK probe")
        .version("1.2.3")
        .summary("Exercises the C++ authoring layer")
        .vendor("Saccade tests")
        .license("Apache-2.0")
        .tags({"test", "sdk"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8}).optional().doc("optional image"))
        .input(Port::of("audio", SACCADE_TYPE_AUDIO).optional().doc("window input"))
        .output(Port::of("values", SACCADE_TYPE_VECTOR).doc("what the node read"))
        .output(Port::of("label", SACCADE_TYPE_TEXT).doc("string params"))
        .output(Port::image("forwarded", {SACCADE_PIXEL_GRAY8}).doc("the image, unchanged"))
        .param(Param::Enum("fail", kFailures, "none").doc("exception to throw"))
        .param(Param::Enum("where", kWhere, "process").doc("call that throws"))
        .param(Param::Bool("flag", true).doc("a bool"))
        .param(Param::Int("count", 3).range(0, 10).doc("0 = process reports no output"))
        .param(Param::Float("gain", 0.5).range(0, 1).step(0.1).unit("m").doc("a float"))
        .param(Param::String("label", "hello").doc("a string"))
        .param(Param::FloatList("weights", {1, 2}).count(1, 4).doc("a list"))
        .param(Param::Path("model").doc("a path"))
        .param(Param::Enum("color", {"red", "green", "blue"}, "green").doc("an enum"));
  }

  explicit Probe(const Params& p)
      : fail_(p.get_enum_label("fail")),
        where_(p.get_enum_label("where")),
        flag_(p.get_bool("flag")),
        count_(p.get_int("count")),
        gain_(p.get_float("gain")),
        label_(p.get_string("label")),
        weights_(p.get_list("weights")),
        model_(p.get_path("model")),
        color_(p.get_enum("color")),
        color_label_(p.get_enum_label("color")) {
    if (!flag_ && count_ > 0)
      throw std::invalid_argument("param 'count' must be 0 when 'flag' is false");
    if (fail_ == "wrong_accessor") p.get_int("gain");
    maybe_fail("create");
    info("probe created with label " + label_);
  }

  void start() { maybe_fail("start"); }
  void stop() { maybe_fail("stop"); }
  void reset() { maybe_fail("reset"); }

  saccade_status_t process(Context& ctx) {
    maybe_fail("process");
    if (fail_ == "unknown_port") ctx.input("nope");
    if (count_ == 0) return SACCADE_NO_OUTPUT;
    const Input image = ctx.input("image");
    const Input audio = ctx.input(1);
    uint32_t audio_frames = 0;
    for (const Packet p : audio) audio_frames += p.audio().frames;

    std::vector<float> v = {float(flag_), float(count_), float(gain_), float(color_)};
    for (double w : weights_) v.push_back(float(w));
    v.push_back(float(image.size()));
    v.push_back(float(audio.size()));
    v.push_back(float(audio_frames));
    Output<saccade_vector_t> out = ctx.alloc_vector("values", uint32_t(v.size()), false);
    std::copy(v.begin(), v.end(), out->data);

    ctx.set_text("label", label_ + "|" + color_label_ + "|" + model_);
    if (ctx.has("image")) {
      ctx.image("image");  // checks format and layout
      ctx.forward("forwarded", image.latest());
    }
    return SACCADE_OK;
  }

 private:
  void maybe_fail(const std::string& call) const {
    if (call != where_) return;
    if (fail_ == "invalid_argument") throw std::invalid_argument("bad argument in " + call);
    if (fail_ == "saccade_error") throw Error(SACCADE_ERROR_DEVICE, "device gone in " + call);
    if (fail_ == "runtime_error") throw std::runtime_error("oops in " + call);
    if (fail_ == "bad_alloc") throw std::bad_alloc();
    if (fail_ == "unknown") throw 42;
  }

  std::string fail_, where_;
  bool flag_;
  int64_t count_;
  double gain_;
  std::string label_;
  std::vector<double> weights_;
  std::string model_;
  int64_t color_;
  std::string color_label_;
};

// Outputs the previous frame: keeps each input packet until the next call.
class Keeper : public Node {
 public:
  static Description describe() {
    return Description("org.saccade.test.keeper")
        .name("Keeper")
        .version("0.1.0")
        .summary("Outputs the previous input packet")
        .vendor("Saccade tests")
        .license("Apache-2.0")
        .input(Port::image("image").doc("any image"))
        .output(Port::image("previous").doc("the image of the previous call"));
  }

  void reset() { previous_.reset(); }

  void process(Context& ctx) {
    Packet current = ctx.input("image").latest();
    if (previous_) ctx.forward("previous", previous_);
    previous_ = retain(current);
  }

 private:
  Retained previous_;
};

}  // namespace

SACCADE_PLUGIN("saccade-sdk-probe", "1.0.0", Probe, Keeper)
