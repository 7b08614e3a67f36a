// saccade.io.text_source — text lines from a file, standard input or a local (Unix domain)
// socket, each optionally prefixed by its time in seconds ("12.5 this is the kitchen"): the
// stand-in for the spoken commands of the gist place recognition paper's interactive training
// (§4: the user guides the robot and names the rooms, "this is the kitchen").
//
// Ports:
//   in  `clock`  image, optional. Connected: the node is a filter clocked by it (e.g. the camera
//                image). Each clock packet releases every pending line whose time is at most the
//                packet's timestamp, as one text packet stamped with that timestamp; nothing
//                (SACCADE_NO_OUTPUT) when no line is due. On recordings and in simulation the
//                lines thus reach the graph at the same frames on every run and thread count.
//                Unconnected: the node is stepped like a source (below).
//   out `text`   text: the due lines in their order, separated by '\n', without time prefixes
// Params:
//   source      file|stdin|socket (default file)
//   path        path: the text file (file) or the socket to create and listen on (socket)
//   timestamps  auto|required|none (default auto). auto: a first word that is a number (12,
//               12.5, 1e2) is the line's time in seconds, a line without one takes the previous
//               line's time (file; 0 before the first) or is due at once (stdin, socket);
//               required: a line without a time is an error; none: the whole line is the text
//               and due at once
//   pace        bool (default false): source mode, file: hold each line until its time has
//               passed since start() on the wall clock (live mode); false releases the lines as
//               fast as asked with their own timestamps (replay mode merges them in time order)
//   frame_id    string (default "speech")
// Lines: '\n' or "\r\n" ends a line; blank lines and lines starting with '#' are skipped; a
// line of more than 65536 bytes is an error. A file is read and checked at create: a time that
// is negative, not finite or earlier than the previous line's is an error naming file:line. A
// bad line from stdin or a socket is logged (stdin:3, socket 'p' client 2 line 3) and dropped:
// speech recognizers produce noise and a run should not end for it.
// Source mode (clock unconnected): a file gives one packet per distinct time (lines of one time
// joined), stamped with it, then SACCADE_END_OF_STREAM; stdin and a socket give one packet per
// line as it arrives (non-blocking; SACCADE_TRY_AGAIN while nothing came), stamped with the
// line's time or else the wall-clock time since start(), but never earlier than the previous
// packet; stdin ends at end of file, a socket never (any number of clients may connect, one
// after the other or at once, e.g. `echo "this is the kitchen" | nc -U /tmp/speech.sock`). Use
// them in live mode; in replay a clock is the deterministic choice.
//
//   speech:
//     plugin: saccade.io.text_source
//     inputs: { clock: camera.image }
//     params: { path: teach_places.txt }
#include "io_support.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <fstream>
#include <optional>
#include <sstream>

