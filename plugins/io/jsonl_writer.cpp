// saccade.io.jsonl_writer — writes objects, vector and text packets as JSON lines: one record
// per packet, each line flushed as soon as it is written, so an interrupted run keeps every
// complete line.
//
// Ports (all optional inputs; ports are typed, so there is one per payload type):
//   in `objects` (saccade.objects), in `vector` (saccade.vector), in `text` (saccade.text).
// Every packet present on any input in a call is written, in port order (objects, vector,
// text), oldest first. The runner fires a node on its trigger input: here, all inputs being
// optional, the first connected one unless the config sets `trigger:`. With several inputs
// connected, set `trigger:` to the one that should set the pace, or use one writer per stream
// so that each record is written as it arrives. A packet seen again on the same input (a
// non-trigger input under the `latest` sync policy presents its newest packet on every firing)
// is written once.
// Params:
//   path    path, required: the output file; its folder is created
//   append  bool (default false): append to an existing file instead of truncating it at the
//           first start (a later start after stop always appends)
// Records (keys in this order):
//   {"port":"objects","timestamp_ns":..,"seq":..,"frame_id":"..","objects":[
//       {"id":..,"label":"..","score":..,"box":[x,y,w,h],"position":[x,y,z],
//        "attributes":{"name":value,...}}, ...]}      (box/position only when flagged)
//   {"port":"vector",...,"vector":[..],"names":[..]}  (names only when the vector has them)
//   {"port":"text",...,"text":".."}
// Non-finite floats are written as null; invalid UTF-8 is replaced by U+FFFD.
//
//   log:
//     plugin: saccade.io.jsonl_writer
//     inputs: { objects: tracker.objects }
//     params: { path: out/objects.jsonl }
#include "io_support.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace saccade::io {
namespace {

using json = nlohmann::ordered_json;

// A name stored in a fixed-size char array, up to its first NUL.
std::string fixed_string(const char* s, size_t size) { return std::string(s, strnlen(s, size)); }

class JsonlWriter : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.jsonl_writer")
        .name("JSON lines writer")
        .version("1.0.0")
        .summary("Writes objects, vector and text packets as one JSON record per line")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"io", "sink", "log"})
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS).optional().doc("Objects to log."))
        .input(Port::of("vector", SACCADE_TYPE_VECTOR).optional().doc("Vectors to log."))
        .input(Port::of("text", SACCADE_TYPE_TEXT).optional().doc("Text to log."))
        .param(Param::Path("path").required().doc("The JSON lines file to write."))
        .param(Param::Bool("append", false)
                   .doc("Append to an existing file instead of truncating it."));
  }

  explicit JsonlWriter(const Params& p)
      : path_(p.get_path("path")), append_(p.get_bool("append")) {
    if (path_.empty()) throw std::invalid_argument("jsonl_writer: path is empty");
  }
  ~JsonlWriter() { close(); }

  void start() {
    open();
    last_ = {};
  }
  void stop() { close(); }

  void process(Context& ctx) {
    if (!file_) open();
    for (const Packet& p : ctx.input("objects"))
      if (is_new(0, p)) write(p, "objects", objects_json(p.objects()));
    for (const Packet& p : ctx.input("vector"))
      if (is_new(1, p)) write(p, "vector", vector_json(p.vector()));
    for (const Packet& p : ctx.input("text")) {
      if (!is_new(2, p)) continue;
      const saccade_text_t& t = p.text();
      write(p, "text", json(std::string(t.data ? t.data : "", t.data ? t.length : 0)));
    }
  }

 private:
  // False if `p` is the packet last written from input `port`.
  bool is_new(size_t port, const Packet& p) {
    const Seen seen{p.raw(), p.seq(), p.timestamp_ns()};
    if (last_[port].packet == seen.packet && last_[port].seq == seen.seq &&
        last_[port].timestamp_ns == seen.timestamp_ns)
      return false;
    last_[port] = seen;
    return true;
  }

  static json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

  static json objects_json(const saccade_objects_t& objects) {
    json list = json::array();
    const auto* base = reinterpret_cast<const uint8_t*>(objects.items);
    for (uint32_t k = 0; k < objects.count && base; ++k) {
      const auto& o = *reinterpret_cast<const saccade_object_t*>(base + size_t(k) *
                                                                 objects.item_size);
      json item;
      item["id"] = o.id;
      item["label"] = fixed_string(o.label, SACCADE_NAME_SIZE);
      item["score"] = number(o.score);
      if (o.flags & SACCADE_OBJECT_HAS_BOX)
        item["box"] = {number(o.box[0]), number(o.box[1]), number(o.box[2]), number(o.box[3])};
      if (o.flags & SACCADE_OBJECT_HAS_POSITION)
        item["position"] = {number(o.position[0]), number(o.position[1]),
                            number(o.position[2])};
      json attributes = json::object();
      const uint32_t n = std::min<uint32_t>(o.attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
      for (uint32_t a = 0; a < n; ++a)
        attributes[fixed_string(o.attributes[a].name, SACCADE_NAME_SIZE)] =
            number(o.attributes[a].value);
      item["attributes"] = std::move(attributes);
      list.push_back(std::move(item));
    }
    return list;
  }

  static json vector_json(const saccade_vector_t& v) {
    json values = json::array();
    for (uint32_t k = 0; k < v.count && v.data; ++k) values.push_back(number(v.data[k]));
    return values;
  }

  void write(const Packet& p, const char* port, json payload) {
    json record;
    record["port"] = port;
    record["timestamp_ns"] = p.timestamp_ns();
    record["seq"] = p.seq();
    record["frame_id"] = fixed_string(p.frame_id(), SACCADE_FRAME_ID_SIZE);
    record[port] = std::move(payload);
    if (std::strcmp(port, "vector") == 0 && p.vector().names) {
      json names = json::array();
      for (uint32_t k = 0; k < p.vector().count; ++k)
        names.push_back(fixed_string(p.vector().names + size_t(k) * SACCADE_NAME_SIZE,
                                     SACCADE_NAME_SIZE));
      record["names"] = std::move(names);
    }
    line_ = record.dump(-1, ' ', false, json::error_handler_t::replace);
    line_ += '\n';
    if (std::fwrite(line_.data(), 1, line_.size(), file_) != line_.size() ||
        std::fflush(file_) != 0)
      throw Error(SACCADE_ERROR_IO,
                  "jsonl_writer: cannot write to '" + path_ + "': " + std::strerror(errno));
  }

  void open() {
    if (file_) return;
    create_parent_directories(fs::path(path_), "jsonl_writer");
    const bool truncate = !append_ && !opened_before_;
    file_ = std::fopen(path_.c_str(), truncate ? "w" : "a");
    if (!file_)
      throw Error(SACCADE_ERROR_IO, "jsonl_writer: cannot open '" + path_ +
                                        "' for writing: " + std::strerror(errno));
    opened_before_ = true;
  }
  void close() {
    if (!file_) return;
    std::fclose(file_);
    file_ = nullptr;
  }

  std::string path_;
  bool append_;
  bool opened_before_ = false;
  std::FILE* file_ = nullptr;
  std::string line_;
  struct Seen {
    const saccade_packet_t* packet = nullptr;
    uint64_t seq = 0;
    int64_t timestamp_ns = 0;
  };
  std::array<Seen, 3> last_{};
};

}  // namespace

SACCADE_NODE_CLASS(jsonl_writer_node, JsonlWriter)

}  // namespace saccade::io
