// saccade.track.people — multi-person tracker on the floor plane: Aguirre et al. §2 (after
// Muñoz-Salinas et al. 2006). Each track has a constant-velocity Kalman filter (cv::KalmanFilter)
// on its floor position and a torso colour histogram taken from the image region about 40 cm
// below the top of the head, sized by the person's distance. Every frame the tracks are
// predicted, each (track, detection) pair gets the likelihood
//     L = L_pos · L_colour^colour_weight,
//     L_pos    = exp(-½ νᵀ S⁻¹ ν)   (ν: detection − predicted position, S: the innovation
//                                   covariance H P⁻ Hᵀ + R of the track's filter)
//     L_colour = Bhattacharyya coefficient Σ √(p q) of the two normalized histograms
//                (1 when either has none: no image, region outside it),
// the Hungarian method (hungarian.hpp) finds the assignment of least total −ln L, and pairs with
// L < min_likelihood are refused. An assigned track corrects its filter and blends its histogram
// towards the detection's, h ← (1 − update_rate)·h + update_rate·h_detection (illumination
// changes).
// Life cycle: an unassigned detection starts a tentative track only if it carries the attribute
// `birth_attribute` ≥ 0.5 (default `face`: a face confirmed it, as in the paper; "" = any
// detection); a tentative track is confirmed after `confirm_hits` frames with a detection (the
// first counts) and dropped at its first miss; a confirmed track is deleted after `max_misses`
// consecutive frames without one (fewer keep it, coasting on its prediction). Ids are 1, 2, ...
// in order of birth and never reused until reset.
//
// Ports: in `detections` (objects: position x, y = floor position in m, z = height of the head
//        top in m; box = the head region in image pixels, optional; attribute `face`), in `image`
//        (optional; BGR8, RGB8 or GRAY8, the image the boxes refer to: histograms of bins³ bins
//        for colour, bins for gray) → out `tracks`: the confirmed tracks, by id: id, label
//        "person", score = L of this frame's assignment (0 when coasting), position = filtered
//        x, y and the last z, box = the last assigned detection's, attributes vx, vy (m/s),
//        missed (frames since the last detection), distance (m, from the robot's centre) and
//        angle (degrees, atan2(y, x): 0 straight ahead, + to the left), both of the filtered
//        position, as saccade.people.candidates defines them. Detections without a position, or with a
//        coordinate not finite or beyond ±10 km, are ignored.
// Params:
//   position_noise   float m 0.001..10 (default 0.1): measurement noise σ of a floor position
//   acceleration     float m/s² 0.001..100 (default 2): white-noise acceleration σ (process noise)
//   velocity_sigma   float m/s 0.001..100 (default 1): initial velocity σ of a new track
//   frame_interval   float s 0.001..10 (default 1/30): dt when timestamps do not advance
//   colour_weight    float 0..10 (default 1): exponent of the colour likelihood; 0 = position only
//   min_likelihood   float 0..1 (default 0.001): pairs below are never assigned (with colour
//                    weight 0 this gates at a squared Mahalanobis distance of 13.8, the 99.9 %
//                    point of χ² with 2 degrees of freedom)
//   bins             int 2..64 (default 8): histogram bins per channel
//   update_rate      float 0..1 (default 0.1): histogram blend rate per assigned frame
//   head_height      float m 0.05..1 (default 0.25): height of the head region the box spans
//                    (its pixels per metre give the torso region's scale)
//   torso_offset     float m 0..2 (default 0.4): torso centre below the top of the head
//   torso_width      float m 0.01..2 (default 0.3), torso_height float m 0.01..2 (default 0.25)
//   birth_attribute  string (default "face")
//   confirm_hits     int 1..1000 (default 3)
//   max_misses       int 1..1000 (default 5)
//
//   tracker:
//     plugin: saccade.track.people
//     inputs: { detections: faces.objects, image: { from: camera.left, sync: exact } }
//     params: { confirm_hits: 3, max_misses: 10, colour_weight: 1 }
#include "../detect/objects_support.hpp"
#include "hungarian.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

