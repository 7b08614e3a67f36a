// JSON codecs (nlohmann-json) for objects, vectors and text, plus plain .txt for text.
// Schemas (every top-level object may also carry "timestamp_ns" and "frame_id"):
//   objects: {"objects": [{"id": 1, "label": "person", "score": 0.9, "box": [x, y, w, h],
//             "position": [x, y, z], "attributes": {"attention": 0.5}}]}  or the bare array;
//             every key of an object is optional (id -1, label "", score 0).
//   vector:  {"values": [0.1, null], "names": ["pan", "tilt"]}  or the bare array; null = NaN.
//   text:    {"text": "this is the kitchen"}  or the bare string.
#include <saccade/host/io.hpp>

#include "io_detail.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

namespace saccade::host {

using io_detail::fail;
using nlohmann::json;

namespace {

json parse(const std::filesystem::path& path) {
  const std::string text = io_detail::read_all(path);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    std::string what = e.what();  // "[json.exception.parse_error.101] parse error at ..."
    const size_t close = what.find("] ");
    if (close != std::string::npos) what.erase(0, close + 2);
    fail(path, "not valid JSON: " + what);
  }
}

void write_json(const std::filesystem::path& path, const json& j) {
  std::string text;
  try {
    text = j.dump(2);
  } catch (const json::type_error&) {
    fail(path, "a string is not valid UTF-8; JSON cannot hold it");
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  out << text << '\n';
  if (!out) fail(path, "write failed");
}

// Checks the keys of an object against the allowed ones.
void check_keys(const std::filesystem::path& path, const std::string& where, const json& j,
                std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok |= it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(path, where + "unknown key '" + it.key() + "' (expected " + list + ")");
    }
  }
}

std::string short_name(const std::filesystem::path& path, const std::string& where,
                       const json& j) {
  if (!j.is_string()) fail(path, where + "must be a string");
  const std::string s = j.get<std::string>();
  if (s.size() >= SACCADE_NAME_SIZE)
    fail(path, where + "'" + s + "' is longer than " + std::to_string(SACCADE_NAME_SIZE - 1) +
                   " bytes");
  return s;
}

float number(const std::filesystem::path& path, const std::string& where, const json& j,
             bool null_is_nan = false) {
  if (null_is_nan && j.is_null()) return std::numeric_limits<float>::quiet_NaN();
  if (!j.is_number()) fail(path, where + "must be a number, not " + j.dump());
  return j.get<float>();
}

void fixed_list(const std::filesystem::path& path, const std::string& where, const json& j,
                float* out, size_t n) {
  if (!j.is_array() || j.size() != n)
    fail(path, where + "must be an array of " + std::to_string(n) + " numbers");
  for (size_t k = 0; k < n; ++k)
    out[k] = number(path, where.substr(0, where.size() - 2) + "[" + std::to_string(k) + "]: ", j[k]);
}

// The top-level object's metadata keys, copied into the packet.
void read_meta(const std::filesystem::path& path, const json& j, saccade_packet_t& p) {
  if (!j.is_object()) return;
  if (j.contains("timestamp_ns")) {
    if (!j["timestamp_ns"].is_number_integer())
      fail(path, "timestamp_ns: must be an integer (nanoseconds)");
    p.timestamp_ns = j["timestamp_ns"].get<int64_t>();
  }
  if (j.contains("frame_id")) {
    if (!j["frame_id"].is_string()) fail(path, "frame_id: must be a string");
    const std::string f = j["frame_id"].get<std::string>();
    if (f.size() >= SACCADE_FRAME_ID_SIZE)
      fail(path, "frame_id: longer than " + std::to_string(SACCADE_FRAME_ID_SIZE - 1) + " bytes");
    io_detail::copy_name(p.frame_id, SACCADE_FRAME_ID_SIZE, f);
  }
}

json meta(const saccade_packet_t& p) {
  json j = json::object();
  j["timestamp_ns"] = p.timestamp_ns;
  j["frame_id"] = std::string(p.frame_id, strnlen(p.frame_id, SACCADE_FRAME_ID_SIZE));
  return j;
}

std::string fixed_string(const char* s, size_t size) { return std::string(s, strnlen(s, size)); }

}  // namespace

