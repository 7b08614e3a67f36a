// The PTU ASCII protocol: command formatting, reply and command parsing, and the client's
// request/reply exchange over a ByteLink (see ptu_protocol.hpp for the wire format).
#include "ptu_protocol.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>

namespace saccade::device {

int32_t ptu_counts_from_deg(double degrees, double arcsec_per_count) {
  if (!(arcsec_per_count > 0) || !std::isfinite(degrees))
    throw std::invalid_argument("PTU: cannot convert " + std::to_string(degrees) +
                                " deg to counts at " + std::to_string(arcsec_per_count) +
                                " arcsec per count");
  return int32_t(std::lround(degrees * 3600.0 / arcsec_per_count));
}

double ptu_deg_from_counts(int64_t counts, double arcsec_per_count) {
  return double(counts) * arcsec_per_count / 3600.0;
}

std::string format_ptu_command(std::string_view mnemonic, std::optional<int64_t> argument) {
  std::string s(mnemonic);
  if (argument) s += std::to_string(*argument);
  s += ' ';
  return s;
}

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

}  // namespace

std::optional<PtuReply> parse_ptu_reply_line(std::string_view line) {
  // The last marker: replies hold none in their text, so whatever precedes it (an echo, bytes
  // of a reply cut short, line noise) is not part of this reply.
  const size_t at = line.find_last_of("*!");
  if (at == std::string_view::npos) return std::nullopt;
  PtuReply r;
  r.ok = line[at] == '*';
  r.skipped = at;
  r.text = std::string(trim(line.substr(at + 1)));
  return r;
}

std::optional<double> ptu_reply_number(std::string_view text) {
  for (size_t k = 0; k < text.size(); ++k) {
    const bool sign = (text[k] == '-' || text[k] == '+') && k + 1 < text.size() &&
                      std::isdigit(static_cast<unsigned char>(text[k + 1]));
    if (!sign && !std::isdigit(static_cast<unsigned char>(text[k]))) continue;
    size_t begin = k + (text[k] == '+' ? 1 : 0);
    double value = 0;
    const auto [end, ec] = std::from_chars(text.data() + begin, text.data() + text.size(), value);
    if (ec == std::errc()) return value;
    (void)end;
    return std::nullopt;
  }
  return std::nullopt;
}

std::optional<int64_t> ptu_reply_integer(std::string_view text) {
  const auto v = ptu_reply_number(text);
  if (!v || *v != std::floor(*v) || std::abs(*v) > 9.0e15) return std::nullopt;
  return int64_t(*v);
}

void PtuLineSplitter::feed(const uint8_t* data, size_t size) {
  for (size_t k = 0; k < size; ++k) {
    const char c = char(data[k]);
    if (c == '\r') continue;
    if (c == '\n') {
      current_ = 0;
    } else if (current_ >= max_line_) {
      // Garbage without line ends: drop the line so far rather than grow without bound.
      buffer_.resize(buffer_.size() - current_);
      current_ = 0;
      ++overlong_;
    }
    if (c != '\n') ++current_;
    buffer_ += c;
  }
}

std::optional<std::string> PtuLineSplitter::next_line() {
  const size_t nl = buffer_.find('\n');
  if (nl == std::string::npos) return std::nullopt;
  std::string line = buffer_.substr(0, nl);
  buffer_.erase(0, nl + 1);
  return line;
}

std::optional<PtuCommand> parse_ptu_command(std::string_view token) {
  size_t k = 0;
  while (k < token.size() && std::isalpha(static_cast<unsigned char>(token[k]))) ++k;
  if (k == 0) return std::nullopt;
  PtuCommand c;
  c.token = std::string(token);
  c.mnemonic.reserve(k);
  for (size_t i = 0; i < k; ++i)
    c.mnemonic += char(std::toupper(static_cast<unsigned char>(token[i])));
  std::string_view rest = token.substr(k);
  if (rest.empty()) return c;
  if (rest.front() == '+') rest.remove_prefix(1);
  if (rest.empty() || rest == "-") return std::nullopt;
  int64_t value = 0;
  const auto [end, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), value);
  if (ec != std::errc() || end != rest.data() + rest.size()) return std::nullopt;
  c.argument = value;
  return c;
}