namespace saccade::track {
namespace {

using namespace saccade::objects;

constexpr uint32_t kMinCapacity = 64;
constexpr float kMaxDistance = 1e4f;  // m: farther (or non-finite) positions are ignored
constexpr double kForbidden = 1e9;  // cost of a refused pair: chosen only when nothing else fits

struct Track {
  int64_t id = 0;
  cv::KalmanFilter filter;
  cv::Mat histogram;  // CV_32F, sums to 1; empty = none yet
  int hits = 0, misses = 0;
  bool confirmed = false;
  float z = 0;
  bool has_box = false;
  float box[4] = {0, 0, 0, 0};
  float likelihood = 0;
};

struct Detection {
  uint32_t index;  // in the input list
  float x, y, z;
  bool has_box;
  float box[4];
  bool may_start;
  bool has_histogram;
};

class People : public Node {
 public:
  static Description describe() {
    return Description("saccade.track.people")
        .name("People tracker (Kalman + Hungarian, position and torso colour)")
        .version("1.0.0")
        .summary("Tracks people on the floor plane with stable ids: constant-velocity Kalman "
                 "prediction, Hungarian assignment on position and torso-colour likelihood")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2 (tracking)")
        .tags({"track", "people"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("detections", SACCADE_TYPE_OBJECTS)
                   .doc("Detections: position (x, y on the floor, z = head top, m), box = head "
                        "region (image px), attribute `face`."))
        .input(Port::image("image", {SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8, SACCADE_PIXEL_GRAY8})
                   .optional()
                   .doc("The image the boxes refer to, for the torso colour histograms."))
        .output(Port::of("tracks", SACCADE_TYPE_OBJECTS)
                    .doc("Confirmed tracks by id: filtered position, last box, attributes vx, vy "
                         "(m/s), missed (frames), distance (m) and angle (degrees) of the "
                         "filtered position."))
        .param(Param::Float("position_noise", 0.1).range(0.001, 10).unit("m").doc(
            "Measurement noise sigma of a detection's floor position."))
        .param(Param::Float("acceleration", 2.0).range(0.001, 100).unit("m/s^2").doc(
            "Process noise: sigma of the white-noise acceleration."))
        .param(Param::Float("velocity_sigma", 1.0).range(0.001, 100).unit("m/s").doc(
            "Initial velocity sigma of a new track."))
        .param(Param::Float("frame_interval", 1.0 / 30).range(0.001, 10).unit("s").doc(
            "Time step used when the timestamps do not advance."))
        .param(Param::Float("colour_weight", 1.0).range(0, 10).doc(
            "Exponent of the colour likelihood in L = L_pos * L_colour^w; 0 = position only."))
        .param(Param::Float("min_likelihood", 0.001).range(0, 1).doc(
            "Pairs whose likelihood is below this are never assigned."))
        .param(Param::Int("bins", 8).range(2, 64).doc("Histogram bins per colour channel."))
        .param(Param::Float("update_rate", 0.1).range(0, 1).doc(
            "Blend rate of a track's histogram towards each assigned detection's."))
        .param(Param::Float("head_height", 0.25).range(0.05, 1).unit("m").doc(
            "Height of the head region a detection's box spans (sets pixels per metre)."))
        .param(Param::Float("torso_offset", 0.4).range(0, 2).unit("m").doc(
            "Centre of the torso region below the top of the head."))
        .param(Param::Float("torso_width", 0.3).range(0.01, 2).unit("m").doc(
            "Width of the torso region."))
        .param(Param::Float("torso_height", 0.25).range(0.01, 2).unit("m").doc(
            "Height of the torso region."))
        .param(Param::String("birth_attribute", "face").doc(
            "Only detections with this attribute >= 0.5 start tracks; empty = any detection."))
        .param(Param::Int("confirm_hits", 3).range(1, 1000).doc(
            "Frames with a detection that confirm a new track."))
        .param(Param::Int("max_misses", 5).range(1, 1000).doc(
            "Consecutive frames without a detection that delete a confirmed track."));
  }

  explicit People(const Params& p)
      : position_noise_(p.get_float("position_noise")),
        acceleration_(p.get_float("acceleration")),
        velocity_sigma_(p.get_float("velocity_sigma")),
        frame_interval_(p.get_float("frame_interval")),
        colour_weight_(p.get_float("colour_weight")),
        min_likelihood_(p.get_float("min_likelihood")),
        bins_(static_cast<int>(p.get_int("bins"))),
        update_rate_(p.get_float("update_rate")),
        head_height_(p.get_float("head_height")),
        torso_offset_(p.get_float("torso_offset")),
        torso_width_(p.get_float("torso_width")),
        torso_height_(p.get_float("torso_height")),
        birth_attribute_(p.get_string("birth_attribute")),
        confirm_hits_(static_cast<int>(p.get_int("confirm_hits"))),
        max_misses_(static_cast<int>(p.get_int("max_misses"))) {
    if (birth_attribute_.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument("param 'birth_attribute' = \"" + birth_attribute_ +
                                  "\": at most " + std::to_string(SACCADE_NAME_SIZE - 1) +
                                  " characters");
    tracks_.reserve(64);
    detections_.reserve(64);
    det_histograms_.resize(64);
  }

  void reset() {
    tracks_.clear();
    next_id_ = 1;
    last_timestamp_.reset();
  }

  void process(Context& ctx) {
    const ObjectList input(ctx.input("detections").latest().objects(), "detections");
    const int64_t now = ctx.timestamp_ns();
    double dt = frame_interval_;
    if (last_timestamp_ && now > *last_timestamp_) dt = double(now - *last_timestamp_) * 1e-9;
    last_timestamp_ = now;

    read_detections(input);
    if (ctx.has("image")) {
      const ImageView image = ctx.image("image");
      for (size_t j = 0; j < detections_.size(); ++j)
        detections_[j].has_histogram = histogram(cv_view(image), detections_[j], j);
    }
    for (Track& t : tracks_) predict(t, dt);
    assign();
    update_tracks();
    write(ctx);
  }

 private:
  void read_detections(const ObjectList& input) {
    detections_.clear();
    for (uint32_t k = 0; k < input.size(); ++k) {
      const saccade_object_t& o = input[k];
      if (!(o.flags & SACCADE_OBJECT_HAS_POSITION)) continue;
      bool plausible = true;
      for (float v : o.position) plausible = plausible && std::abs(v) <= kMaxDistance;  // NaN fails
      if (!plausible) continue;
      Detection d{};
      d.index = k;
      d.x = o.position[0];
      d.y = o.position[1];
      d.z = o.position[2];
      d.has_box = (o.flags & SACCADE_OBJECT_HAS_BOX) && std::isfinite(o.box[0]) &&
                  std::isfinite(o.box[1]) && o.box[2] > 0 && o.box[3] > 0 &&
                  std::isfinite(o.box[2]) && std::isfinite(o.box[3]);
      std::copy(o.box, o.box + 4, d.box);
      d.may_start = birth_attribute_.empty();
      for (uint32_t a = 0; a < o.attribute_count && !d.may_start; ++a)
        if (std::strncmp(o.attributes[a].name, birth_attribute_.c_str(), SACCADE_NAME_SIZE) ==
            0)
          d.may_start = o.attributes[a].value >= 0.5f;
      detections_.push_back(d);
    }
    if (det_histograms_.size() < detections_.size()) det_histograms_.resize(detections_.size());
  }

  // The normalized colour histogram of the torso region of detection j, from its head box.
  bool histogram(const cv::Mat& image, const Detection& d, size_t j) {
    if (!d.has_box) return false;
    const double px_per_m = d.box[3] / head_height_;
    const double cx = d.box[0] + 0.5 * d.box[2];
    const double cy = d.box[1] + torso_offset_ * px_per_m;
    const double half_w = 0.5 * torso_width_ * px_per_m, half_h = 0.5 * torso_height_ * px_per_m;
    const int x0 = static_cast<int>(std::clamp(std::floor(cx - half_w), 0.0, double(image.cols)));
    const int x1 = static_cast<int>(std::clamp(std::ceil(cx + half_w), 0.0, double(image.cols)));
    const int y0 = static_cast<int>(std::clamp(std::floor(cy - half_h), 0.0, double(image.rows)));
    const int y1 = static_cast<int>(std::clamp(std::ceil(cy + half_h), 0.0, double(image.rows)));
    if (x1 <= x0 || y1 <= y0) return false;
    const cv::Mat roi = image(cv::Rect(x0, y0, x1 - x0, y1 - y0));
    const int channels[] = {0, 1, 2};
    const int sizes[] = {bins_, bins_, bins_};
    const float range[] = {0, 256};
    const float* ranges[] = {range, range, range};
    cv::Mat& h = det_histograms_[j];
    cv::calcHist(&roi, 1, channels, cv::Mat(), h, roi.channels(), sizes, ranges);
    const double total = cv::sum(h)[0];
    if (!(total > 0)) return false;
    h *= 1.0 / total;
    return true;
  }

  void predict(Track& t, double dt) {
    cv::Mat& f = t.filter.transitionMatrix;
    f.at<float>(0, 2) = f.at<float>(1, 3) = static_cast<float>(dt);
    // Discrete white-noise acceleration: Q = σ²·[dt⁴/4, dt³/2; dt³/2, dt²] per axis.
    const double q = acceleration_ * acceleration_;
    cv::Mat& Q = t.filter.processNoiseCov;
    for (int axis = 0; axis < 2; ++axis) {
      Q.at<float>(axis, axis) = static_cast<float>(q * dt * dt * dt * dt / 4);
      Q.at<float>(axis, axis + 2) = Q.at<float>(axis + 2, axis) =
          static_cast<float>(q * dt * dt * dt / 2);
      Q.at<float>(axis + 2, axis + 2) = static_cast<float>(q * dt * dt);
    }
    t.filter.predict();
  }

  // −ln L of every (track, detection) pair, then the assignment.
  void assign() {
    const size_t rows = tracks_.size(), cols = detections_.size();
    cost_.assign(rows * cols, kForbidden);
    const double r2 = position_noise_ * position_noise_;
    for (size_t i = 0; i < rows; ++i) {
      const Track& t = tracks_[i];
      const cv::Mat& P = t.filter.errorCovPre;
      const double s00 = P.at<float>(0, 0) + r2, s11 = P.at<float>(1, 1) + r2;
      const double s01 = P.at<float>(0, 1);
      const double det = s00 * s11 - s01 * s01;
      const double px = t.filter.statePre.at<float>(0), py = t.filter.statePre.at<float>(1);
      for (size_t j = 0; j < cols; ++j) {
        const Detection& d = detections_[j];
        const double nx = d.x - px, ny = d.y - py;
        const double mahalanobis2 = (s11 * nx * nx - 2 * s01 * nx * ny + s00 * ny * ny) / det;
        double log_l = -0.5 * mahalanobis2;
        if (colour_weight_ > 0 && d.has_histogram && same_shape(t.histogram, det_histograms_[j])) {
          // compareHist's Bhattacharyya distance is √(1 − BC) for histograms summing to 1.
          const double distance =
              cv::compareHist(t.histogram, det_histograms_[j], cv::HISTCMP_BHATTACHARYYA);
          const double bc = std::max(1.0 - distance * distance, 1e-300);
          log_l += colour_weight_ * std::log(bc);
        }
        if (std::exp(log_l) >= min_likelihood_ && std::isfinite(log_l))
          cost_[i * cols + j] = -log_l;
      }
    }
    const std::vector<int>& match = assignment_.solve(cost_, rows, cols);
    track_match_.assign(rows, -1);
    det_taken_.assign(cols, 0);
    for (size_t i = 0; i < rows; ++i) {
      const int j = match[i];
      if (j < 0 || cost_[i * cols + size_t(j)] >= kForbidden) continue;
      track_match_[i] = j;
      det_taken_[size_t(j)] = 1;
    }
  }

  void update_tracks() {
    const size_t cols = detections_.size();
    for (size_t i = 0; i < tracks_.size(); ++i) {
      Track& t = tracks_[i];
      const int j = track_match_[i];
      if (j < 0) {
        ++t.misses;
        t.likelihood = 0;
        continue;
      }
      const Detection& d = detections_[size_t(j)];
      measurement_.at<float>(0) = d.x;
      measurement_.at<float>(1) = d.y;
      t.filter.correct(measurement_);
      t.likelihood = static_cast<float>(std::exp(-cost_[i * cols + size_t(j)]));
      if (d.has_histogram) {
        if (!same_shape(t.histogram, det_histograms_[size_t(j)]))  // none yet, or a new format
          det_histograms_[size_t(j)].copyTo(t.histogram);
        else
          cv::addWeighted(t.histogram, 1.0 - update_rate_, det_histograms_[size_t(j)],
                          update_rate_, 0.0, t.histogram);
      }
      take_detection(t, d);
      ++t.hits;
      t.misses = 0;
      if (t.hits >= confirm_hits_) t.confirmed = true;
    }
    // Deaths: a tentative track at its first miss, a confirmed one after max_misses.
    tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                                 [this](const Track& t) {
                                   return t.misses > 0 && (!t.confirmed || t.misses >= max_misses_);
                                 }),
                  tracks_.end());
    // Births.
    for (size_t j = 0; j < cols; ++j) {
      const Detection& d = detections_[j];
      if (det_taken_[j] || !d.may_start) continue;
      tracks_.push_back(new_track(d, j));
    }
  }