namespace saccade::io {
namespace text_source_detail {

constexpr size_t kMaxLine = 65536;
constexpr int64_t kDueNow = INT64_MIN;  // a live line without a time: due at the next call

enum class Stamps { automatic, required, none };

struct Line {
  int64_t due_ns;
  std::string text;
};

std::string seconds_text(int64_t ns) {
  std::ostringstream out;
  out << double(ns) / 1e9;
  return out.str();
}

// The time prefix of `line` if its first word is a decimal number (sign, digits, one dot,
// exponent), with `rest` set to the text after it; nullopt otherwise.
std::optional<double> time_prefix(const std::string& line, std::string& rest) {
  size_t end = line.find_first_of(" \t");
  const std::string word = line.substr(0, end);
  size_t k = 0, digits = 0;
  if (k < word.size() && (word[k] == '+' || word[k] == '-')) ++k;
  while (k < word.size() && std::isdigit(static_cast<unsigned char>(word[k]))) ++k, ++digits;
  if (k < word.size() && word[k] == '.') {
    ++k;
    while (k < word.size() && std::isdigit(static_cast<unsigned char>(word[k]))) ++k, ++digits;
  }
  if (digits == 0) return std::nullopt;
  if (k < word.size() && (word[k] == 'e' || word[k] == 'E')) {
    size_t e = k + 1, exp_digits = 0;
    if (e < word.size() && (word[e] == '+' || word[e] == '-')) ++e;
    while (e < word.size() && std::isdigit(static_cast<unsigned char>(word[e]))) ++e, ++exp_digits;
    if (exp_digits == 0) return std::nullopt;
    k = e;
  }
  if (k != word.size()) return std::nullopt;
  const size_t text_at =
      end == std::string::npos ? std::string::npos : line.find_first_not_of(" \t", end);
  rest = text_at == std::string::npos ? "" : line.substr(text_at);
  return std::strtod(word.c_str(), nullptr);
}

// Parses one raw line (without its '\n'). Returns false for a line to skip (blank, comment);
// throws std::runtime_error with the problem (no location) for a bad one. `previous_ns` is the
// last timed line's time (nullopt before the first), checked for order and updated.
bool parse_line(std::string raw, Stamps stamps, bool live, std::optional<int64_t>& previous_ns,
                Line& out) {
  if (!raw.empty() && raw.back() == '\r') raw.pop_back();
  if (raw.size() > kMaxLine)
    throw std::runtime_error("line of " + std::to_string(raw.size()) + " bytes (at most " +
                             std::to_string(kMaxLine) + ")");
  const size_t first = raw.find_first_not_of(" \t");
  if (first == std::string::npos || raw[first] == '#') return false;
  const size_t last = raw.find_last_not_of(" \t");
  std::string line = raw.substr(first, last - first + 1);
  if (stamps == Stamps::none) {
    out = {live ? kDueNow : previous_ns.value_or(0), line};
    return true;
  }
  std::string rest;
  const std::optional<double> seconds = time_prefix(line, rest);
  if (!seconds) {
    if (stamps == Stamps::required)
      throw std::runtime_error("no time: a line must start with its time in seconds, e.g. "
                               "'12.5 this is the kitchen' (param 'timestamps' is required)");
    out = {live ? kDueNow : previous_ns.value_or(0), line};
    return true;
  }
  if (!std::isfinite(*seconds) || *seconds < 0 || *seconds > 9.2e9)
    throw std::runtime_error("time '" + line.substr(0, line.find_first_of(" \t")) +
                             "' is not a time in seconds from 0 to 9.2e9");
  const int64_t ns = static_cast<int64_t>(std::llround(*seconds * 1e9));
  if (previous_ns && ns < *previous_ns)
    throw std::runtime_error("time " + line.substr(0, line.find_first_of(" \t")) +
                             " s is earlier than the previous line's " +
                             seconds_text(*previous_ns) + " s");
  if (rest.empty()) throw std::runtime_error("a time without text");
  previous_ns = ns;
  out = {ns, rest};
  return true;
}

// A readable file descriptor split into lines as bytes arrive.
struct Stream {
  Stream(int descriptor, std::string label) : fd(descriptor), name(std::move(label)) {}
  int fd = -1;
  std::string name;  // for messages: "stdin", "socket 'p' client 2"
  std::string partial;
  uint64_t line_number = 0;
  bool open = true;
};

class TextSource : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.text_source")
        .name("Text line source")
        .version("1.0.0")
        .summary("Timed text lines (spoken-command stand-in) from a file, stdin or a local socket")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Gist place recognition paper, Section 4 (interactive training: 'this is the "
               "kitchen')")
        .kind(SACCADE_KIND_FILTER)
        .tags({"io", "source", "text", "speech"})
        .flags(SACCADE_NODE_STEPPED)
        .input(Port::image("clock")
                   .optional()
                   .doc("Any image stream (e.g. the camera): each packet releases the lines due "
                        "by its timestamp. Unconnected: the node is a source."))
        .output(Port::of("text", SACCADE_TYPE_TEXT)
                    .doc("The due lines without their time prefix, separated by newlines."))
        .param(Param::Enum("source", {"file", "stdin", "socket"}, "file")
                   .doc("Where the lines come from."))
        .param(Param::Path("path", "").doc(
            "The text file (source file) or the Unix socket to create (source socket)."))
        .param(Param::Enum("timestamps", {"auto", "required", "none"}, "auto")
                   .doc("auto: a leading number is the line's time in seconds; required: every "
                        "line has one; none: lines are plain text."))
        .param(Param::Bool("pace", false)
                   .doc("Source mode, file: release each line only once its time has passed "
                        "since start on the wall clock."))
        .param(Param::String("frame_id", "speech").doc("Frame id of every packet."));
  }

