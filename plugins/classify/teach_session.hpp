// Interactive training of a classifier by text commands (the gist place recognition paper §4:
// the user names the room the robot is in, "this is the kitchen"; the robot collects the views
// and learns them). The grammar, one command per line, keywords in any case:
//   this is the <label> | this is a <label> | this is <label> | label <name>
//       start collecting every frame's feature row under that label (until the next command)
//   stop                 end collecting
//   retrain | train      fit on every row collected so far (the node's own fitting)
// A label is the rest of the line as written, runs of blanks made one, a final . ! or ? cut.
// Other lines are logged and ignored: speech recognition is noisy and a run should go on.
// Plain C++ over the plugin layer; the node owns the fitting (adaboost.cpp).
#pragma once

#include <saccade/plugin.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace saccade::classify {

struct TeachCommand {
  enum Kind { label, stop, retrain, unknown } kind = unknown;
  std::string name;  // label: the class
};

// One line of the grammar above.
inline TeachCommand parse_teach_command(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words, lowered;
  for (std::string w; in >> w;) {
    words.push_back(w);
    std::string l = w;
    std::transform(l.begin(), l.end(), l.begin(), [](unsigned char c) { return std::tolower(c); });
    lowered.push_back(l);
  }
  if (!words.empty()) {  // a final . ! ? belongs to the sentence, not to the last word
    std::string& last = words.back();
    while (!last.empty() && (last.back() == '.' || last.back() == '!' || last.back() == '?'))
      last.pop_back();
    lowered.back().resize(last.size());
    if (last.empty()) words.pop_back(), lowered.pop_back();
  }
  auto rest = [&](size_t from) {
    std::string s;
    for (size_t k = from; k < words.size(); ++k) s += (k > from ? " " : "") + words[k];
    return s;
  };
  TeachCommand c;
  if (words.size() == 1 && lowered[0] == "stop") {
    c.kind = TeachCommand::stop;
  } else if (words.size() == 1 && (lowered[0] == "retrain" || lowered[0] == "train")) {
    c.kind = TeachCommand::retrain;
  } else if (words.size() >= 2 && lowered[0] == "label") {
    c = {TeachCommand::label, rest(1)};
  } else if (words.size() >= 3 && lowered[0] == "this" && lowered[1] == "is") {
    const bool article = words.size() >= 4 && (lowered[2] == "the" || lowered[2] == "a" ||
                                                lowered[2] == "an");
    c = {TeachCommand::label, rest(article ? 3 : 2)};
  }
  return c;
}

// The rows collected under spoken labels, kept across retrains (each fit uses all of them).
// Classes are the labels in the order their first row came; a label announced but never given
// a row is not a class.
class TeachSession {
 public:
  // Applies the commands of the `teach` input's packet, once per packet (under sync latest the
  // same packet comes again with later frames). Returns the number of retrain commands in it.
  int take(const Input& teach, const std::function<void(const std::string&)>& log) {
    if (!teach.present()) return 0;
    const Packet p = teach.latest();
    if (seen_ && p.seq() == last_seq_ && p.timestamp_ns() == last_timestamp_) return 0;
    seen_ = true;
    last_seq_ = p.seq();
    last_timestamp_ = p.timestamp_ns();
    const saccade_text_t& t = p.text();
    if (t.length > 0 && !t.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'teach': text without data");
    std::istringstream lines(std::string(t.data ? t.data : "", t.length));
    int retrains = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      const TeachCommand c = parse_teach_command(line);
      switch (c.kind) {
        case TeachCommand::label:
          if (c.name.size() >= SACCADE_NAME_SIZE) {
            log("teach: label '" + c.name + "' is longer than " +
                std::to_string(SACCADE_NAME_SIZE - 1) + " bytes (a score's name); ignored");
            break;
          }
          active_ = c.name;
          log("teach: collecting '" + active_ + "'");
          break;
        case TeachCommand::stop:
          if (!active_.empty()) log("teach: stopped collecting '" + active_ + "'");
          active_.clear();
          break;
        case TeachCommand::retrain: ++retrains; break;
        case TeachCommand::unknown:
          log("teach: ignored '" + line +
              "' (commands: this is the <label>, label <name>, stop, retrain)");
          break;
      }
    }
    return retrains;
  }

  bool collecting() const { return !active_.empty(); }
  // Whether a `teach` packet has come.
  bool seen() const { return seen_; }

  // Adds a row of `width` values under the active label. Refused: a width other than the first
  // row's, a non-finite value.
  void add(const float* row, uint32_t width) {
    if (width == 0) throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': empty feature row");
    if (width_ == 0) width_ = width;
    if (width != width_)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'features': " + std::to_string(width) +
                      " values, the first taught row had " + std::to_string(width_));
    for (uint32_t j = 0; j < width; ++j)
      if (!std::isfinite(row[j]))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'features': element " + std::to_string(j) + " is not finite");
    const auto at = std::find(classes_.begin(), classes_.end(), active_);
    labels_.push_back(uint32_t(at - classes_.begin()));
    if (at == classes_.end()) classes_.push_back(active_), counts_.push_back(0);
    ++counts_[labels_.back()];
    samples_.insert(samples_.end(), row, row + width);
  }

  // "kitchen 40, hallway 12": rows per class.
  std::string summary() const {
    std::string s;
    for (size_t u = 0; u < classes_.size(); ++u)
      s += (u ? ", " : "") + classes_[u] + " " + std::to_string(counts_[u]);
    return s.empty() ? "no rows" : s;
  }

  const std::vector<std::string>& classes() const { return classes_; }
  const std::vector<float>& samples() const { return samples_; }
  const std::vector<uint32_t>& labels() const { return labels_; }
  uint32_t width() const { return width_; }

 private:
  std::string active_;
  std::vector<std::string> classes_;
  std::vector<uint32_t> counts_;
  std::vector<float> samples_;  // row-major, width_ values a row
  std::vector<uint32_t> labels_;
  uint32_t width_ = 0;
  bool seen_ = false;
  uint64_t last_seq_ = 0;
  int64_t last_timestamp_ = 0;
};

}  // namespace saccade::classify