  Track new_track(const Detection& d, size_t j) {
    Track t;
    t.id = next_id_++;
    t.filter.init(4, 2, 0, CV_32F);
    cv::setIdentity(t.filter.transitionMatrix);
    t.filter.measurementMatrix = cv::Mat::zeros(2, 4, CV_32F);
    t.filter.measurementMatrix.at<float>(0, 0) = t.filter.measurementMatrix.at<float>(1, 1) = 1;
    cv::setIdentity(t.filter.measurementNoiseCov,
                    cv::Scalar::all(position_noise_ * position_noise_));
    t.filter.processNoiseCov = cv::Mat::zeros(4, 4, CV_32F);
    t.filter.statePost = (cv::Mat_<float>(4, 1) << d.x, d.y, 0, 0);
    const float p = static_cast<float>(position_noise_ * position_noise_);
    const float v = static_cast<float>(velocity_sigma_ * velocity_sigma_);
    t.filter.errorCovPost = (cv::Mat_<float>(4, 4) << p, 0, 0, 0, 0, p, 0, 0, 0, 0, v, 0, 0, 0,
                             0, v);
    if (d.has_histogram) det_histograms_[j].copyTo(t.histogram);
    take_detection(t, d);
    t.hits = 1;
    t.confirmed = confirm_hits_ <= 1;
    t.likelihood = 1;
    return t;
  }