void PtuCommandSplitter::feed(const uint8_t* data, size_t size) {
  for (size_t k = 0; k < size; ++k) {
    const char c = char(data[k]);
    if (c == ' ' || c == '\r' || c == '\n') {
      current_ = 0;
    } else if (current_ >= max_token_) {
      // Longer than any command: cut to its first bytes, still one (illegal) token, and the
      // buffer does not grow on a stream of garbage.
      continue;
    } else {
      ++current_;
    }
    buffer_ += c;
  }
}

std::optional<std::string> PtuCommandSplitter::next_token() {
  while (true) {
    const size_t end = buffer_.find_first_of(" \r\n");
    if (end == std::string::npos) return std::nullopt;
    std::string token = buffer_.substr(0, end);
    buffer_.erase(0, end + 1);
    if (!token.empty()) return token;
  }
}

// --- client ----------------------------------------------------------------------------------

PtuClient::PtuClient(ByteLink& link, std::chrono::milliseconds reply_timeout, int attempts)
    : link_(link), reply_timeout_(reply_timeout), attempts_(std::max(1, attempts)) {}

std::string PtuClient::where() const { return "PTU " + link_.address().text; }

std::string PtuClient::exchange(const std::string& sent, std::chrono::milliseconds timeout) {
  // Bytes still pending belong to an earlier exchange that failed (a late or cut reply): they
  // must not be taken for this command's reply.
  link_.discard_input();
  lines_.clear();
  link_.write_all(reinterpret_cast<const uint8_t*>(sent.data()), sent.size(), timeout);
  const std::string shown(trim(sent));
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  uint8_t buffer[256];
  while (true) {
    while (auto line = lines_.next_line()) {
      auto reply = parse_ptu_reply_line(*line);
      if (!reply) {
        ++discarded_lines_;
        continue;
      }
      if (reply->skipped > 0 && echo_off_) ++noisy_replies_;
      if (!reply->ok)
        throw PtuError(where() + ": command '" + shown + "' refused: " +
                           (reply->text.empty() ? "(no message)" : reply->text),
                       shown, reply->text);
      return reply->text;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline)
      throw PtuTimeout(where() + ": no reply to '" + shown + "' within " +
                       std::to_string(timeout.count()) +
                       " ms (is the unit powered, the baud rate right and the unit not busy?)");
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
                      std::chrono::milliseconds(1);
    const size_t n = link_.read_some(buffer, sizeof buffer, left);
    lines_.feed(buffer, n);
  }
}

template <class Check>
std::string PtuClient::exchange_checked(const std::string& sent, std::chrono::milliseconds timeout,
                                        Check&& check) {
  for (int attempt = 1;; ++attempt) {
    try {
      std::string text = exchange(sent, timeout);
      check(text);
      return text;
    } catch (const PtuTimeout&) {
      ++timeouts_;
      if (attempt >= attempts_) throw;
      drain(reply_timeout_);  // the late reply, if it comes, must not answer the next command
    } catch (const PtuError&) {
      ++error_replies_;
      if (attempt >= attempts_) throw;
    } catch (const PtuBadReply&) {
      ++bad_replies_;
      if (attempt >= attempts_) throw;
      drain(reply_timeout_);
    }
  }
}

std::string PtuClient::command(std::string_view text) {
  return exchange_checked(std::string(trim(text)) + " ", reply_timeout_, [](const std::string&) {});
}

std::string PtuClient::command(std::string_view mnemonic, std::optional<int64_t> argument) {
  return exchange_checked(format_ptu_command(mnemonic, argument), reply_timeout_,
                          [](const std::string&) {});
}

