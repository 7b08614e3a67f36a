// saccade.audio.butterworth — Butterworth IIR low-pass or high-pass of any order, designed in
// code as second-order sections and run as a Direct Form II transposed cascade per channel.
// Hand-written design (butterworth_design.cpp): no well-kept filter-design library for C++ is
// packaged in Debian 12.
//
// Ports: in `audio` (float32 interleaved, any rate and channel count; several packets in one
//        call, as the `window` sync policy gives, are filtered in order as one stream)
//        → out `filtered` (same rate, channels and length; the timestamp of the first input
//        packet).
// Params:
//   type    enum lowpass|highpass (default lowpass)
//   order   int in [1, 16] (default 6): filter order; (order + 1) / 2 sections
//   cutoff  float in [1, 1e6] Hz (default 4000): -3 dB frequency; must be below the Nyquist
//           frequency of the input (checked when the first packet shows the rate)
// The sections equal scipy.signal.butter(order, cutoff, btype=type, fs=rate, output='sos');
// they are redesigned (and the state cleared) when the input's sample rate changes. The state
// of each channel is kept across calls, so filtering a signal in blocks equals filtering it at
// once; reset() clears it.
// Paper: Ratajczak et al. 2016, §III.C (6th-order low-pass at 4 kHz on the microphone signals).
//
//   lowpass:
//     plugin: saccade.audio.butterworth
//     inputs: { audio: camera.audio }
//     params: { type: lowpass, order: 6, cutoff: 4000 }
#include "audio_support.hpp"
#include "butterworth_design.hpp"

#include <cstring>

namespace saccade::audio {
namespace {

class Butterworth : public Node {
 public:
  static Description describe() {
    return Description("saccade.audio.butterworth")
        .name("Butterworth filter")
        .version("1.0.0")
        .summary("IIR Butterworth low-pass or high-pass of any order, as second-order sections")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"audio", "filter"})
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.C")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("audio", SACCADE_TYPE_AUDIO)
                   .doc("Float32 interleaved samples; several packets in one call are one "
                        "stream."))
        .output(Port::of("filtered", SACCADE_TYPE_AUDIO)
                    .doc("The filtered samples: same rate, channels and length."))
        .param(Param::Enum("type", {"lowpass", "highpass"}, "lowpass")
                   .doc("lowpass keeps frequencies below the cutoff, highpass those above."))
        .param(Param::Int("order", 6).range(1, 16).doc("Filter order (slope: 6 dB/octave per "
                                                       "order)."))
        .param(Param::Float("cutoff", 4000.0)
                   .range(1.0, 1e6)
                   .unit("Hz")
                   .doc("-3 dB frequency; must be below half the input's sample rate."));
  }

  explicit Butterworth(const Params& p)
      : highpass_(p.get_enum_label("type") == "highpass"),
        order_(static_cast<int>(p.get_int("order"))),
        cutoff_(p.get_float("cutoff")) {}

  void reset() { cascade_.clear(); }

  saccade_status_t process(Context& ctx) {
    const Input in = ctx.input("audio");
    const AudioBlocks blocks = check_audio(in);
    if (blocks.frames == 0) return SACCADE_NO_OUTPUT;
    if (blocks.frames > UINT32_MAX)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'audio': more than 2^32 frames in one call");
    if (blocks.sample_rate != designed_rate_) design(blocks.sample_rate);
    if (blocks.channels != cascade_.channels())
      cascade_.configure(cascade_.sections(), blocks.channels);

    Output<saccade_audio_t> out =
        ctx.alloc_audio("filtered", blocks.sample_rate, blocks.channels,
                        static_cast<uint32_t>(blocks.frames));
    out.packet->timestamp_ns = in[0].timestamp_ns();
    float* dst = out->data;
    for (uint32_t k = 0; k < in.size(); ++k) {
      const saccade_audio_t& a = in[k].audio();
      cascade_.run(a.data, dst, a.frames);
      dst += size_t(a.frames) * a.channels;
    }
    return SACCADE_OK;
  }

 private:
  void design(uint32_t rate) {
    const double nyquist = rate / 2.0;
    if (!(cutoff_ < nyquist))
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "param 'cutoff' = " + number(cutoff_) +
                      " Hz must be below the Nyquist frequency " + number(nyquist) +
                      " Hz of the input (sample rate " + std::to_string(rate) + " Hz)");
    cascade_.configure(butterworth_sections(order_, cutoff_, rate, highpass_),
                       cascade_.channels());
    designed_rate_ = rate;
  }

  bool highpass_;
  int order_;
  double cutoff_;
  uint32_t designed_rate_ = 0;
  Cascade cascade_;
};

}  // namespace

SACCADE_NODE_CLASS(butterworth_node, Butterworth)

}  // namespace saccade::audio