PacketRef read_objects(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path) {
  const json doc = parse(path);
  const json* list = &doc;
  if (doc.is_object()) {
    check_keys(path, "", doc, {"objects", "timestamp_ns", "frame_id"});
    if (!doc.contains("objects")) fail(path, "no \"objects\" array");
    list = &doc["objects"];
  }
  if (!list->is_array())
    fail(path, "expected {\"objects\": [...]} or an array of objects");
  const uint32_t n = static_cast<uint32_t>(list->size());
  PacketRef packet = packets.objects(pool, std::max<uint32_t>(n, 1));
  if (!packet) fail(path, "could not allocate " + std::to_string(n) + " objects");
  read_meta(path, doc, *packet.get());
  saccade_objects_t& objs = *packet.objects();
  for (uint32_t i = 0; i < n; ++i) {
    const json& o = (*list)[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    if (!o.is_object()) fail(path, at + ": must be an object");
    check_keys(path, at + ": ", o, {"id", "label", "score", "box", "position", "attributes"});
    auto* item = reinterpret_cast<saccade_object_t*>(reinterpret_cast<uint8_t*>(objs.items) +
                                                     static_cast<size_t>(i) * objs.item_size);
    std::memset(item, 0, sizeof *item);
    item->id = -1;
    if (o.contains("id")) {
      if (!o["id"].is_number_integer()) fail(path, at + ".id: must be an integer");
      item->id = o["id"].get<int64_t>();
    }
    if (o.contains("label"))
      io_detail::copy_name(item->label, SACCADE_NAME_SIZE,
                           short_name(path, at + ".label: ", o["label"]));
    if (o.contains("score")) item->score = number(path, at + ".score: ", o["score"]);
    if (o.contains("box")) {
      fixed_list(path, at + ".box: ", o["box"], item->box, 4);
      item->flags |= SACCADE_OBJECT_HAS_BOX;
    }
    if (o.contains("position")) {
      fixed_list(path, at + ".position: ", o["position"], item->position, 3);
      item->flags |= SACCADE_OBJECT_HAS_POSITION;
    }
    if (o.contains("attributes")) {
      const json& a = o["attributes"];
      if (!a.is_object())
        fail(path, at + ".attributes: must be an object of name: number");
      if (a.size() > SACCADE_OBJECT_MAX_ATTRIBUTES)
        fail(path, at + ".attributes: " + std::to_string(a.size()) + " attributes; at most " +
                       std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES));
      for (auto it = a.begin(); it != a.end(); ++it) {
        const std::string where = at + ".attributes." + it.key() + ": ";
        saccade_attribute_t& attr = item->attributes[item->attribute_count++];
        io_detail::copy_name(attr.name, SACCADE_NAME_SIZE, short_name(path, where, it.key()));
        attr.value = number(path, where, it.value());
      }
    }
  }
  objs.count = n;
  return packet;
}