  explicit TextSource(const Params& p)
      : source_(p.get_enum_label("source")),
        path_(p.get_path("path")),
        stamps_(Stamps(p.get_enum("timestamps"))),
        pace_(p.get_bool("pace")),
        frame_id_(p.get_string("frame_id")) {
    if (source_ == "file") {
      read_file();
    } else if (source_ == "stdin") {
      streams_.emplace_back(0, "stdin");
    } else {
      listen_on_socket();
    }
  }
  ~TextSource() {
    for (Stream& s : streams_)
      if (s.fd > 0) ::close(s.fd);
    if (listener_ >= 0) {
      ::close(listener_);
      ::unlink(path_.c_str());
    }
  }

  void start() { started_ = std::chrono::steady_clock::now(); }
  void reset() {
    if (source_ == "file") next_ = 0;
  }

  saccade_status_t process(Context& ctx) {
    Input clock = ctx.input("clock");
    if (source_ != "file") poll_streams();
    if (clock.present()) return release_until(ctx, clock.latest().timestamp_ns());
    return source_ == "file" ? next_file_group(ctx) : next_live_line(ctx);
  }

 private:
  void read_file() {
    if (path_.empty())
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "param 'path': source 'file' needs a text file");
    std::error_code ec;
    if (!fs::is_regular_file(path_, ec))
      throw Error(SACCADE_ERROR_IO, "text_source: '" + path_ + "': no such file");
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw Error(SACCADE_ERROR_IO, "text_source: '" + path_ + "': cannot read it");
    std::string raw;
    std::optional<int64_t> previous;
    for (uint64_t number = 1; std::getline(in, raw); ++number) {
      Line line;
      try {
        if (parse_line(raw, stamps_, false, previous, line)) lines_.push_back(std::move(line));
      } catch (const std::runtime_error& e) {
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    path_ + ":" + std::to_string(number) + ": " + e.what());
      }
    }
  }

  void listen_on_socket() {
    if (path_.empty())
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "param 'path': source 'socket' needs the socket's file path");
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    if (path_.size() >= sizeof address.sun_path)
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "param 'path': '" + path_ + "' is longer than a Unix socket path may be (" +
                      std::to_string(sizeof address.sun_path - 1) + " bytes)");
    std::memcpy(address.sun_path, path_.c_str(), path_.size());
    struct stat st {};
    if (::lstat(path_.c_str(), &st) == 0) {
      if (!S_ISSOCK(st.st_mode))
        throw Error(SACCADE_ERROR_IO, "text_source: '" + path_ + "' exists and is not a socket");
      ::unlink(path_.c_str());  // a socket left behind by an earlier run
    }
    listener_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (listener_ < 0 ||
        ::bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        ::listen(listener_, 8) != 0) {
      const std::string why = std::strerror(errno);
      if (listener_ >= 0) ::close(listener_);
      listener_ = -1;
      throw Error(SACCADE_ERROR_IO, "text_source: cannot listen on socket '" + path_ + "': " + why);
    }
  }

  // Reads whatever the streams hold now, without blocking; complete lines go to `lines_`.
  void poll_streams() {
    if (listener_ >= 0)
      for (;;) {
        const int fd = ::accept4(listener_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        streams_.emplace_back(fd, "socket '" + path_ + "' client " + std::to_string(++clients_));
      }
    char buffer[4096];
    for (Stream& s : streams_) {
      while (s.open) {
        pollfd pfd{s.fd, POLLIN, 0};
        if (::poll(&pfd, 1, 0) <= 0) break;
        const ssize_t got = ::read(s.fd, buffer, sizeof buffer);
        if (got < 0 && (errno == EAGAIN || errno == EINTR)) break;
        if (got <= 0) {  // end of file, or a broken connection
          if (!s.partial.empty()) take_line(s, std::exchange(s.partial, {}));
          s.open = false;
          break;
        }
        s.partial.append(buffer, size_t(got));
        for (size_t nl; (nl = s.partial.find('\n')) != std::string::npos;) {
          std::string raw = s.partial.substr(0, nl);
          s.partial.erase(0, nl + 1);
          take_line(s, std::move(raw));
        }
        if (s.partial.size() > kMaxLine) {
          warn("text_source: " + s.name + " line " + std::to_string(s.line_number + 1) +
               ": longer than " + std::to_string(kMaxLine) + " bytes, dropped");
          s.partial.clear();
        }
      }
    }
    for (auto it = streams_.begin(); it != streams_.end();)
      if (!it->open) {
        if (it->fd > 0) ::close(it->fd);
        it = streams_.erase(it);
      } else {
        ++it;
      }
  }

  void take_line(Stream& s, std::string raw) {
    ++s.line_number;
    Line line;
    try {
      if (parse_line(std::move(raw), stamps_, true, live_previous_, line))
        lines_.push_back(std::move(line));
    } catch (const std::runtime_error& e) {
      warn("text_source: " + s.name + " line " + std::to_string(s.line_number) + ": " + e.what() +
           "; dropped");
    }
  }

  // Clock mode: every pending line due by `t`.
  saccade_status_t release_until(Context& ctx, int64_t t) {
    const size_t begin = next_;
    while (next_ < lines_.size() && (lines_[next_].due_ns == kDueNow || lines_[next_].due_ns <= t))
      ++next_;
    return emit(ctx, begin, next_, t);
  }

  // Source mode, file: the lines of the next time.
  saccade_status_t next_file_group(Context& ctx) {
    if (next_ >= lines_.size()) return SACCADE_END_OF_STREAM;
    const int64_t t = lines_[next_].due_ns;
    if (pace_ && elapsed_ns() < t) return SACCADE_TRY_AGAIN;
    const size_t begin = next_;
    while (next_ < lines_.size() && lines_[next_].due_ns == t) ++next_;
    return emit(ctx, begin, next_, t);
  }

  // Source mode, stdin or socket: the next line that arrived.
  saccade_status_t next_live_line(Context& ctx) {
    if (next_ >= lines_.size()) {
      if (source_ == "stdin" && streams_.empty()) return SACCADE_END_OF_STREAM;
      return SACCADE_TRY_AGAIN;
    }
    int64_t t = lines_[next_].due_ns == kDueNow ? elapsed_ns() : lines_[next_].due_ns;
    t = std::max(t, last_live_stamp_);  // a source's timestamps never go back
    last_live_stamp_ = t;
    ++next_;
    return emit(ctx, next_ - 1, next_, t);
  }

  saccade_status_t emit(Context& ctx, size_t begin, size_t end, int64_t t) {
    if (begin == end) return SACCADE_NO_OUTPUT;
    std::string text;
    for (size_t k = begin; k < end; ++k) text += (k > begin ? "\n" : "") + lines_[k].text;
    Output<saccade_text_t> out = ctx.set_text("text", text);
    out.packet->timestamp_ns = t;
    set_frame_id(out.packet, frame_id_);
    if (source_ != "file") {  // live lines are not kept once released
      lines_.erase(lines_.begin(), lines_.begin() + std::ptrdiff_t(next_));
      next_ = 0;
    }
    return SACCADE_OK;
  }

  int64_t elapsed_ns() const {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() -
                                                                started_)
        .count();
  }

  std::string source_, path_;
  Stamps stamps_;
  bool pace_;
  std::string frame_id_;
  std::vector<Line> lines_;  // file: all lines; live: those not yet released
  size_t next_ = 0;          // the first line not yet released
  std::vector<Stream> streams_;
  int listener_ = -1;
  uint64_t clients_ = 0;
  std::optional<int64_t> live_previous_;
  int64_t last_live_stamp_ = 0;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

}  // namespace text_source_detail

SACCADE_NODE_CLASS(text_source_node, text_source_detail::TextSource)

}  // namespace saccade::io
