// Simulated microphones (audio.hpp): the sound bank (espeak-ng speech and sound files, resampled
// with libsamplerate and normalized to RMS 1) and the two-microphone renderer.
//
// Rendering model, per output sample n (time t = n / rate) and microphone m:
//   y_m(n) = sum over emitters e of  g_e / d_em(t) * x_e(n - d_em(t) * rate / c)  + noise_m(n)
// where g_e = 10^((level_db - full_scale_db) / 20) is the emitter's RMS amplitude at 1 m,
// d_em the distance from the emitter (a person's mouth, or a sound source) to the microphone
// and x_e the emitter's signal (RMS 1). The fractional delay is read with 4-point (cubic)
// Lagrange interpolation: its delay is maximally flat at DC and stays within ~0.01 sample over
// the speech band (< 4 kHz at 44.1 kHz, and espeak's 22.05 kHz output carries nothing above
// 11 kHz), so the interaural time difference survives to far below a sample, at 4 taps a
// sample instead of a long sinc. Distances are evaluated every kGeometryStep samples at
// absolute indices and interpolated linearly between (walking speeds move a mouth by
// micrometres in that time). Noise is generated in chunks of kNoiseChunk samples, each seeded by
// stream_seed(seed, stream, chunk index), and low-passed with a Gaussian FIR over the chunk and
// its regenerated neighbours, so every sample is a function of its index only.
#include "saccade/sim/audio.hpp"

#include "random.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <samplerate.h>
#include <sndfile.h>

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>

extern char** environ;

