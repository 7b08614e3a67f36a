// Helpers shared by the I/O nodes: listing the files of a folder or glob in a stable order,
// reading a timestamp from a file name, expanding an output file name pattern with a sequence
// number, creating output directories, and setting a packet's frame id.
#pragma once

#include <saccade/plugin.hpp>

#include <fnmatch.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <vector>

namespace saccade::io {

namespace fs = std::filesystem;

// Lower-case extension with its dot (".png"), "" if none.
inline std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

inline bool has_wildcard(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

// The files `spec` names, sorted by name: a folder (its regular files whose extension is one of
// `extensions`), a glob in the last path component ("frames/*.png"), or one file. Throws
// saccade::Error (IO) naming `what` and the path when nothing matches.
inline std::vector<fs::path> list_files(const std::string& spec,
                                        const std::set<std::string>& extensions,
                                        const std::string& what) {
  std::vector<fs::path> files;
  const fs::path p(spec);
  std::error_code ec;
  if (spec.empty()) throw Error(SACCADE_ERROR_INVALID_ARGUMENT, what + ": path is empty");
  if (has_wildcard(p.filename().string())) {
    const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (has_wildcard(dir.string()))
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  what + " '" + spec + "': wildcards are allowed in the file name only");
    if (!fs::is_directory(dir, ec))
      throw Error(SACCADE_ERROR_IO, what + " '" + spec + "': no such directory '" +
                                        dir.string() + "'");
    const std::string pattern = p.filename().string();
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file(ec) &&
          fnmatch(pattern.c_str(), e.path().filename().c_str(), 0) == 0)
        files.push_back(e.path());
    if (files.empty())
      throw Error(SACCADE_ERROR_IO, what + " '" + spec + "': no file matches the pattern");
  } else if (fs::is_directory(p, ec)) {
    for (const auto& e : fs::directory_iterator(p, ec))
      if (e.is_regular_file(ec) && extensions.count(lower_extension(e.path())))
        files.push_back(e.path());
    if (files.empty()) {
      std::string list;
      for (const auto& x : extensions) list += (list.empty() ? "" : " ") + x;
      throw Error(SACCADE_ERROR_IO,
                  what + " '" + spec + "': the folder holds no file ending in " + list);
    }
  } else if (fs::is_regular_file(p, ec)) {
    files.push_back(p);
  } else {
    throw Error(SACCADE_ERROR_IO, what + " '" + spec + "': no such file or directory");
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The last run of decimal digits in the file's stem ("cam_1700000000123.png" → 1700000000123),
// or nothing.
inline std::optional<int64_t> last_number_in_name(const fs::path& file) {
  const std::string stem = file.stem().string();
  size_t end = stem.size();
  while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
  if (end == 0) return std::nullopt;
  size_t begin = end;
  while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
  const std::string digits = stem.substr(begin, end - begin);
  if (digits.size() > 18) return std::nullopt;  // would overflow int64
  return std::stoll(digits);
}

// An output file name with number placeholders:
//   {index} {index:06}          frames written by this node, from 0 (zero-padded to 6 digits)
//   {seq} {seq:06}              the packet's sequence number
//   {timestamp_ns} {timestamp_ns:019}  the packet's timestamp
//   %d %06d                     printf style, same as {index}
// At least one placeholder is required so that frames do not overwrite each other.
class FilePattern {
 public:
  FilePattern() = default;
  // `what` names the node in messages. Throws std::invalid_argument on a bad pattern.
  FilePattern(const std::string& pattern, const std::string& what) : pattern_(pattern) {
    if (pattern.empty()) throw std::invalid_argument(what + ": path pattern is empty");
    size_t i = 0;
    std::string literal;
    while (i < pattern.size()) {
      const char c = pattern[i];
      if (c == '{') {
        const size_t close = pattern.find('}', i);
        if (close == std::string::npos)
          throw std::invalid_argument(what + ": path pattern '" + pattern +
                                      "': '{' without a closing '}'");
        const std::string body = pattern.substr(i + 1, close - i - 1);
        Piece piece;
        const size_t colon = body.find(':');
        const std::string name = body.substr(0, colon);
        if (name == "index") piece.field = Field::Index;
        else if (name == "seq") piece.field = Field::Seq;
        else if (name == "timestamp_ns") piece.field = Field::Timestamp;
        else
          throw std::invalid_argument(what + ": path pattern '" + pattern +
                                      "': unknown placeholder '{" + body +
                                      "}' (known: {index}, {seq}, {timestamp_ns}, with an "
                                      "optional width such as {index:06})");
        if (colon != std::string::npos) piece.width = parse_width(body.substr(colon + 1), what);
        flush(literal);
        pieces_.push_back(piece);
        i = close + 1;
      } else if (c == '%') {
        if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
          literal += '%';
          i += 2;
          continue;
        }
        size_t j = i + 1;
        while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
        if (j >= pattern.size() || pattern[j] != 'd')
          throw std::invalid_argument(what + ": path pattern '" + pattern +
                                      "': only %d, %0Nd and %% are understood after '%'");
        Piece piece;
        piece.field = Field::Index;
        if (j > i + 1) piece.width = parse_width(pattern.substr(i + 1, j - i - 1), what);
        flush(literal);
        pieces_.push_back(piece);
        i = j + 1;
      } else {
        literal += c;
        ++i;
      }
    }
    flush(literal);
    bool numbered = false;
    for (const auto& p : pieces_) numbered = numbered || p.field != Field::Literal;
    if (!numbered)
      throw std::invalid_argument(
          what + ": path pattern '" + pattern +
          "' has no number placeholder ({index}, {seq}, {timestamp_ns} or %06d): every frame "
          "would overwrite the same file");
  }

  const std::string& pattern() const { return pattern_; }

  // The file name for one frame, written into `out` (its capacity is reused).
  void format(uint64_t index, uint64_t seq, int64_t timestamp_ns, std::string& out) const {
    out.clear();
    char number[32];
    for (const auto& p : pieces_) {
      if (p.field == Field::Literal) {
        out += p.text;
        continue;
      }
      if (p.field == Field::Timestamp)
        std::snprintf(number, sizeof number, "%0*lld", p.width,
                      static_cast<long long>(timestamp_ns));
      else
        std::snprintf(number, sizeof number, "%0*llu", p.width,
                      static_cast<unsigned long long>(p.field == Field::Index ? index : seq));
      out += number;
    }
  }

 private:
  enum class Field { Literal, Index, Seq, Timestamp };
  struct Piece {
    Field field = Field::Literal;
    int width = 0;
    std::string text;
  };
  int parse_width(const std::string& s, const std::string& what) const {
    if (s.empty() || s.size() > 2 ||
        !std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); }))
      throw std::invalid_argument(what + ": path pattern '" + pattern_ + "': bad width '" + s +
                                  "' (use 1 or 2 digits, e.g. 06)");
    return std::stoi(s);
  }
  void flush(std::string& literal) {
    if (literal.empty()) return;
    Piece p;
    p.text = literal;
    pieces_.push_back(p);
    literal.clear();
  }
  std::string pattern_;
  std::vector<Piece> pieces_;
};