int64_t PtuClient::query_integer(std::string_view mnemonic) {
  const std::string text =
      exchange_checked(format_ptu_command(mnemonic), reply_timeout_, [&](const std::string& t) {
        if (!ptu_reply_integer(t))
          throw PtuBadReply(where() + ": the reply to '" + std::string(mnemonic) +
                            "' holds no integer: '" + t + "'");
      });
  return *ptu_reply_integer(text);
}

void PtuClient::initialize() {
  // A unit that was echoing or still answering an earlier command: let it fall quiet.
  echo_off_ = false;
  drain(std::chrono::milliseconds(30));
  command("ED", std::nullopt);  // echo off: replies only
  echo_off_ = true;
  command("FT", std::nullopt);  // terse feedback: "* 1000"
  command("I", std::nullopt);   // immediate execution of position commands
  const auto resolution = [&](std::string_view m) {
    const std::string text =
        exchange_checked(format_ptu_command(m), reply_timeout_, [&](const std::string& t) {
          const auto v = ptu_reply_number(t);
          if (!v || !(*v > 0) || *v > 3600 * 10)
            throw PtuBadReply(where() + ": the reply to '" + std::string(m) +
                              "' is not a resolution in seconds of arc per position: '" + t + "'");
        });
    return *ptu_reply_number(text);
  };
  pan_arcsec_ = resolution("PR");
  tilt_arcsec_ = resolution("TR");
  const auto limit = [&](std::string_view m) {
    const int64_t v = query_integer(m);
    if (v < INT32_MIN || v > INT32_MAX)
      throw PtuBadReply(where() + ": limit '" + std::string(m) + "' out of range: " +
                        std::to_string(v));
    return int32_t(v);
  };
  pan_min_ = limit("PN");
  pan_max_ = limit("PX");
  tilt_min_ = limit("TN");
  tilt_max_ = limit("TX");
  if (pan_min_ > pan_max_ || tilt_min_ > tilt_max_)
    throw PtuBadReply(where() + ": the unit reports inverted limits (pan " + std::to_string(pan_min_) +
                      ".." + std::to_string(pan_max_) + ", tilt " + std::to_string(tilt_min_) +
                      ".." + std::to_string(tilt_max_) + ")");
}

void PtuClient::drain(std::chrono::milliseconds quiet) {
  uint8_t buffer[256];
  const auto until = std::chrono::steady_clock::now() + 4 * quiet;
  while (std::chrono::steady_clock::now() < until && link_.read_some(buffer, sizeof buffer, quiet) > 0) {
  }
  lines_.clear();
}

void PtuClient::reset(std::chrono::milliseconds timeout) {
  exchange_checked(format_ptu_command("R"), timeout, [](const std::string&) {});
}

void PtuClient::set_speed_counts(int32_t pan_cps, int32_t tilt_cps) {
  command("PS", std::max(1, pan_cps));
  command("TS", std::max(1, tilt_cps));
}

void PtuClient::set_speed_deg(double pan_dps, double tilt_dps) {
  set_speed_counts(pan_counts(pan_dps), tilt_counts(tilt_dps));
}

void PtuClient::move_pan_counts(int32_t pan) { command("PP", pan); }
void PtuClient::move_tilt_counts(int32_t tilt) { command("TP", tilt); }

void PtuClient::move_to_counts(int32_t pan, int32_t tilt) {
  move_pan_counts(pan);
  move_tilt_counts(tilt);
}

void PtuClient::move_to_deg(double pan, double tilt) {
  move_to_counts(pan_counts(pan), tilt_counts(tilt));
}

std::pair<int32_t, int32_t> PtuClient::position_counts() {
  const int64_t pan = query_integer("PP");
  const int64_t tilt = query_integer("TP");
  return {int32_t(pan), int32_t(tilt)};
}

void PtuClient::await(std::chrono::milliseconds timeout) {
  exchange_checked(format_ptu_command("A"), timeout, [](const std::string&) {});
}

}  // namespace saccade::device
