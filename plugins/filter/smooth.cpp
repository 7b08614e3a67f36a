// saccade.filter.smooth — per-object exponential smoothing of a value, keyed by object id:
// HP(t) = α·HP(t−1) + (1−α)·x(t). Aguirre et al., "A fuzzy system for interest visual detection
// based on support vector machine", §3.1, Eq. 1: x(t) = SvmOut_t, the head pose class mapped
// A → 1, B → 0.5, C → 0, α = 0.3; HP feeds the fuzzy variable Attention.
//
// Ports: in `objects` (objects, required; ids must be ≥ 0: tracked objects)
//        → out `smoothed`: the same objects, each with the smoothed value as attribute `output`
//          (overwritten if present, appended otherwise).
// Params:
//   alpha       float   [0, 1], default 0.3: weight of the past (0 = no smoothing)
//   from        enum    label|class_index|value (default label): where x(t) comes from —
//                       label: `classes` looked up by the object's label;
//                       class_index: the attribute `input` holds a class number k ≥ 0 (e.g. the
//                         simulator's truth head_pose 0 = A, 1 = B, 2 = C), x = the k-th entry
//                         of `classes`;
//                       value: x = the attribute `input` itself
//   classes     string  "class=value, ..." (default "A=1, B=0.5, C=0", the paper's SvmOut)
//   input       string  attribute read by class_index and value (default "")
//   output      string  attribute written (default "attention")
//   timeout_ms  float   ms, [0, 3.6e6], default 1000: an id absent from the packets for longer
//                       than this (by packet timestamps) is forgotten and starts afresh when it
//                       comes back; it must exceed the frame period. A timestamp earlier than
//                       an id's last one (a restarted stream) also starts it afresh.
//   start       enum    first|value (default first): HP at an id's first observation is x
//                       itself (first), or α·start_value + (1−α)·x (value)
//   start_value float   HP(t−1) before the first observation when start = value (default 0)
// An object without an observation this packet (label not in `classes`, attribute absent or
// NaN) keeps its last HP, unchanged, or gets no attribute if it has none yet; a label not in
// `classes` is logged once as a warning. A class number that is not an integer in
// [0, number of classes) is an error naming the object.
//
//   attention:
//     plugin: saccade.filter.smooth
//     inputs: { objects: head_pose.labeled }
//     params: { alpha: 0.3, from: label, classes: "A=1, B=0.5, C=0", output: attention }
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace saccade::filter {
namespace {

constexpr uint32_t kMinCapacity = 64;

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// "A=1, B=0.5, C=0" → {{"A", 1}, {"B", 0.5}, {"C", 0}}, in order.
std::vector<std::pair<std::string, float>> parse_classes(const std::string& text) {
  std::vector<std::pair<std::string, float>> out;
  std::istringstream in(text);
  for (std::string entry; std::getline(in, entry, ',');) {
    entry = trim(entry);
    if (entry.empty()) continue;
    const size_t eq = entry.find('=');
    const std::string key = eq == std::string::npos ? "" : trim(entry.substr(0, eq));
    const std::string number = eq == std::string::npos ? "" : trim(entry.substr(eq + 1));
    char* end = nullptr;
    const double value = number.empty() ? NAN : std::strtod(number.c_str(), &end);
    if (key.empty() || !std::isfinite(value) || (end && *end != '\0'))
      throw std::invalid_argument("param 'classes': entry '" + entry +
                                  "' is not 'class=number' (e.g. 'A=1, B=0.5, C=0')");
    if (key.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument("param 'classes': class '" + key + "' is longer than " +
                                  std::to_string(SACCADE_NAME_SIZE - 1) +
                                  " bytes, so no label can match it");
    for (const auto& [k, v] : out)
      if (k == key) throw std::invalid_argument("param 'classes': class '" + key + "' twice");
    out.emplace_back(key, static_cast<float>(value));
  }
  return out;
}

const saccade_attribute_t* find_attribute(const saccade_object_t& o, const std::string& name) {
  for (uint32_t a = 0; a < o.attribute_count; ++a)
    if (std::strncmp(o.attributes[a].name, name.c_str(), SACCADE_NAME_SIZE) == 0)
      return &o.attributes[a];
  return nullptr;
}

class Smooth : public Node {
 public:
  static Description describe() {
    return Description("saccade.filter.smooth")
        .name("Per-object exponential smoothing")
        .version("1.0.0")
        .summary("HP(t) = alpha HP(t-1) + (1 - alpha) x(t) per object id, x from a class "
                 "label, a class number or an attribute")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, Garcia-Silvente, Paul, Munoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §3.1, Eq. 1")
        .tags({"filter", "tracking", "attention"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS).doc("Tracked objects (ids >= 0)."))
        .output(Port::of("smoothed", SACCADE_TYPE_OBJECTS)
                    .doc("The objects with the smoothed value as attribute 'output'."))
        .param(Param::Float("alpha", 0.3).range(0, 1).doc(
            "Weight of the past: HP(t) = alpha HP(t-1) + (1 - alpha) x(t)."))
        .param(Param::Enum("from", {"label", "class_index", "value"}, "label")
                   .doc("x(t): classes[label], the classes entry numbered by attribute 'input', "
                        "or attribute 'input' itself."))
        .param(Param::String("classes", "A=1, B=0.5, C=0")
                   .doc("'class=value, ...' for from = label and class_index."))
        .param(Param::String("input", "")
                   .doc("Attribute read when from = class_index or value."))
        .param(Param::String("output", "attention").doc("Attribute written."))
        .param(Param::Float("timeout_ms", 1000).range(0, 3.6e6).unit("ms").doc(
            "An id absent for longer than this is forgotten (must exceed the frame period)."))
        .param(Param::Enum("start", {"first", "value"}, "first")
                   .doc("HP at the first observation: x itself, or smoothed from start_value."))
        .param(Param::Float("start_value", 0).doc("HP(t-1) before the first observation when "
                                                  "start = value."));
  }

  explicit Smooth(const Params& p)
      : alpha_(static_cast<float>(p.get_float("alpha"))),
        from_(static_cast<From>(p.get_enum("from"))),
        classes_(parse_classes(p.get_string("classes"))),
        input_(trim(p.get_string("input"))),
        output_(trim(p.get_string("output"))),
        timeout_ns_(static_cast<int64_t>(p.get_float("timeout_ms") * 1e6)),
        from_start_value_(p.get_enum_label("start") == "value"),
        start_value_(static_cast<float>(p.get_float("start_value"))) {
    if (!std::isfinite(start_value_))
      throw std::invalid_argument("param 'start_value': must be finite");
    if (output_.empty() || output_.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument("param 'output': attribute name '" + output_ + "' must have 1 "
                                  "to " + std::to_string(SACCADE_NAME_SIZE - 1) + " bytes");
    if (from_ != From::kLabel && (input_.empty() || input_.size() >= SACCADE_NAME_SIZE))
      throw std::invalid_argument(
          "param 'input': from = " + p.get_enum_label("from") +
          " reads an attribute: give its name (1 to " + std::to_string(SACCADE_NAME_SIZE - 1) +
          " bytes), got '" + input_ + "'");
    if (from_ != From::kValue && classes_.empty())
      throw std::invalid_argument("param 'classes': from = " + p.get_enum_label("from") +
                                  " needs at least one 'class=value' entry");
    tracks_.reserve(64);
  }

  void reset() { tracks_.clear(); }

  void process(Context& ctx) {
    const Packet packet = ctx.input("objects").latest();
    const saccade_objects_t& in = packet.objects();
    const int64_t now = packet.timestamp_ns();
    if (in.count > 0 && (!in.items || in.item_size < sizeof(saccade_object_t) ||
                         in.count > in.capacity))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'objects': malformed objects packet (count " + std::to_string(in.count) +
                      ", capacity " + std::to_string(in.capacity) + ", item size " +
                      std::to_string(in.item_size) + ")");
    const auto* src = reinterpret_cast<const uint8_t*>(in.items);
    const auto object_at = [&](uint32_t k) -> const saccade_object_t& {
      return *reinterpret_cast<const saccade_object_t*>(src + size_t(k) * in.item_size);
    };
    // Check the whole packet before touching the state, so that an error changes nothing.
    for (uint32_t k = 0; k < in.count; ++k) {
      const saccade_object_t& o = object_at(k);
      if (o.id < 0)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'objects': object " + std::to_string(k) + " has id " +
                        std::to_string(o.id) + "; smoothing needs tracked objects (ids >= 0)");
      if (o.attribute_count > SACCADE_OBJECT_MAX_ATTRIBUTES)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'objects': object " + std::to_string(k) + " has attribute_count " +
                        std::to_string(o.attribute_count) + " > " +
                        std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES));
      observation(o, k);  // throws on a bad class number
      if (o.attribute_count == SACCADE_OBJECT_MAX_ATTRIBUTES && !find_attribute(o, output_))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'objects': object " + std::to_string(k) + " already has " +
                        std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES) +
                        " attributes, no room for '" + output_ + "'");
    }

    // Forget ids unseen for longer than the timeout (or seen "after" now: a restarted stream).
    for (auto it = tracks_.begin(); it != tracks_.end();) {
      const int64_t age = now - it->second.last_seen_ns;
      it = (age > timeout_ns_ || age < 0) ? tracks_.erase(it) : std::next(it);
    }

    capacity_ = std::max({capacity_, in.count, kMinCapacity});
    Output<saccade_objects_t> out = ctx.alloc_objects("smoothed", capacity_);
    auto* dst = reinterpret_cast<uint8_t*>(out->items);
    const size_t copy = std::min<size_t>(in.item_size, out->item_size);
    for (uint32_t k = 0; k < in.count; ++k) {
      auto& o = *reinterpret_cast<saccade_object_t*>(dst + size_t(k) * out->item_size);
      std::memcpy(&o, &object_at(k), copy);
      const float x = observation(o, k);
      auto it = tracks_.find(o.id);
      if (std::isnan(x)) {
        if (it == tracks_.end()) continue;  // nothing known yet: no attribute
        it->second.last_seen_ns = now;
      } else if (it == tracks_.end()) {
        const float first = from_start_value_ ? alpha_ * start_value_ + (1 - alpha_) * x : x;
        it = tracks_.emplace(o.id, Track{first, now}).first;
      } else {
        it->second.value = alpha_ * it->second.value + (1 - alpha_) * x;
        it->second.last_seen_ns = now;
      }
      set_attribute(o, it->second.value);
    }
    out->count = in.count;
  }

 private:
  enum class From { kLabel = 0, kClassIndex = 1, kValue = 2 };
  struct Track {
    float value;
    int64_t last_seen_ns;
  };

  // x(t) of object k, NaN when it has none this packet.
  float observation(const saccade_object_t& o, uint32_t k) {
    constexpr float kNone = std::numeric_limits<float>::quiet_NaN();
    if (from_ == From::kLabel) {
      const size_t length = strnlen(o.label, SACCADE_NAME_SIZE);
      for (const auto& [name, value] : classes_)
        if (name.size() == length && std::memcmp(name.data(), o.label, length) == 0) return value;
      if (length > 0 && warned_.size() < 64) {
        const std::string label(o.label, length);
        if (warned_.insert(label).second)
          warn("label '" + label + "' (object id " + std::to_string(o.id) +
               ") is not in param 'classes'; such objects keep their last value");
      }
      return kNone;
    }
    const saccade_attribute_t* a = find_attribute(o, input_);
    if (!a || std::isnan(a->value)) return kNone;
    if (from_ == From::kValue) {
      if (!std::isfinite(a->value))
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'objects': object " + std::to_string(k) +
                                                 " (id " + std::to_string(o.id) +
                                                 "): attribute '" + input_ + "' is infinite");
      return a->value;
    }
    const float index = a->value;
    if (!(index >= 0 && index < float(classes_.size()) && index == std::floor(index)))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'objects': object " + std::to_string(k) + " (id " +
                      std::to_string(o.id) + "): attribute '" + input_ + "' = " +
                      std::to_string(index) + " is not a class number 0.." +
                      std::to_string(classes_.size() - 1) + " of param 'classes'");
    return classes_[static_cast<size_t>(index)].second;
  }

  void set_attribute(saccade_object_t& o, float value) const {
    for (uint32_t a = 0; a < o.attribute_count; ++a)
      if (std::strncmp(o.attributes[a].name, output_.c_str(), SACCADE_NAME_SIZE) == 0) {
        o.attributes[a].value = value;
        return;
      }
    // Room was checked before any state changed.
    saccade_attribute_t& a = o.attributes[o.attribute_count++];
    std::memset(a.name, 0, SACCADE_NAME_SIZE);
    std::memcpy(a.name, output_.data(), output_.size());
    a.value = value;
  }

  float alpha_;
  From from_;
  std::vector<std::pair<std::string, float>> classes_;
  std::string input_, output_;
  int64_t timeout_ns_;
  bool from_start_value_;
  float start_value_;
  std::unordered_map<int64_t, Track> tracks_;
  std::set<std::string> warned_;
  uint32_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(smooth_node, Smooth)

}  // namespace saccade::filter
