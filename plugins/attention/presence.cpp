// saccade.attention.presence — the decision rule of Ratajczak et al. 2016 §III.F: a human is
// present if a fine motion or a sound was detected. The decision is attached to every box.
//
// Ports: in `boxes` (objects, required), `motion` and `sound` (vectors, optional: element 0 is
//        the detection flag, e.g. the `detected` outputs of saccade.motion.mean_abs_diff and
//        saccade.audio.energy_gate / saccade.audio.itd_localizer)
//        → out `objects` (the boxes, each with attributes present, motion, sound = 1 or 0),
//          out `present` (vector [present, motion, sound], named).
// A flag counts as detected when element 0 is ≥ 0.5 (the flags are 1/0); an unconnected input,
// no packet this call, an empty vector or NaN count as not detected. present = motion OR sound.
// Existing attributes of the same name are overwritten; a box that already has the maximum of
// eight other attributes is an error naming it.
// Params:
//   keep  enum all|present (default all)
//         all: every box is passed on, with its decision attribute; present: the boxes are
//         passed on only when a human is present, otherwise the objects packet is empty (the
//         "decision: yes" rows of the paper's Table II)
//
//   decision:
//     plugin: saccade.attention.presence
//     inputs: { boxes: attention.objects, motion: fine_motion.detected, sound: gate.detected }
//     params: { keep: all }
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace saccade::attention {
namespace {

constexpr uint32_t kPresenceMinCapacity = 64;

bool detected(const Input& in) {
  if (!in.present()) return false;
  const saccade_vector_t& v = in.latest().vector();
  return v.count > 0 && v.data && v.data[0] >= 0.5f;  // NaN compares false
}

void set_name(const saccade_vector_t& v, uint32_t index, const char* name) {
  if (v.names) std::strncpy(v.names + size_t(index) * SACCADE_NAME_SIZE, name,
                            SACCADE_NAME_SIZE - 1);
}

class Presence : public Node {
 public:
  static Description describe() {
    return Description("saccade.attention.presence")
        .name("Human presence decision")
        .version("1.0.0")
        .summary("Human present if a fine motion or a sound was detected; the decision as an "
                 "attribute of each box")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.F")
        .tags({"attention", "decision"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("boxes", SACCADE_TYPE_OBJECTS).doc("Candidate boxes."))
        .input(Port::of("motion", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Fine-motion detection flag in element 0 (1 detected, 0 not)."))
        .input(Port::of("sound", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Sound detection flag in element 0 (1 detected, 0 not)."))
        .output(Port::of("objects", SACCADE_TYPE_OBJECTS)
                    .doc("The boxes with attributes present, motion and sound (1 or 0); empty "
                         "when keep = present and nobody is present."))
        .output(Port::of("present", SACCADE_TYPE_VECTOR)
                    .doc("[present, motion, sound], each 1 or 0."))
        .param(Param::Enum("keep", {"all", "present"}, "all")
                   .doc("all: pass every box on with its decision; present: pass the boxes on "
                        "only when a human is present."));
  }

  explicit Presence(const Params& p) : keep_all_(p.get_enum_label("keep") == "all") {}

  void process(Context& ctx) {
    const saccade_objects_t& boxes = ctx.input("boxes").latest().objects();
    const bool motion = detected(ctx.input("motion"));
    const bool sound = detected(ctx.input("sound"));
    const bool present = motion || sound;

    const uint32_t count = (keep_all_ || present) ? boxes.count : 0;
    if (count > 0 && (!boxes.items || boxes.item_size == 0 || boxes.count > boxes.capacity))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'boxes': malformed objects packet (count " + std::to_string(boxes.count) +
                      ", capacity " + std::to_string(boxes.capacity) + ", item size " +
                      std::to_string(boxes.item_size) + ")");
    // A capacity that only grows (from 64) keeps the packet pool from reallocating every time
    // the number of boxes changes.
    capacity_ = std::max({capacity_, count, kPresenceMinCapacity});
    Output<saccade_objects_t> out = ctx.alloc_objects("objects", capacity_);
    const auto* src = reinterpret_cast<const uint8_t*>(boxes.items);
    auto* dst = reinterpret_cast<uint8_t*>(out->items);
    const size_t copy = std::min<size_t>(boxes.item_size, out->item_size);
    for (uint32_t k = 0; k < count; ++k) {
      auto& o = *reinterpret_cast<saccade_object_t*>(dst + size_t(k) * out->item_size);
      std::memcpy(&o, src + size_t(k) * boxes.item_size, copy);
      if (o.attribute_count > SACCADE_OBJECT_MAX_ATTRIBUTES)
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'boxes': object " + std::to_string(k) +
                                                 " has attribute_count " +
                                                 std::to_string(o.attribute_count) + " > " +
                                                 std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES));
      set_attribute(o, k, "present", present);
      set_attribute(o, k, "motion", motion);
      set_attribute(o, k, "sound", sound);
    }
    out->count = count;

    Output<saccade_vector_t> flags = ctx.alloc_vector("present", 3, true);
    flags->data[0] = present ? 1.0f : 0.0f;
    flags->data[1] = motion ? 1.0f : 0.0f;
    flags->data[2] = sound ? 1.0f : 0.0f;
    set_name(*flags, 0, "present");
    set_name(*flags, 1, "motion");
    set_name(*flags, 2, "sound");
  }

 private:
  // Overwrites the attribute `name` or appends it.
  static void set_attribute(saccade_object_t& o, uint32_t index, const char* name, bool value) {
    for (uint32_t a = 0; a < o.attribute_count; ++a) {
      if (std::strncmp(o.attributes[a].name, name, SACCADE_NAME_SIZE) == 0) {
        o.attributes[a].value = value ? 1.0f : 0.0f;
        return;
      }
    }
    if (o.attribute_count >= SACCADE_OBJECT_MAX_ATTRIBUTES)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'boxes': object " + std::to_string(index) + " already has " +
                      std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES) +
                      " attributes, no room for '" + name + "'");
    saccade_attribute_t& a = o.attributes[o.attribute_count++];
    std::memset(a.name, 0, SACCADE_NAME_SIZE);
    std::strncpy(a.name, name, SACCADE_NAME_SIZE - 1);
    a.value = value ? 1.0f : 0.0f;
  }

  bool keep_all_;
  uint32_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(presence_node, Presence)

}  // namespace saccade::attention