namespace saccade::sim {
namespace {

constexpr uint32_t kEspeakRate = 22050;
constexpr uint32_t kGeometryStep = 32;     // samples between distance evaluations
constexpr uint64_t kNoiseChunk = 4096;     // samples per noise chunk
constexpr double kMinDistance = 0.05;      // metres: no source is closer to a microphone
constexpr double kMaxDistance = 600.0;     // metres: nor farther (bounds the delay to < 2 s)
constexpr double kFadeSeconds = 0.005;     // fade at the hard end of an interval (no click)
constexpr double kSoundGap = 0.3;          // seconds between repetitions of a source's clip
constexpr uint32_t kFanHz = 120;           // ego-noise hum fundamental (an integer: exact phase)
constexpr double kFanHarmonics[] = {1.0, 0.6, 0.35, 0.2};
constexpr double kMotorSigma = 8.0;        // samples: Gaussian low-pass of the motor noise (~730 Hz)
constexpr double kRoomSigma = 2.0;         // samples: room noise low-pass (~2.9 kHz)
constexpr double kRightEgoGain = 0.94;     // the fan sits a little closer to the left microphone

std::string quoted(const std::string& text) {
  return text.size() > 60 ? "\"" + text.substr(0, 57) + "...\"" : "\"" + text + "\"";
}

// --- reading sound files from memory ------------------------------------------------------

struct MemoryFile {
  const std::vector<char>* bytes;
  sf_count_t position = 0;
};

sf_count_t memory_length(void* user) {
  return sf_count_t(static_cast<MemoryFile*>(user)->bytes->size());
}
sf_count_t memory_seek(sf_count_t offset, int whence, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const sf_count_t size = sf_count_t(f->bytes->size());
  sf_count_t to = whence == SEEK_SET ? offset : whence == SEEK_CUR ? f->position + offset
                                                                    : size + offset;
  f->position = std::clamp<sf_count_t>(to, 0, size);
  return f->position;
}
sf_count_t memory_read(void* out, sf_count_t count, void* user) {
  auto* f = static_cast<MemoryFile*>(user);
  const sf_count_t n =
      std::clamp<sf_count_t>(sf_count_t(f->bytes->size()) - f->position, 0, count);
  std::memcpy(out, f->bytes->data() + f->position, size_t(n));
  f->position += n;
  return n;
}
sf_count_t memory_write(const void*, sf_count_t, void*) { return 0; }
sf_count_t memory_tell(void* user) { return static_cast<MemoryFile*>(user)->position; }

// All frames of an open file mixed to mono (the mean of the channels).
std::vector<float> read_mono(SNDFILE* file, const SF_INFO& info) {
  std::vector<float> mono;
  std::vector<float> block(size_t(4096) * size_t(info.channels));
  for (;;) {
    const sf_count_t got = sf_readf_float(file, block.data(), 4096);
    if (got <= 0) break;
    for (sf_count_t i = 0; i < got; ++i) {
      double sum = 0.0;
      for (int c = 0; c < info.channels; ++c) sum += block[size_t(i) * size_t(info.channels) + size_t(c)];
      mono.push_back(float(sum / info.channels));
    }
  }
  return mono;
}

std::vector<float> resample(const std::vector<float>& in, uint32_t from, uint32_t to,
                            const std::string& what) {
  if (from == to || in.empty()) return in;
  const double ratio = double(to) / double(from);
  std::vector<float> out(size_t(std::ceil(double(in.size()) * ratio)) + 64);
  SRC_DATA d{};
  d.data_in = in.data();
  d.input_frames = long(in.size());
  d.data_out = out.data();
  d.output_frames = long(out.size());
  d.src_ratio = ratio;
  d.end_of_input = 1;
  const int err = src_simple(&d, SRC_SINC_MEDIUM_QUALITY, 1);
  if (err)
    throw std::runtime_error(what + ": resampling from " + std::to_string(from) + " to " +
                             std::to_string(to) + " Hz failed: " + src_strerror(err));
  out.resize(size_t(d.output_frames_gen));
  return out;
}

void normalize_rms(std::vector<float>& v) {
  double energy = 0.0;
  for (float x : v) energy += double(x) * x;
  if (energy <= 0.0) return;
  const double scale = 1.0 / std::sqrt(energy / double(v.size()));
  for (float& x : v) x = float(x * scale);
}

// --- running espeak-ng ------------------------------------------------------------------

struct Spawned {
  std::vector<char> out;
  std::string err;
  int status = 0;
};

// Runs `argv` (argv[0] looked up in PATH unless it holds a '/') with stdin from /dev/null and
// returns its stdout, stderr and wait status. Returns false if the program cannot be executed.
bool spawn_and_read(const std::vector<std::string>& args, Spawned& result, int& spawn_error) {
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) throw std::runtime_error("pipe: " + std::string(std::strerror(errno)));
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    const int e = errno;
    close(out_pipe[0]);
    close(out_pipe[1]);
    throw std::runtime_error("pipe: " + std::string(std::strerror(e)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  spawn_error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (spawn_error != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    return false;
  }
  // Both pipes are drained together so that neither can fill up and block the child.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_count = 2;
  char buffer[65536];
  while (open_count > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (auto& p : fds) {
      if (p.fd < 0 || !(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(p.fd, buffer, sizeof buffer);
      if (n > 0) {
        if (p.fd == out_pipe[0]) result.out.insert(result.out.end(), buffer, buffer + n);
        else result.err.append(buffer, size_t(n));
      } else if (n == 0 || errno != EINTR) {
        close(p.fd);
        p.fd = -1;
        --open_count;
      }
    }
  }
  for (auto& p : fds)
    if (p.fd >= 0) close(p.fd);
  while (waitpid(pid, &result.status, 0) < 0 && errno == EINTR) {
  }
  return true;
}

// --- deterministic noise ------------------------------------------------------------------

// A Gaussian FIR low-pass whose taps' squares sum to 1, so white noise of variance 1 stays at
// variance 1.
cv::Mat unit_power_gaussian(double sigma) {
  cv::Mat k = cv::getGaussianKernel(2 * int(std::ceil(3.0 * sigma)) + 1, sigma, CV_64F);
  k /= std::sqrt(k.dot(k));
  return k.t();  // a row kernel
}

// Chunk `cur` of white noise filtered by a centred row kernel, reading into its neighbours
// `prev` and `next` as far as the kernel reaches.
std::vector<float> filter_chunk(const std::vector<float>& prev, const std::vector<float>& cur,
                                const std::vector<float>& next, const cv::Mat& kernel) {
  const int reach = kernel.cols / 2;
  cv::Mat row(1, int(kNoiseChunk) + 2 * reach, CV_64F);
  auto* r = row.ptr<double>();
  for (int i = 0; i < reach; ++i) r[i] = prev[kNoiseChunk - size_t(reach) + size_t(i)];
  for (size_t i = 0; i < kNoiseChunk; ++i) r[size_t(reach) + i] = cur[i];
  for (int i = 0; i < reach; ++i) r[size_t(reach) + kNoiseChunk + size_t(i)] = next[size_t(i)];
  cv::Mat out;
  cv::filter2D(row, out, CV_64F, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_CONSTANT);
  std::vector<float> v(kNoiseChunk);
  for (size_t i = 0; i < kNoiseChunk; ++i) v[i] = float(out.at<double>(0, int(size_t(reach) + i)));
  return v;
}

// Weights of the 4-point (cubic) Lagrange interpolator for samples i-1, i, i+1, i+2 at i + f.
void lagrange_weights(double f, double w[4]) {
  w[0] = -f * (f - 1) * (f - 2) / 6;
  w[1] = (f + 1) * (f - 1) * (f - 2) / 2;
  w[2] = -(f + 1) * f * (f - 2) / 2;
  w[3] = (f + 1) * f * (f - 1) / 6;
}

// `clip` interpolated at fractional index x; zero outside the clip.
double lagrange(const float* clip, int64_t size, double x) {
  const double fl = std::floor(x);
  const int64_t i = int64_t(fl);
  if (i < -2 || i > size) return 0.0;
  double w[4];
  lagrange_weights(x - fl, w);
  double sum = 0.0;
  for (int k = 0; k < 4; ++k) {
    const int64_t j = i - 1 + k;
    if (j >= 0 && j < size) sum += w[k] * clip[j];
  }
  return sum;
}

}  // namespace

// --- SoundBank ----------------------------------------------------------------------------

SoundBank::SoundBank(uint32_t sample_rate) : rate_(sample_rate) {
  if (sample_rate == 0) throw std::invalid_argument("SoundBank: sample rate must be > 0");
  const char* env = std::getenv("SACCADE_ESPEAK_NG");
  espeak_ = env && *env ? env : "espeak-ng";
}

const std::vector<float>& SoundBank::speech(const std::string& text, const Voice& voice) {
  const std::string key = "speech\x1f" + voice.espeak_voice + "\x1f" + std::to_string(voice.pitch) +
                          "\x1f" + std::to_string(voice.speed) + "\x1f" + text;
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  const std::string what = "speech " + quoted(text) + " (voice '" + voice.espeak_voice + "')";
  if (text.empty()) throw std::runtime_error(what + ": the text is empty");

  Spawned run;
  int spawn_error = 0;
  const std::vector<std::string> args = {espeak_, "--stdout", "-v", voice.espeak_voice,
                                         "-p", std::to_string(voice.pitch),
                                         "-s", std::to_string(voice.speed), "--", text};
  if (!spawn_and_read(args, run, spawn_error)) {
    if (spawn_error == ENOENT || spawn_error == EACCES || spawn_error == ENOTDIR)
      throw std::runtime_error("espeak-ng not found: install it (scripts/install-deps.sh) or "
                               "give the utterance a `wav:` file (looked for '" + espeak_ +
                               "' to say " + quoted(text) + ")");
    throw std::runtime_error(what + ": cannot run '" + espeak_ + "': " +
                             std::strerror(spawn_error));
  }
  std::string err = run.err;
  while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
  if (!WIFEXITED(run.status) || WEXITSTATUS(run.status) != 0 || run.out.empty())
    throw std::runtime_error(
        what + ": '" + espeak_ + "' failed (" +
        (WIFEXITED(run.status) ? "exit status " + std::to_string(WEXITSTATUS(run.status))
                               : std::string("killed by a signal")) +
        (err.empty() ? std::string(run.out.empty() ? ", no output" : "") : ": " + err) + ")");

  MemoryFile mem{&run.out};
  SF_VIRTUAL_IO io{memory_length, memory_seek, memory_read, memory_write, memory_tell};
  SF_INFO info{};
  SNDFILE* file = sf_open_virtual(&io, SFM_READ, &info, &mem);
  if (!file)
    throw std::runtime_error(what + ": espeak-ng's output is not a sound file (" +
                             sf_strerror(nullptr) + ")");
  std::vector<float> mono = read_mono(file, info);
  sf_close(file);
  if (mono.empty()) throw std::runtime_error(what + ": espeak-ng produced no samples");
  mono = resample(mono, uint32_t(info.samplerate ? info.samplerate : int(kEspeakRate)), rate_, what);
  normalize_rms(mono);
  return cache_.emplace(key, std::move(mono)).first->second;
}

const std::vector<float>& SoundBank::wav(const std::string& path) {
  const std::string key = "wav\x1f" + path;
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  SF_INFO info{};
  SNDFILE* file = sf_open(path.c_str(), SFM_READ, &info);
  if (!file)
    throw std::runtime_error("sound file '" + path + "': cannot read it as a sound file (" +
                             sf_strerror(nullptr) + ")");
  if (info.channels < 1 || info.samplerate < 1) {
    sf_close(file);
    throw std::runtime_error("sound file '" + path + "': no channels or no sample rate");
  }
  std::vector<float> mono = read_mono(file, info);
  sf_close(file);
  if (mono.empty()) throw std::runtime_error("sound file '" + path + "': holds no samples");
  mono = resample(mono, uint32_t(info.samplerate), rate_, "sound file '" + path + "'");
  normalize_rms(mono);
  return cache_.emplace(key, std::move(mono)).first->second;
}

// --- MicrophoneRenderer -------------------------------------------------------------------

namespace {

// Something that sounds: a person's voice (from the mouth, moving) or a scene sound source.
struct Emitter {
  std::string id;
  const Person* person = nullptr;
  Vec3 position{0, 0, 0};  // sound sources
  SoundSource::Kind kind = SoundSource::Kind::speech;
  double gain = 0.0;       // RMS amplitude at 1 m
  double frequency = 0.0;  // tone
  std::string stream;      // noise source
  // Active spans in samples [begin, end); a clip plays from each begin, repeated every period.
  struct Span {
    double begin = 0.0, end = 0.0;
    const std::vector<float>* clip = nullptr;
    double period = 0.0;
  };
  std::vector<Span> spans;

  const Span* span_at(double n) const {
    for (const Span& s : spans)
      if (n >= s.begin && n < s.end) return &s;
    return nullptr;
  }
};

struct NoiseChunk {
  std::vector<float> left, right;
};

}  // namespace

struct MicrophoneRenderer::Impl {
  std::vector<Emitter> emitters;
  double ego_amplitude = 0.0, room_amplitude = 0.0;
  cv::Mat motor_kernel, room_kernel;
  std::vector<double> hum;  // one period of the fan hum (RMS 1)
  std::map<uint64_t, NoiseChunk> noise;  // by chunk index
  // White noise by (stream, chunk), kept while the neighbouring chunks still need it.
  std::map<std::pair<std::string, uint64_t>, std::vector<float>> white;
  // Noise sources' signals by (emitter, chunk): low-passed like room noise, so that the
  // fractional-delay interpolation sees a band-limited signal.
  std::map<std::pair<size_t, uint64_t>, std::vector<float>> source_noise;

  // Caches are bounded by clearing them; their contents never depend on what was cached.
  const std::vector<float>& white_chunk(uint64_t seed, const std::string& stream, uint64_t k) {
    auto key = std::make_pair(stream, k);
    if (auto it = white.find(key); it != white.end()) return it->second;
    if (white.size() >= 64) white.clear();
    Random rng(stream_seed(seed, stream, k));
    std::vector<float> v(kNoiseChunk);
    for (float& x : v) x = float(rng.normal());
    return white.emplace(std::move(key), std::move(v)).first->second;
  }

  // Chunk k of a stream's white noise, low-passed; the filter reads into chunks k - 1 and
  // k + 1 (chunk 0's left neighbour is index 2^64 - 1).
  std::vector<float> filtered_chunk(uint64_t seed, const std::string& stream, uint64_t k,
                                    const cv::Mat& kernel) {
    // Copies: fetching a chunk may clear the cache.
    const std::vector<float> prev = white_chunk(seed, stream, k - 1);
    const std::vector<float> cur = white_chunk(seed, stream, k);
    return filter_chunk(prev, cur, white_chunk(seed, stream, k + 1), kernel);
  }

  const NoiseChunk& noise_chunk(uint64_t seed, uint64_t k) {
    if (auto it = noise.find(k); it != noise.end()) return it->second;
    if (noise.size() >= 8) noise.clear();
    NoiseChunk c;
    const auto motor = filtered_chunk(seed, "ego", k, motor_kernel);
    const auto room_l = filtered_chunk(seed, "room-left", k, room_kernel);
    const auto room_r = filtered_chunk(seed, "room-right", k, room_kernel);
    // Fan hum and motor noise carry half of the ego-noise power each.
    const double hum_scale = ego_amplitude * std::sqrt(0.5);
    const double motor_scale = ego_amplitude * std::sqrt(0.5);
    c.left.resize(kNoiseChunk);
    c.right.resize(kNoiseChunk);
    for (uint64_t i = 0; i < kNoiseChunk; ++i) {
      const uint64_t n = k * kNoiseChunk + i;
      const double ego = hum_scale * hum[n % hum.size()] + motor_scale * motor[i];
      c.left[i] = float(ego + room_amplitude * room_l[i]);
      c.right[i] = float(kRightEgoGain * ego + room_amplitude * room_r[i]);
    }
    return noise.emplace(k, std::move(c)).first->second;
  }

  float source_noise_at(uint64_t seed, size_t emitter, int64_t n) {
    if (n < 0) return 0.0f;
    const uint64_t k = uint64_t(n) / kNoiseChunk;
    auto key = std::make_pair(emitter, k);
    auto it = source_noise.find(key);
    if (it == source_noise.end()) {
      if (source_noise.size() >= 16) source_noise.clear();
      it = source_noise.emplace(key, filtered_chunk(seed, emitters[emitter].stream, k, room_kernel)).first;
    }
    return it->second[uint64_t(n) % kNoiseChunk];
  }

  // The emitter's signal (RMS 1) at fractional sample index x of emission time.
  double signal(uint64_t seed, uint32_t rate, size_t index, double x) {
    const Emitter& e = emitters[index];
    const Emitter::Span* s = e.span_at(x);
    if (!s) return 0.0;
    const double fade = std::min(1.0, (s->end - x) / (kFadeSeconds * rate));
    switch (e.kind) {
      case SoundSource::Kind::tone:
        return fade * std::sqrt(2.0) * std::sin(2.0 * std::numbers::pi * std::fmod(e.frequency * x / rate, 1.0));
      case SoundSource::Kind::noise: {
        const double fl = std::floor(x);
        const int64_t i = int64_t(fl);
        double w[4];
        lagrange_weights(x - fl, w);
        double sum = 0.0;
        for (int k = 0; k < 4; ++k) sum += w[k] * source_noise_at(seed, index, i - 1 + k);
        return fade * sum;
      }
      default: {
        const double u = x - s->begin;
        const double local = u - std::floor(u / s->period) * s->period;
        return fade * lagrange(s->clip->data(), int64_t(s->clip->size()), local);
      }
    }
  }
};

namespace {
std::string seconds(double t) {
  char text[32];
  std::snprintf(text, sizeof text, "%g s", t);
  return text;
}

Vec3 mouth_of(const Scene& scene, const Person& person, double t) {
  const PersonState s = person_at(scene, person, t);
  return s.head_center + s.head_rotation * Vec3(0.08, 0.0, -0.05);
}
}  // namespace

MicrophoneRenderer::MicrophoneRenderer(const Scene& scene, std::string mount,
                                       MicrophoneModel model, uint64_t seed)
    : scene_(scene),
      mount_(std::move(mount)),
      model_(model),
      seed_(seed),
      bank_(model.sample_rate),
      impl_(std::make_shared<Impl>()) {
  if (!(model_.speed_of_sound > 0.0))
    throw std::invalid_argument("microphones: speed_of_sound must be > 0 (got " +
                                std::to_string(model_.speed_of_sound) + ")");
  if (!(model_.spacing >= 0.0 && model_.spacing < 10.0))
    throw std::invalid_argument("microphones: spacing must be in [0, 10) m (got " +
                                std::to_string(model_.spacing) + ")");
  (void)mount_pose(scene_, mount_, 0.0);  // an unknown mount is reported now, naming the known
  const double rate = model_.sample_rate;
  auto gain_of = [&](double level_db) {
    return std::pow(10.0, (level_db - model_.full_scale_db) / 20.0);
  };
  for (const Person& p : scene_.people) {
    if (p.speech.empty()) continue;
    Emitter e;
    e.id = p.id;
    e.person = &p;
    e.gain = gain_of(p.voice.level_db);
    for (const Utterance& u : p.speech) {
      if (!(u.end > u.start)) continue;
      Emitter::Span s;
      s.begin = u.start * rate;
      s.end = u.end * rate;
      try {
        s.clip = u.wav.empty() ? &bank_.speech(u.text, p.voice) : &bank_.wav(u.wav);
      } catch (const std::runtime_error& error) {
        throw std::runtime_error("scene '" + scene_.name + "', person '" + p.id +
                                 "', utterance at " + seconds(u.start) + ": " + error.what());
      }
      s.period = double(s.clip->size()) + std::max(0.0, u.gap) * rate;
      e.spans.push_back(s);
    }
    impl_->emitters.push_back(std::move(e));
  }
  for (const SoundSource& src : scene_.sounds) {
    Emitter e;
    e.id = src.id;
    e.position = src.position;
    e.kind = src.kind;
    e.gain = gain_of(src.level_db);
    e.frequency = src.frequency;
    e.stream = "sound:" + src.id;
    const std::vector<float>* clip = nullptr;
    try {
      if (src.kind == SoundSource::Kind::speech) clip = &bank_.speech(src.text, src.voice);
      if (src.kind == SoundSource::Kind::wav) clip = &bank_.wav(src.wav);
    } catch (const std::runtime_error& error) {
      throw std::runtime_error("scene '" + scene_.name + "', sound '" + src.id + "': " +
                               error.what());
    }
    auto intervals = src.active;
    if (intervals.empty())
      intervals.push_back({0.0, std::numeric_limits<double>::infinity()});
    for (const auto& [a, b] : intervals) {
      if (!(b > a)) continue;
      Emitter::Span s;
      s.begin = a * rate;
      s.end = b * rate;
      s.clip = clip;
      s.period = clip ? double(clip->size()) + kSoundGap * rate : 0.0;
      e.spans.push_back(s);
    }
    impl_->emitters.push_back(std::move(e));
  }
  if (model_.noise) {
    impl_->ego_amplitude = gain_of(scene_.robot.ego_noise_db);
    impl_->room_amplitude = gain_of(scene_.room_noise_db);
  }
  // The hum repeats every rate / gcd(f0, rate) samples; its phase is exact at any index.
  const uint32_t period = model_.sample_rate / std::gcd(kFanHz, model_.sample_rate);
  double harmonic_power = 0.0;
  for (double a : kFanHarmonics) harmonic_power += a * a / 2;
  impl_->hum.resize(period);
  for (uint32_t n = 0; n < period; ++n) {
    double hum = 0.0;
    for (size_t h = 0; h < std::size(kFanHarmonics); ++h) {
      const uint64_t cycles = uint64_t(h + 1) * kFanHz * n % model_.sample_rate;
      hum += kFanHarmonics[h] * std::sin(2.0 * std::numbers::pi * double(cycles) / rate + 0.7 * double(h));
    }
    impl_->hum[n] = hum / std::sqrt(harmonic_power);
  }
  impl_->motor_kernel = unit_power_gaussian(kMotorSigma);
  impl_->room_kernel = unit_power_gaussian(kRoomSigma);
}

void MicrophoneRenderer::render(uint64_t first_frame, uint32_t frames, float* interleaved) {
  if (frames == 0) return;
  const double rate = model_.sample_rate;
  const double samples_per_metre = rate / model_.speed_of_sound;
  Impl& im = *impl_;

  // Emitters silent over the emission times this block can hear are skipped: their terms
  // would be exactly +0.0, so skipping them changes no bit of the sum.
  const double earliest = double(first_frame) - kMaxDistance * samples_per_metre - 4.0;
  const double latest = double(first_frame + frames);
  std::vector<size_t> audible;
  for (size_t e = 0; e < im.emitters.size(); ++e)
    for (const Emitter::Span& s : im.emitters[e].spans)
      if (s.begin < latest && s.end > earliest) {
        audible.push_back(e);
        break;
      }
  const size_t count = audible.size();

  // Distances (left, right) per audible emitter at the geometry grid points covering the block.
  const uint64_t g0 = first_frame / kGeometryStep;
  const uint64_t g1 = (first_frame + frames - 1) / kGeometryStep + 1;
  std::vector<double> dl((g1 - g0 + 1) * count), dr((g1 - g0 + 1) * count);
  for (uint64_t g = g0; g <= g1 && count > 0; ++g) {
    const double t = double(g * kGeometryStep) / rate;
    const Iso3 mount = mount_pose(scene_, mount_, t);
    const Vec3 left = mount * Vec3(0.0, 0.5 * model_.spacing, 0.0);
    const Vec3 right = mount * Vec3(0.0, -0.5 * model_.spacing, 0.0);
    for (size_t k = 0; k < count; ++k) {
      const Emitter& em = im.emitters[audible[k]];
      const Vec3 p = em.person ? mouth_of(scene_, *em.person, t) : em.position;
      dl[(g - g0) * count + k] = std::clamp((p - left).norm(), kMinDistance, kMaxDistance);
      dr[(g - g0) * count + k] = std::clamp((p - right).norm(), kMinDistance, kMaxDistance);
    }
  }

  for (uint32_t i = 0; i < frames; ++i) {
    const uint64_t n = first_frame + i;
    const uint64_t g = n / kGeometryStep;
    const double f = double(n - g * kGeometryStep) / kGeometryStep;
    const size_t row = size_t(g - g0) * count;
    double left = 0.0, right = 0.0;
    for (size_t k = 0; k < count; ++k) {
      const size_t e = audible[k];
      const double d_left = dl[row + k] + f * (dl[row + count + k] - dl[row + k]);
      const double d_right = dr[row + k] + f * (dr[row + count + k] - dr[row + k]);
      const double gain = im.emitters[e].gain;
      left += gain / d_left *
              im.signal(seed_, model_.sample_rate, e, double(n) - d_left * samples_per_metre);
      right += gain / d_right *
               im.signal(seed_, model_.sample_rate, e, double(n) - d_right * samples_per_metre);
    }
    if (model_.noise) {
      const NoiseChunk& c = im.noise_chunk(seed_, n / kNoiseChunk);
      left += c.left[n % kNoiseChunk];
      right += c.right[n % kNoiseChunk];
    }
    interleaved[2 * size_t(i)] = float(left);
    interleaved[2 * size_t(i) + 1] = float(right);
  }
}

std::vector<MicrophoneRenderer::Arrival> MicrophoneRenderer::arrivals(double t) const {
  std::vector<Arrival> out;
  const Iso3 mount = mount_pose(scene_, mount_, t);
  const Vec3 left = mount * Vec3(0.0, 0.5 * model_.spacing, 0.0);
  const Vec3 right = mount * Vec3(0.0, -0.5 * model_.spacing, 0.0);
  const double n = t * model_.sample_rate;
  for (const Emitter& e : impl_->emitters) {
    if (!e.span_at(n)) continue;
    const Vec3 p = e.person ? mouth_of(scene_, *e.person, t) : e.position;
    const Vec3 local = mount.inverse() * p;
    Arrival a;
    a.id = e.id;
    a.azimuth = std::atan2(local.y(), local.x());
    a.distance = local.norm();
    a.itd = (std::clamp((p - left).norm(), kMinDistance, kMaxDistance) -
             std::clamp((p - right).norm(), kMinDistance, kMaxDistance)) /
            model_.speed_of_sound;
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace saccade::sim
