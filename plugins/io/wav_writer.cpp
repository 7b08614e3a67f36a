// saccade.io.wav_writer — appends the audio blocks it receives to one WAV file with libsndfile,
// rewriting the header after every block so that an interrupted run leaves a valid file holding
// every sample written.
//
// Ports: in `audio` (float32 interleaved, any rate and channel count).
// Params:
//   path    path, required: the .wav file; its folder is created
//   format  enum float | pcm16 (default float): 32-bit float samples (exact), or 16-bit PCM
//           (x → round(32768 x), clipped to [-32768, 32767], which libsndfile reads back as
//           value / 32768: within half a step of the input)
// The file is created on the first packet, whose sample rate and channel count it keeps; a later
// packet of another rate or channel count is a SACCADE_ERROR_BAD_INPUT naming the port and both
// formats (the packet is not written). Packet timestamps are not used: blocks are written in
// arrival order. stop() closes the file; a later start() overwrites it.
//
//   record_audio:
//     plugin: saccade.io.wav_writer
//     inputs: { audio: xtion.audio }
//     params: { path: out/audio.wav, format: float }
#include "io_support.hpp"

#include <sndfile.h>

#include <cmath>
#include <vector>

namespace saccade::io {
namespace {

std::string describe_format(uint32_t rate, uint32_t channels) {
  return std::to_string(rate) + " Hz, " + std::to_string(channels) +
         (channels == 1 ? " channel" : " channels");
}

class WavWriter : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.wav_writer")
        .name("WAV file writer")
        .version("1.0.0")
        .summary("Writes audio blocks into one WAV file (libsndfile), header kept valid")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"io", "sink", "audio"})
        .input(Port::of("audio", SACCADE_TYPE_AUDIO)
                   .doc("Float32 interleaved blocks, all of the first block's rate and channels."))
        .param(Param::Path("path").required().doc("The WAV file to write."))
        .param(Param::Enum("format", {"float", "pcm16"}, "float")
                   .doc("Sample format: 32-bit float (exact) or 16-bit PCM."));
  }

  explicit WavWriter(const Params& p)
      : path_(p.get_path("path")), pcm16_(p.get_enum_label("format") == "pcm16") {
    if (path_.empty()) throw std::invalid_argument("wav_writer: path is empty");
    if (lower_extension(fs::path(path_)) != ".wav")
      throw std::invalid_argument("wav_writer: path '" + path_ +
                                  "' must end in .wav (the writer writes WAV files)");
  }
  ~WavWriter() { close(); }

  void stop() { close(); }
  void reset() { close(); }

  void process(Context& ctx) {
    for (const Packet& packet : ctx.input("audio")) write(packet.audio());
  }

 private:
  void write(const saccade_audio_t& a) {
    if (a.channels == 0 || a.sample_rate == 0)
      throw Error(SACCADE_ERROR_BAD_INPUT, "wav_writer: input 'audio': a block of " +
                                               describe_format(a.sample_rate, a.channels) +
                                               " (needs at least one channel and a rate)");
    if (!file_) open(a.sample_rate, a.channels);
    if (a.sample_rate != rate_ || a.channels != channels_)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "wav_writer: input 'audio': a block of " +
                      describe_format(a.sample_rate, a.channels) + " differs from the file's " +
                      describe_format(rate_, channels_) + " ('" + path_ +
                      "'; a WAV file keeps one format: resample or remix upstream)");
    if (a.frames == 0) return;
    if (!a.data) throw Error(SACCADE_ERROR_BAD_INPUT, "wav_writer: input 'audio': block has no data");
    const size_t count = size_t(a.frames) * a.channels;
    sf_count_t written = 0;
    if (pcm16_) {
      // By hand: libsndfile scales float writes by 32767 but reads back by 1/32768.
      pcm_.resize(count);
      for (size_t i = 0; i < count; ++i) {
        const float v = std::isfinite(a.data[i]) ? a.data[i] * 32768.0f : 0.0f;
        pcm_[i] = short(std::lrint(std::fmin(32767.0f, std::fmax(-32768.0f, v))));
      }
      written = sf_writef_short(file_, pcm_.data(), a.frames);
    } else {
      written = sf_writef_float(file_, a.data, a.frames);
    }
    if (written != sf_count_t(a.frames))
      throw Error(SACCADE_ERROR_IO, "wav_writer: '" + path_ + "': writing failed after " +
                                        std::to_string(frames_ + uint64_t(std::max<sf_count_t>(written, 0))) +
                                        " frames (" + sf_strerror(file_) + ")");
    frames_ += a.frames;
    sf_command(file_, SFC_UPDATE_HEADER_NOW, nullptr, 0);
  }

  void open(uint32_t rate, uint32_t channels) {
    create_parent_directories(fs::path(path_), "wav_writer");
    SF_INFO info{};
    info.samplerate = int(rate);
    info.channels = int(channels);
    info.format = SF_FORMAT_WAV | (pcm16_ ? SF_FORMAT_PCM_16 : SF_FORMAT_FLOAT);
    if (!sf_format_check(&info))
      throw Error(SACCADE_ERROR_BAD_INPUT, "wav_writer: input 'audio': WAV cannot hold " +
                                               describe_format(rate, channels));
    file_ = sf_open(path_.c_str(), SFM_WRITE, &info);
    if (!file_)
      throw Error(SACCADE_ERROR_IO, "wav_writer: cannot open '" + path_ + "' for writing (" +
                                        sf_strerror(nullptr) + ")");
    rate_ = rate;
    channels_ = channels;
    frames_ = 0;
  }
  void close() {
    if (file_) sf_close(file_);
    file_ = nullptr;
  }

  std::string path_;
  bool pcm16_;
  SNDFILE* file_ = nullptr;
  uint32_t rate_ = 0, channels_ = 0;
  uint64_t frames_ = 0;
  std::vector<short> pcm_;
};

}  // namespace

SACCADE_NODE_CLASS(wav_writer_node, WavWriter)

}  // namespace saccade::io
