// saccade.filter.majority_vote — majority vote of a per-frame class label over several frame
// windows at once (the gist place recognition paper §3.2: "we average the final class decision
// over a multi staged frame window (e.g. 5, 10 and 20 frames) using a majority voting scheme";
// §3.3: the confidence values are averaged over the same windows).
//
// Ports: in  `label`       text, one frame's label (one line; the empty text is a label too)
//        in  `confidence`  vector, optional: a per-frame vector to average (e.g. the rejection
//                          vector of saccade.classify.reject), the same length every frame
//        →  out `voted`            text: the voted label
//           out `agreement`        vector W + 1: `window<n>` = the fraction of window n's
//                                  frames that carry that window's winner, then `confidence` =
//                                  the mean over the windows of the fraction of their frames
//                                  carrying the voted label
//           out `mean_confidence`  vector D (only when `confidence` came in): element-wise
//                                  mean over the windows of each window's mean, named as this
//                                  frame's input
// Params:
//   windows  float list of integers in [1, 100000], default [5, 10, 20]: window lengths in
//            frames, distinct (outputs in ascending order)
// Voting: window n holds the last n frames (all frames so far while fewer than n were seen).
// Its winner is the label with the most frames in it; a tie goes to the label seen most
// recently. The voted label is the one that wins the most windows; a tie goes to the winner of
// the shortest window among the tied labels. reset forgets every frame.
//
//   place_vote:
//     plugin: saccade.filter.majority_vote
//     inputs: { label: rejection.class, confidence: rejection.rejection }
//     params: { windows: [5, 10, 20] }
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace saccade::filter {
namespace majority_vote_detail {

constexpr double kLongestWindow = 100000;

std::vector<size_t> window_lengths(const std::vector<double>& list) {
  if (list.empty()) throw std::invalid_argument("param 'windows': give at least one window");
  std::vector<size_t> out;
  for (double w : list) {
    if (!(w >= 1 && w <= kLongestWindow && w == std::floor(w)))
      throw std::invalid_argument("param 'windows': " + std::to_string(w) +
                                  " is not a whole number of frames in [1, 100000]");
    out.push_back(size_t(w));
  }
  std::sort(out.begin(), out.end());
  for (size_t k = 1; k < out.size(); ++k)
    if (out[k] == out[k - 1])
      throw std::invalid_argument("param 'windows': window " + std::to_string(out[k]) +
                                  " twice");
  return out;
}

struct Frame {
  std::string label;
  bool has_confidence = false;
  std::vector<float> confidence;
};

class MajorityVote : public Node {
 public:
  static Description describe() {
    return Description("saccade.filter.majority_vote")
        .name("Multi-window majority vote")
        .version("1.0.0")
        .summary("Majority vote of a per-frame label over several frame windows (5, 10, 20), "
                 "with the windows' agreement as confidence")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Gist place recognition with active vision (BIRON), Sections 3.2-3.3")
        .tags({"filter", "temporal", "classification"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("label", SACCADE_TYPE_TEXT).doc("This frame's label (one line)."))
        .input(Port::of("confidence", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("A per-frame vector averaged over the windows."))
        .output(Port::of("voted", SACCADE_TYPE_TEXT)
                    .doc("The label winning the most windows (ties: the shortest window's)."))
        .output(Port::of("agreement", SACCADE_TYPE_VECTOR)
                    .doc("window<n>: share of window n's frames with its winner; confidence: "
                         "mean share of the voted label over the windows."))
        .output(Port::of("mean_confidence", SACCADE_TYPE_VECTOR)
                    .doc("Mean over the windows of each window's mean input confidence."))
        .param(Param::FloatList("windows", {5, 10, 20})
                   .range(1, kLongestWindow)
                   .doc("Window lengths in frames (whole numbers, distinct)."));
  }

  explicit MajorityVote(const Params& p)
      : windows_(window_lengths(p.get_list("windows"))), ring_(windows_.back()) {
    tally_.reserve(windows_.back());
    winners_.reserve(windows_.size());
    shares_.reserve(windows_.size());
    for (size_t n : windows_) {
      char name[SACCADE_NAME_SIZE] = {};
      std::snprintf(name, sizeof name, "window%zu", n);
      agreement_names_.append(name, SACCADE_NAME_SIZE);
    }
    char last[SACCADE_NAME_SIZE] = "confidence";
    agreement_names_.append(last, SACCADE_NAME_SIZE);
  }

  void reset() {
    size_ = 0;
    confidence_size_ = 0;
    confidence_names_.clear();
  }

  void process(Context& ctx) {
    const saccade_text_t& text = ctx.input("label").latest().text();
    if (text.length > 0 && !text.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'label': text without data");
    const char* label_data = text.length > 0 ? text.data : "";
    if (std::memchr(label_data, '\n', text.length))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'label': '" + std::string(label_data, std::min(text.length, 60u)) +
                      "' has several lines; the vote takes one label per frame");
    Input confidence_in = ctx.input("confidence");
    const saccade_vector_t* v = nullptr;
    if (confidence_in.present()) {
      v = &confidence_in.latest().vector();
      if (v->count > 0 && !v->data)
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'confidence': vector without data");
      if (v->count == 0)
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'confidence': empty vector");
      if (confidence_size_ != 0 && v->count != confidence_size_)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'confidence': " + std::to_string(v->count) +
                        " values, earlier frames had " + std::to_string(confidence_size_));
      for (uint32_t j = 0; j < v->count; ++j)
        if (!std::isfinite(v->data[j]))
          throw Error(SACCADE_ERROR_BAD_INPUT,
                      "input 'confidence': element " + std::to_string(j) + " is not finite");
    }

    // The frame enters the ring (its slots keep their buffers: no allocation once warm).
    newest_ = (newest_ + 1) % ring_.size();
    size_ = std::min(size_ + 1, ring_.size());
    Frame& frame = ring_[newest_];
    frame.label.assign(label_data, text.length);
    frame.has_confidence = v != nullptr;
    if (v) {
      confidence_size_ = v->count;
      frame.confidence.assign(v->data, v->data + v->count);
      if (v->names)
        confidence_names_.assign(v->names, v->names + size_t(v->count) * SACCADE_NAME_SIZE);
      else
        confidence_names_.clear();
    }

    // Each window's winner.
    winners_.clear();
    shares_.clear();
    for (size_t n : windows_) {
      const size_t m = std::min(n, size_);
      // Distinct labels in order of their most recent frame.
      tally_.clear();
      for (size_t i = 0; i < m; ++i) {
        const std::string& l = frame_at(i).label;
        auto it = std::find_if(tally_.begin(), tally_.end(),
                               [&](const Tally& t) { return *t.label == l; });
        if (it == tally_.end())
          tally_.push_back({&l, 1});
        else
          ++it->count;
      }
      // A strictly larger count is needed to beat a more recently seen label.
      const Tally* best = &tally_[0];
      for (const Tally& t : tally_)
        if (t.count > best->count) best = &t;
      const std::string* winner = best->label;
      const size_t best_count = best->count;
      winners_.push_back(winner);
      shares_.push_back(float(double(best_count) / double(m)));
    }

    // The label winning the most windows; ties: the shortest window's winner among them.
    size_t voted = 0, voted_wins = 0;
    for (size_t w = 0; w < winners_.size(); ++w) {
      const std::string& winner = *winners_[w];
      const size_t wins = size_t(std::count_if(winners_.begin(), winners_.end(),
                                               [&](const std::string* l) { return *l == winner; }));
      if (wins > voted_wins) {
        voted = w;
        voted_wins = wins;
      }
    }
    const std::string& label = *winners_[voted];
    double agreement = 0;
    for (size_t n : windows_) {
      const size_t m = std::min(n, size_);
      agreement += double(count_of(label, m)) / double(m);
    }
    agreement /= double(windows_.size());

    ctx.set_text("voted", label);
    Output<saccade_vector_t> out =
        ctx.alloc_vector("agreement", uint32_t(windows_.size() + 1), true);
    for (size_t w = 0; w < windows_.size(); ++w) out->data[w] = shares_[w];
    out->data[windows_.size()] = float(agreement);
    std::memcpy(out->names, agreement_names_.data(), agreement_names_.size());

    if (v) write_confidence(ctx);
  }

 private:
  // The i-th newest frame (0: this one).
  const Frame& frame_at(size_t i) const {
    return ring_[(newest_ + ring_.size() - i) % ring_.size()];
  }

  size_t count_of(const std::string& label, size_t m) const {
    size_t c = 0;
    for (size_t i = 0; i < m; ++i) c += frame_at(i).label == label;
    return c;
  }

  // Mean over the windows of each window's mean vector (frames without a vector left out;
  // windows without any left out).
  void write_confidence(Context& ctx) {
    sum_.assign(confidence_size_, 0.0);
    size_t used_windows = 0;
    for (size_t n : windows_) {
      const size_t m = std::min(n, size_);
      window_sum_.assign(confidence_size_, 0.0);
      size_t with = 0;
      for (size_t i = 0; i < m; ++i) {
        if (!frame_at(i).has_confidence) continue;
        ++with;
        for (uint32_t j = 0; j < confidence_size_; ++j)
          window_sum_[j] += frame_at(i).confidence[j];
      }
      if (with == 0) continue;
      ++used_windows;
      for (uint32_t j = 0; j < confidence_size_; ++j) sum_[j] += window_sum_[j] / double(with);
    }
    const bool named = confidence_names_.size() == size_t(confidence_size_) * SACCADE_NAME_SIZE;
    Output<saccade_vector_t> out = ctx.alloc_vector("mean_confidence", confidence_size_, named);
    for (uint32_t j = 0; j < confidence_size_; ++j)
      out->data[j] = float(sum_[j] / double(used_windows));
    if (named) std::memcpy(out->names, confidence_names_.data(), confidence_names_.size());
  }

  struct Tally {
    const std::string* label;
    size_t count;
  };

  std::vector<size_t> windows_;
  std::string agreement_names_;
  std::vector<Tally> tally_;
  std::vector<Frame> ring_;  // the last windows_.back() frames, newest at newest_
  size_t newest_ = 0, size_ = 0;
  uint32_t confidence_size_ = 0;
  std::vector<char> confidence_names_;
  std::vector<const std::string*> winners_;  // into ring_
  std::vector<float> shares_;
  std::vector<double> sum_, window_sum_;
};

}  // namespace majority_vote_detail

SACCADE_NODE_CLASS(majority_vote_node, majority_vote_detail::MajorityVote)

}  // namespace saccade::filter
