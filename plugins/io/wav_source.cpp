// saccade.io.wav_source — reads a sound file (WAV, FLAC, OGG, ... whatever libsndfile opens) in
// blocks of a fixed number of samples per channel.
//
// Ports: out `audio` (float32 interleaved, the file's sample rate and channel count).
// Params:
//   path      path, required: the sound file
//   block     int >= 1 (default 1024): samples per channel in each packet; the last packet
//             holds what is left (possibly fewer)
//   frame_id  string (default "microphone")
//   loop      bool (default false): rewind at the end instead of ending the stream
// Timestamps: a block starting at sample n (counted over all loops) has timestamp_ns =
// n · 1e9 / sample_rate (rounded down). After the last block (loop = false) process returns
// SACCADE_END_OF_STREAM. Integer files are scaled to [-1, 1] by libsndfile.
//
//   mic:
//     plugin: saccade.io.wav_source
//     params: { path: sounds/speech.wav, block: 512 }
#include "io_support.hpp"

#include <sndfile.h>

#include <cstring>
#include <vector>

namespace saccade::io {
namespace {

class WavSource : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.wav_source")
        .name("Sound file source")
        .version("1.0.0")
        .summary("Blocks of samples from a WAV (or other libsndfile) file")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"io", "source", "audio"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::of("audio", SACCADE_TYPE_AUDIO)
                    .doc("Float32 interleaved samples at the file's rate and channel count."))
        .param(Param::Path("path").required().doc("The sound file to read."))
        .param(Param::Int("block", 1024)
                   .range(1, 1 << 24)
                   .doc("Samples per channel in each packet (the last one may be shorter)."))
        .param(Param::String("frame_id", "microphone").doc("Frame id of every packet."))
        .param(Param::Bool("loop", false)
                   .doc("Rewind at the end of the file instead of ending the stream."));
  }

  explicit WavSource(const Params& p)
      : path_(p.get_path("path")),
        block_(static_cast<uint32_t>(p.get_int("block"))),
        frame_id_(p.get_string("frame_id")),
        loop_(p.get_bool("loop")) {
    open();  // a missing or unreadable file is reported at create
  }
  ~WavSource() { close(); }

  void start() {
    if (!file_) open();
    info("wav_source: '" + path_ + "': " + std::to_string(info_.frames) + " samples at " +
         std::to_string(info_.samplerate) + " Hz, " + std::to_string(info_.channels) +
         " channels");
  }
  void stop() { close(); }
  void reset() {
    if (file_) sf_seek(file_, 0, SEEK_SET);
    position_ = 0;
  }

  saccade_status_t process(Context& ctx) {
    if (!file_) open();
    sf_count_t got = sf_readf_float(file_, scratch_.data(), block_);
    if (got <= 0 && loop_ && position_ > 0) {
      sf_seek(file_, 0, SEEK_SET);
      got = sf_readf_float(file_, scratch_.data(), block_);
    }
    if (got <= 0) {
      if (sf_error(file_) != SF_ERR_NO_ERROR)
        throw Error(SACCADE_ERROR_IO, "wav_source: '" + path_ + "': " + sf_strerror(file_));
      return SACCADE_END_OF_STREAM;
    }
    auto out = ctx.alloc_audio("audio", uint32_t(info_.samplerate), uint32_t(info_.channels),
                               uint32_t(got));
    std::memcpy(out->data, scratch_.data(), size_t(got) * size_t(info_.channels) * sizeof(float));
    out.packet->timestamp_ns =
        static_cast<int64_t>(static_cast<__int128>(position_) * 1000000000 / info_.samplerate);
    set_frame_id(out.packet, frame_id_);
    position_ += static_cast<uint64_t>(got);
    return SACCADE_OK;
  }

 private:
  void open() {
    close();
    std::error_code ec;
    if (!fs::is_regular_file(path_, ec))
      throw Error(SACCADE_ERROR_IO, "wav_source: '" + path_ + "': no such file");
    info_ = SF_INFO{};
    file_ = sf_open(path_.c_str(), SFM_READ, &info_);
    if (!file_)
      throw Error(SACCADE_ERROR_IO, "wav_source: '" + path_ + "': cannot read it as a sound "
                                    "file (" + sf_strerror(nullptr) + ")");
    if (info_.channels < 1 || info_.samplerate < 1) {
      close();
      throw Error(SACCADE_ERROR_IO, "wav_source: '" + path_ + "': no channels or no rate");
    }
    scratch_.assign(size_t(block_) * size_t(info_.channels), 0.0f);
    position_ = 0;
  }
  void close() {
    if (file_) sf_close(file_);
    file_ = nullptr;
  }

  std::string path_;
  uint32_t block_;
  std::string frame_id_;
  bool loop_;
  SNDFILE* file_ = nullptr;
  SF_INFO info_{};
  std::vector<float> scratch_;
  uint64_t position_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(wav_source_node, WavSource)

}  // namespace saccade::io
