// Reading and writing objects packets in the saccade_detect and saccade_track nodes: a checked
// view of an input list (stepped by its item_size) and attribute updates that name the object on
// overflow.
#pragma once

#include <saccade/plugin.hpp>

#include <cstring>
#include <string>

namespace saccade::objects {

// The objects of input `port`, checked: items present, count within capacity, item_size large
// enough to hold a saccade_object_t, attribute counts within bounds.
class ObjectList {
 public:
  ObjectList(const saccade_objects_t& objects, const char* port) : o_(objects) {
    if (o_.count == 0) return;
    if (!o_.items || o_.count > o_.capacity || o_.item_size < sizeof(saccade_object_t))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string("input '") + port + "': malformed objects packet (count " +
                      std::to_string(o_.count) + ", capacity " + std::to_string(o_.capacity) +
                      ", item size " + std::to_string(o_.item_size) + ", at least " +
                      std::to_string(sizeof(saccade_object_t)) + " expected)");
    for (uint32_t k = 0; k < o_.count; ++k)
      if ((*this)[k].attribute_count > SACCADE_OBJECT_MAX_ATTRIBUTES)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    std::string("input '") + port + "': object " + std::to_string(k) +
                        " has attribute_count " + std::to_string((*this)[k].attribute_count) +
                        " > " + std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES));
  }
  uint32_t size() const { return o_.count; }
  const saccade_object_t& operator[](uint32_t k) const {
    return *reinterpret_cast<const saccade_object_t*>(
        reinterpret_cast<const uint8_t*>(o_.items) + size_t(k) * o_.item_size);
  }

 private:
  const saccade_objects_t& o_;
};

// Object k of an output packet.
inline saccade_object_t& item(saccade_objects_t& out, uint32_t k) {
  return *reinterpret_cast<saccade_object_t*>(reinterpret_cast<uint8_t*>(out.items) +
                                              size_t(k) * out.item_size);
}

// Overwrites the attribute `name` of `o` or appends it; an object that already has the maximum
// of other attributes is an error naming the port and the object.
inline void set_attribute(saccade_object_t& o, const char* name, float value, const char* port,
                          uint32_t index) {
  for (uint32_t a = 0; a < o.attribute_count; ++a)
    if (std::strncmp(o.attributes[a].name, name, SACCADE_NAME_SIZE) == 0) {
      o.attributes[a].value = value;
      return;
    }
  if (o.attribute_count >= SACCADE_OBJECT_MAX_ATTRIBUTES)
    throw Error(SACCADE_ERROR_BAD_INPUT,
                std::string("input '") + port + "': object " + std::to_string(index) +
                    " already has " + std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES) +
                    " attributes, no room for '" + name + "'");
  saccade_attribute_t& a = o.attributes[o.attribute_count++];
  std::memset(a.name, 0, SACCADE_NAME_SIZE);
  std::strncpy(a.name, name, SACCADE_NAME_SIZE - 1);
  a.value = value;
}

}  // namespace saccade::objects