void write_objects(const saccade_packet_t& packet, const std::filesystem::path& path) {
  const auto& objs = *static_cast<const saccade_objects_t*>(packet.payload);
  if (objs.count > 0 && (!objs.items || objs.item_size < sizeof(saccade_object_t)))
    fail(path, "object list has no items or an item_size smaller than saccade_object_t");
  json j = meta(packet);
  json list = json::array();
  for (uint32_t i = 0; i < objs.count; ++i) {
    const auto* item = reinterpret_cast<const saccade_object_t*>(
        reinterpret_cast<const uint8_t*>(objs.items) + static_cast<size_t>(i) * objs.item_size);
    json o;
    o["id"] = item->id;
    o["label"] = fixed_string(item->label, SACCADE_NAME_SIZE);
    o["score"] = item->score;
    if (item->flags & SACCADE_OBJECT_HAS_BOX)
      o["box"] = {item->box[0], item->box[1], item->box[2], item->box[3]};
    if (item->flags & SACCADE_OBJECT_HAS_POSITION)
      o["position"] = {item->position[0], item->position[1], item->position[2]};
    if (item->attribute_count) {
      json a = json::object();
      const uint32_t n = std::min<uint32_t>(item->attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
      for (uint32_t k = 0; k < n; ++k)
        a[fixed_string(item->attributes[k].name, SACCADE_NAME_SIZE)] = item->attributes[k].value;
      o["attributes"] = a;
    }
    list.push_back(o);
  }
  j["objects"] = list;
  write_json(path, j);
}

PacketRef read_vector(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path) {
  const json doc = parse(path);
  const json* values = &doc;
  const json* names = nullptr;
  if (doc.is_object()) {
    check_keys(path, "", doc, {"values", "names", "timestamp_ns", "frame_id"});
    if (!doc.contains("values")) fail(path, "no \"values\" array");
    values = &doc["values"];
    if (doc.contains("names")) names = &doc["names"];
  }
  if (!values->is_array())
    fail(path, "expected {\"values\": [...], \"names\": [...]} or an array of numbers");
  const uint32_t n = static_cast<uint32_t>(values->size());
  if (names && (!names->is_array() || names->size() != n))
    fail(path, "names: must be an array of " + std::to_string(n) +
                   " strings, one per value");
  PacketRef packet = packets.vector(pool, n, names != nullptr);
  if (!packet) fail(path, "could not allocate a vector of " + std::to_string(n));
  read_meta(path, doc, *packet.get());
  saccade_vector_t& v = *packet.vector();
  for (uint32_t i = 0; i < n; ++i) {
    const std::string at = "values[" + std::to_string(i) + "]: ";
    v.data[i] = number(path, at, (*values)[i], true);
    if (names)
      io_detail::copy_name(v.names + static_cast<size_t>(i) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE,
                           short_name(path, "names[" + std::to_string(i) + "]: ", (*names)[i]));
  }
  return packet;
}

void write_vector(const saccade_packet_t& packet, const std::filesystem::path& path) {
  const auto& v = *static_cast<const saccade_vector_t*>(packet.payload);
  if (v.count > 0 && !v.data) fail(path, "vector has no data");
  json j = meta(packet);
  json values = json::array();
  for (uint32_t i = 0; i < v.count; ++i) {
    if (std::isfinite(v.data[i]))
      values.push_back(v.data[i]);
    else if (std::isnan(v.data[i]))
      values.push_back(nullptr);
    else
      fail(path, "values[" + std::to_string(i) + "] is infinite; JSON cannot hold it");
  }
  j["values"] = values;
  if (v.names) {
    json names = json::array();
    for (uint32_t i = 0; i < v.count; ++i)
      names.push_back(fixed_string(v.names + static_cast<size_t>(i) * SACCADE_NAME_SIZE,
                                   SACCADE_NAME_SIZE));
    j["names"] = names;
  }
  write_json(path, j);
}

PacketRef read_text(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path) {
  std::string value;
  json doc;
  if (io_detail::has_extension(path, {"json"})) {
    doc = parse(path);
    if (doc.is_object()) {
      check_keys(path, "", doc, {"text", "timestamp_ns", "frame_id"});
      if (!doc.contains("text") || !doc["text"].is_string())
        fail(path, "expected {\"text\": \"...\"} or a JSON string");
      value = doc["text"].get<std::string>();
    } else if (doc.is_string()) {
      value = doc.get<std::string>();
    } else {
      fail(path, "expected {\"text\": \"...\"} or a JSON string");
    }
  } else {
    value = io_detail::read_all(path);
    // A text file's conventional final newline is not part of the text.
    if (!value.empty() && value.back() == '\n') value.pop_back();
    if (!value.empty() && value.back() == '\r') value.pop_back();
  }
  if (value.find('\0') != std::string::npos) fail(path, "text contains a NUL byte");
  if (value.size() >= UINT32_MAX) fail(path, "text too long");
  PacketRef packet = packets.text(pool, value);
  if (!packet) fail(path, "could not allocate " + std::to_string(value.size()) + " bytes of text");
  read_meta(path, doc, *packet.get());
  return packet;
}

void write_text(const saccade_packet_t& packet, const std::filesystem::path& path) {
  const auto& t = *static_cast<const saccade_text_t*>(packet.payload);
  if (t.length > 0 && !t.data) fail(path, "text has no data");
  const std::string value = t.length ? std::string(t.data, t.length) : std::string();
  if (io_detail::has_extension(path, {"json"})) {
    json j = meta(packet);
    j["text"] = value;
    write_json(path, j);
    return;
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot open for writing");
  out << value << '\n';
  if (!out) fail(path, "write failed");
}

}  // namespace saccade::host