// Creates the folder that will hold `file` (and its parents). Throws saccade::Error (IO) naming
// the folder when that fails.
inline void create_parent_directories(const fs::path& file, const std::string& what) {
  const fs::path dir = file.parent_path();
  if (dir.empty()) return;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  fs::create_directories(dir, ec);
  if (ec)
    throw Error(SACCADE_ERROR_IO,
                what + ": cannot create directory '" + dir.string() + "': " + ec.message());
}

// Copies `id` into the packet's frame id (truncated to fit).
inline void set_frame_id(saccade_packet_t* packet, const std::string& id) {
  std::snprintf(packet->frame_id, SACCADE_FRAME_ID_SIZE, "%s", id.c_str());
}

// Time of frame `index` at a constant rate.
inline int64_t frame_time_ns(uint64_t index, double fps) {
  return static_cast<int64_t>(static_cast<long double>(index) * 1e9L / fps + 0.5L);
}

// The files of a file-per-packet source in playback order, with their timestamps: at a constant
// `fps`, or ("name_ns" / "name_us" / "name_ms") from the last number in each file name, files
// then sorted by it. When looping, name timestamps keep increasing by the sequence's span plus
// one mean step per pass.
class FileSequence {
 public:
  struct Item {
    const fs::path* file;
    int64_t timestamp_ns;
  };

  FileSequence(const std::string& spec, const std::set<std::string>& extensions,
               const std::string& timestamps, double fps, bool loop, const std::string& what)
      : fps_(fps), loop_(loop), from_names_(timestamps != "fps") {
    const int64_t unit = timestamps == "name_ms" ? 1000000 : timestamps == "name_us" ? 1000 : 1;
    for (auto& f : list_files(spec, extensions, what)) {
      int64_t t = 0;
      if (from_names_) {
        const auto n = last_number_in_name(f);
        if (!n)
          throw std::invalid_argument(what + ": '" + f.string() + "': timestamps = " +
                                      timestamps + " needs digits in the file name");
        t = *n * unit;
      }
      frames_.push_back({std::move(f), t});
    }
    if (from_names_ && !frames_.empty()) {
      std::stable_sort(frames_.begin(), frames_.end(),
                       [](const Frame& a, const Frame& b) { return a.timestamp_ns < b.timestamp_ns; });
      const int64_t span = frames_.back().timestamp_ns - frames_.front().timestamp_ns;
      const int64_t step = frames_.size() > 1 ? span / int64_t(frames_.size() - 1) : 0;
      loop_shift_ns_ = span + std::max<int64_t>(step, 1);
    }
  }

  size_t size() const { return frames_.size(); }

  // The next file, or nothing at the end (never when looping).
  std::optional<Item> next() {
    if (next_ >= frames_.size()) {
      if (!loop_ || frames_.empty()) return std::nullopt;
      next_ = 0;
      ++pass_;
    }
    const Frame& f = frames_[next_++];
    const int64_t t = from_names_ ? f.timestamp_ns + pass_ * loop_shift_ns_ : frame_time_ns(emitted_, fps_);
    ++emitted_;
    return Item{&f.file, t};
  }

  void rewind() {
    next_ = 0;
    pass_ = 0;
    emitted_ = 0;
  }

 private:
  struct Frame {
    fs::path file;
    int64_t timestamp_ns;
  };
  double fps_;
  bool loop_;
  bool from_names_;
  std::vector<Frame> frames_;
  int64_t loop_shift_ns_ = 0;
  size_t next_ = 0;
  int64_t pass_ = 0;
  uint64_t emitted_ = 0;
};

}  // namespace saccade::io