  static bool same_shape(const cv::Mat& a, const cv::Mat& b) {
    return !a.empty() && a.size == b.size;
  }

  static void take_detection(Track& t, const Detection& d) {
    t.z = d.z;
    t.has_box = d.has_box;
    std::copy(d.box, d.box + 4, t.box);
  }

  void write(Context& ctx) {
    uint32_t count = 0;
    for (const Track& t : tracks_) count += t.confirmed;
    capacity_ = std::max({capacity_, count, kMinCapacity});
    Output<saccade_objects_t> out = ctx.alloc_objects("tracks", capacity_);
    uint32_t k = 0;
    for (const Track& t : tracks_) {
      if (!t.confirmed) continue;
      saccade_object_t& o = item(*out, k);
      o = saccade_object_t{};
      o.id = t.id;
      std::memcpy(o.label, "person", 7);
      o.score = t.likelihood;
      o.flags = uint32_t(SACCADE_OBJECT_HAS_POSITION);
      if (t.has_box) o.flags |= uint32_t(SACCADE_OBJECT_HAS_BOX);
      o.position[0] = t.filter.statePost.at<float>(0);
      o.position[1] = t.filter.statePost.at<float>(1);
      o.position[2] = t.z;
      if (t.has_box) std::copy(t.box, t.box + 4, o.box);
      set_attribute(o, "vx", t.filter.statePost.at<float>(2), "tracks", k);
      set_attribute(o, "vy", t.filter.statePost.at<float>(3), "tracks", k);
      set_attribute(o, "missed", static_cast<float>(t.misses), "tracks", k);
      // As saccade.people.candidates defines them, from the filtered position: the fuzzy
      // interest rules downstream read them per track.
      const double x = o.position[0], y = o.position[1];
      set_attribute(o, "distance", static_cast<float>(std::hypot(x, y)), "tracks", k);
      set_attribute(o, "angle", static_cast<float>(std::atan2(y, x) * 180.0 / std::numbers::pi),
                    "tracks", k);
      ++k;
    }
    out->count = count;
  }

  double position_noise_, acceleration_, velocity_sigma_, frame_interval_, colour_weight_,
      min_likelihood_;
  int bins_;
  double update_rate_, head_height_, torso_offset_, torso_width_, torso_height_;
  std::string birth_attribute_;
  int confirm_hits_, max_misses_;

  std::vector<Track> tracks_;
  int64_t next_id_ = 1;
  std::optional<int64_t> last_timestamp_;
  // Reused across calls.
  std::vector<Detection> detections_;
  std::vector<cv::Mat> det_histograms_;
  std::vector<double> cost_;
  std::vector<int> track_match_;
  std::vector<char> det_taken_;
  Assignment assignment_;
  cv::Mat measurement_ = cv::Mat::zeros(2, 1, CV_32F);
  uint32_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(people_node, People)

}  // namespace saccade::track
