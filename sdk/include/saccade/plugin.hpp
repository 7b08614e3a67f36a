// Header-only C++20 authoring layer over the Saccade C ABI (saccade.h).
//
// A node is a class deriving from saccade::Node with
//   static saccade::Description describe();          // ports, params, metadata: once, as data
//   explicit MyNode(const saccade::Params& params);  // optional; reads typed params
//   void process(saccade::Context& ctx);             // or returns saccade_status_t
// and optionally start(), stop(), reset() and get_extension(const char*). A node becomes
// trainable by defining (the layer then offers saccade.ext.state/1 and saccade.ext.train/1):
//   void save(const std::string& path);   void load(const std::string& path);   // the model
//   void train_begin(const std::vector<std::string>& classes);  // or (classes, sample_count)
//   void train_add(saccade::Context& ctx, uint32_t label);  // ctx.input(...) as in process
//   void train_fit();
//   static constexpr uint32_t train_flags = SACCADE_TRAIN_INCREMENTAL;  // optional
//   static constexpr const char* model_param = "model";                 // optional
// save and load alone give only the state extension. A node with health figures (bad
// telegrams, reconnects) overrides Node::counters(); the layer then offers
// saccade.ext.counters/1 and `saccade run` prints them:
//   std::vector<saccade::Counter> counters() const override {   // [any-thread]: read atomics
//     return {{"bad_crc", bad_crc_.load(), "telegrams dropped for a wrong CRC-16"}};
//   }
// One macro,
//   SACCADE_PLUGIN("my-lib", "1.0.0", MyNode, OtherNode)
// in one source file of the library defines the exported `saccade_entry`. Libraries with one
// node per source file use SACCADE_NODE_CLASS in each file and SACCADE_PLUGIN_NODES once.
//
// Exceptions thrown by the constructor, process, start, stop, reset or the state and train
// methods never cross the ABI: they become a status with their message (saccade::Error(status,
// msg) → status, std::invalid_argument → SACCADE_ERROR_INVALID_ARGUMENT, std::bad_alloc →
// OUT_OF_MEMORY, anything else → SACCADE_ERROR_INTERNAL). The host has already checked every
// param's type and range against the description; a node checks only rules across params (by
// throwing std::invalid_argument from its constructor).
//
// Minimal node:
//   class Invert : public saccade::Node {
//    public:
//     static saccade::Description describe() {
//       return saccade::Description("org.example.invert")
//           .name("Invert").version("1.0.0").summary("255 - x for GRAY8 images")
//           .vendor("Example").license("Apache-2.0").flags(SACCADE_NODE_DETERMINISTIC)
//           .input(saccade::Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("input"))
//           .output(saccade::Port::image("inverted", {SACCADE_PIXEL_GRAY8}).doc("255 - x"));
//     }
//     void process(saccade::Context& ctx) {
//       saccade::ImageView in = ctx.image("image");
//       saccade::OutputImage out =
//           ctx.alloc_image("inverted", in.width(), in.height(), in.format());
//       for (uint32_t y = 0; y < in.height(); ++y)
//         for (uint32_t x = 0; x < in.width(); ++x) out.row(y)[x] = 255 - in.row(y)[x];
//     }
//   };
//   SACCADE_PLUGIN("example", "1.0.0", Invert);
#pragma once

#include <saccade/saccade.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace saccade {

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

// An error with an explicit status code (negative), e.g.
//   throw saccade::Error(SACCADE_ERROR_BAD_INPUT, "input 'image': width 0");
class Error : public std::runtime_error {
 public:
  Error(saccade_status_t status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  saccade_status_t status() const noexcept { return status_; }

 private:
  saccade_status_t status_;
};

// ---------------------------------------------------------------------------------------------
// Objects
// ---------------------------------------------------------------------------------------------

// Sets attribute `name` of `o` to `value`: overwrites the attribute when `o` has it, else
// appends it. A name longer than SACCADE_NAME_SIZE - 1 is cut. An object that already holds
// SACCADE_OBJECT_MAX_ATTRIBUTES other attributes is an Error (SACCADE_ERROR_BAD_INPUT) naming
// the object and the attribute.
// [any-thread] (touches only `o`)
inline void set_attribute(saccade_object_t& o, const char* name, float value) {
  for (uint32_t k = 0; k < o.attribute_count && k < SACCADE_OBJECT_MAX_ATTRIBUTES; ++k)
    if (std::strncmp(o.attributes[k].name, name, SACCADE_NAME_SIZE - 1) == 0) {
      o.attributes[k].value = value;
      return;
    }
  if (o.attribute_count >= SACCADE_OBJECT_MAX_ATTRIBUTES)
    throw Error(SACCADE_ERROR_BAD_INPUT,
                "object " + std::to_string(o.id) + " already has " +
                    std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES) + " attributes, no room for '" +
                    name + "'");
  saccade_attribute_t& a = o.attributes[o.attribute_count++];
  std::memset(a.name, 0, SACCADE_NAME_SIZE);
  std::strncpy(a.name, name, SACCADE_NAME_SIZE - 1);
  a.value = value;
}

namespace detail {
// An error whose message the host already holds (a host allocation returned NULL).
class Reported : public Error {
 public:
  using Error::Error;
};
}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Pixel formats
// ---------------------------------------------------------------------------------------------

// Bytes per pixel of a saccade_pixel_format_t, 0 if unknown.
constexpr uint32_t pixel_size(int32_t format) noexcept {
  switch (format) {
    case SACCADE_PIXEL_GRAY8: return 1;
    case SACCADE_PIXEL_GRAY16:
    case SACCADE_PIXEL_DEPTH16: return 2;
    case SACCADE_PIXEL_GRAY32F:
    case SACCADE_PIXEL_DEPTH32F: return 4;
    case SACCADE_PIXEL_RGB8:
    case SACCADE_PIXEL_BGR8: return 3;
    default: return 0;
  }
}

// "GRAY8", "DEPTH16", ...; "UNKNOWN" otherwise.
constexpr const char* format_name(int32_t format) noexcept {
  switch (format) {
    case SACCADE_PIXEL_GRAY8: return "GRAY8";
    case SACCADE_PIXEL_GRAY16: return "GRAY16";
    case SACCADE_PIXEL_GRAY32F: return "GRAY32F";
    case SACCADE_PIXEL_RGB8: return "RGB8";
    case SACCADE_PIXEL_BGR8: return "BGR8";
    case SACCADE_PIXEL_DEPTH16: return "DEPTH16";
    case SACCADE_PIXEL_DEPTH32F: return "DEPTH32F";
    default: return "UNKNOWN";
  }
}

// ---------------------------------------------------------------------------------------------
// Description: metadata, ports and params of a node, declared once as data
// ---------------------------------------------------------------------------------------------

class Description;
namespace detail {
class Descriptor;
}

class Port {
 public:
  // A port of any type id (SACCADE_TYPE_AUDIO, ..., or a third-party id).
  static Port of(std::string name, std::string type) {
    Port p;
    p.name_ = std::move(name);
    p.type_ = std::move(type);
    return p;
  }
  // An image port; `formats` are the pixel formats accepted (input) or produced (output),
  // empty = any.
  static Port image(std::string name, std::vector<int32_t> formats = {}) {
    Port p = of(std::move(name), SACCADE_TYPE_IMAGE);
    p.formats_ = std::move(formats);
    return p;
  }
  Port& doc(std::string text) {
    doc_ = std::move(text);
    return *this;
  }
  // An input that may stay unconnected.
  Port& optional() {
    flags_ |= SACCADE_PORT_OPTIONAL;
    return *this;
  }

 private:
  friend class detail::Descriptor;
  std::string name_, type_, doc_;
  std::vector<int32_t> formats_;
  uint32_t flags_ = 0;
  int32_t direction_ = 0;
  friend class Description;
};

class Param {
 public:
  static Param Bool(std::string name, bool default_value) {
    Param p(std::move(name), SACCADE_PARAM_BOOL);
    p.b_ = default_value;
    return p;
  }
  static Param Int(std::string name, int64_t default_value) {
    Param p(std::move(name), SACCADE_PARAM_INT);
    p.i_ = default_value;
    return p;
  }
  static Param Float(std::string name, double default_value) {
    Param p(std::move(name), SACCADE_PARAM_FLOAT);
    p.f_ = default_value;
    return p;
  }
  static Param String(std::string name, std::string default_value) {
    Param p(std::move(name), SACCADE_PARAM_STRING);
    p.s_ = std::move(default_value);
    return p;
  }
  // A file system path; the host resolves it relative to the config file before create.
  static Param Path(std::string name, std::string default_value = "") {
    Param p(std::move(name), SACCADE_PARAM_PATH);
    p.s_ = std::move(default_value);
    return p;
  }
  // One of `labels`; `default_label` must be one of them.
  static Param Enum(std::string name, std::vector<std::string> labels,
                    std::string_view default_label) {
    Param p(std::move(name), SACCADE_PARAM_ENUM);
    p.labels_ = std::move(labels);
    p.i_ = static_cast<int64_t>(p.labels_.size());  // invalid unless found: the host reports it
    for (size_t k = 0; k < p.labels_.size(); ++k)
      if (p.labels_[k] == default_label) p.i_ = static_cast<int64_t>(k);
    p.s_ = std::string(default_label);
    return p;
  }
  static Param FloatList(std::string name, std::vector<double> default_value) {
    Param p(std::move(name), SACCADE_PARAM_FLOAT_LIST);
    p.list_ = std::move(default_value);
    return p;
  }

  // Inclusive bounds (numbers; each element of a list).
  Param& min(double v) {
    min_ = v;
    flags_ |= SACCADE_PARAM_HAS_MIN;
    return *this;
  }
  Param& max(double v) {
    max_ = v;
    flags_ |= SACCADE_PARAM_HAS_MAX;
    return *this;
  }
  Param& range(double lo, double hi) { return min(lo).max(hi); }
  Param& step(double v) {
    step_ = v;
    return *this;
  }
  Param& unit(std::string u) {
    unit_ = std::move(u);
    return *this;
  }
  Param& doc(std::string text) {
    doc_ = std::move(text);
    return *this;
  }
  // No default: the config must give a value.
  Param& required() {
    flags_ |= SACCADE_PARAM_REQUIRED;
    return *this;
  }
  Param& tunable() {
    flags_ |= SACCADE_PARAM_TUNABLE;
    return *this;
  }
  // FLOAT_LIST: number of elements allowed; max 0 = unbounded.
  Param& count(uint32_t min_count, uint32_t max_count) {
    list_min_ = min_count;
    list_max_ = max_count;
    return *this;
  }

 private:
  friend class detail::Descriptor;
  Param(std::string name, int32_t type) : name_(std::move(name)), type_(type) {}
  std::string name_;
  int32_t type_;
  uint32_t flags_ = 0;
  bool b_ = false;
  int64_t i_ = 0;
  double f_ = 0;
  std::string s_;
  std::vector<double> list_;
  double min_ = 0, max_ = 0, step_ = 0;
  std::string unit_, doc_;
  std::vector<std::string> labels_;
  uint32_t list_min_ = 0, list_max_ = 0;
};

class Description {
 public:
  // `id`: permanent reverse-DNS id, e.g. "saccade.image.resize".
  explicit Description(std::string id) : id_(std::move(id)) {}
  Description& name(std::string v) { return set(name_, std::move(v)); }
  Description& version(std::string v) { return set(version_, std::move(v)); }
  Description& summary(std::string v) { return set(summary_, std::move(v)); }
  Description& vendor(std::string v) { return set(vendor_, std::move(v)); }
  Description& license(std::string v) { return set(license_, std::move(v)); }
  Description& paper(std::string v) { return set(paper_, std::move(v)); }
  // SACCADE_KIND_SOURCE, _FILTER (default) or _SINK.
  Description& kind(int32_t k) {
    kind_ = k;
    return *this;
  }
  Description& tags(std::vector<std::string> t) {
    tags_ = std::move(t);
    return *this;
  }
  // SACCADE_NODE_* bits.
  Description& flags(uint32_t f) {
    flags_ = f;
    return *this;
  }
  Description& input(Port p) {
    p.direction_ = SACCADE_PORT_INPUT;
    ports_.push_back(std::move(p));
    return *this;
  }
  Description& output(Port p) {
    p.direction_ = SACCADE_PORT_OUTPUT;
    ports_.push_back(std::move(p));
    return *this;
  }
  Description& param(Param p) {
    params_.push_back(std::move(p));
    return *this;
  }

 private:
  friend class detail::Descriptor;
  Description& set(std::string& field, std::string v) {
    field = std::move(v);
    return *this;
  }
  std::string id_, name_, version_, summary_, vendor_, license_, paper_;
  int32_t kind_ = SACCADE_KIND_FILTER;
  std::vector<std::string> tags_;
  uint32_t flags_ = 0;
  std::vector<Port> ports_;
  std::vector<Param> params_;
};

namespace detail {

// A Description frozen into the C structs of the ABI. Not copyable or movable: the C structs
// point into it, so it lives in one place (a function-local static) for the library's life.
class Descriptor {
 public:
  explicit Descriptor(Description d) : d_(std::move(d)) {
    for (const auto& t : d_.tags_) tag_ptrs_.push_back(t.c_str());
    ports_.reserve(d_.ports_.size());
    for (const auto& p : d_.ports_) {
      saccade_port_desc_t c{};
      c.struct_size = sizeof(saccade_port_desc_t);
      c.name = p.name_.c_str();
      c.direction = p.direction_;
      c.type = p.type_.c_str();
      c.formats = p.formats_.empty() ? nullptr : p.formats_.data();
      c.format_count = static_cast<uint32_t>(p.formats_.size());
      c.flags = p.flags_;
      c.doc = p.doc_.c_str();
      ports_.push_back(c);
    }
    for (const auto& c : ports_) {
      port_ptrs_.push_back(&c);
      (c.direction == SACCADE_PORT_INPUT ? inputs_ : outputs_).push_back(&c);
    }
    label_ptrs_.resize(d_.params_.size());
    params_.reserve(d_.params_.size());
    for (size_t k = 0; k < d_.params_.size(); ++k) {
      const Param& p = d_.params_[k];
      for (const auto& l : p.labels_) label_ptrs_[k].push_back(l.c_str());
      saccade_param_desc_t c{};
      c.struct_size = sizeof(saccade_param_desc_t);
      c.name = p.name_.c_str();
      c.type = p.type_;
      c.flags = p.flags_;
      c.default_value.type = p.type_;
      c.default_value.b = p.b_;
      c.default_value.i = p.i_;
      c.default_value.f = p.f_;
      c.default_value.s = p.s_.c_str();
      c.default_value.list = p.list_.empty() ? nullptr : p.list_.data();
      c.default_value.count = static_cast<uint32_t>(p.list_.size());
      c.min = p.min_;
      c.max = p.max_;
      c.step = p.step_;
      c.unit = p.unit_.c_str();
      c.enum_labels = label_ptrs_[k].empty() ? nullptr : label_ptrs_[k].data();
      c.enum_count = static_cast<uint32_t>(p.labels_.size());
      c.list_min_count = p.list_min_;
      c.list_max_count = p.list_max_;
      c.doc = p.doc_.c_str();
      params_.push_back(c);
    }
    for (const auto& c : params_) param_ptrs_.push_back(&c);

    c_.struct_size = sizeof(saccade_node_descriptor_t);
    c_.id = d_.id_.c_str();
    c_.name = d_.name_.c_str();
    c_.version = d_.version_.c_str();
    c_.summary = d_.summary_.c_str();
    c_.vendor = d_.vendor_.c_str();
    c_.license = d_.license_.c_str();
    c_.kind = d_.kind_;
    c_.tags = tag_ptrs_.empty() ? nullptr : tag_ptrs_.data();
    c_.tag_count = static_cast<uint32_t>(tag_ptrs_.size());
    c_.paper = d_.paper_.empty() ? nullptr : d_.paper_.c_str();
    c_.flags = d_.flags_;
    c_.ports = port_ptrs_.empty() ? nullptr : port_ptrs_.data();
    c_.port_count = static_cast<uint32_t>(port_ptrs_.size());
    c_.params = param_ptrs_.empty() ? nullptr : param_ptrs_.data();
    c_.param_count = static_cast<uint32_t>(param_ptrs_.size());
  }
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;

  const saccade_node_descriptor_t& c() const { return c_; }
  const std::string& id() const { return d_.id_; }
  const std::vector<const saccade_port_desc_t*>& inputs() const { return inputs_; }
  const std::vector<const saccade_port_desc_t*>& outputs() const { return outputs_; }

  uint32_t input_index(std::string_view name) const { return find(inputs_, name, "input"); }
  uint32_t output_index(std::string_view name) const { return find(outputs_, name, "output"); }

  // Index of a param, checking that the node reads it with its declared type.
  uint32_t param_index(std::string_view name, std::initializer_list<int32_t> types,
                       const char* accessor) const {
    for (uint32_t k = 0; k < params_.size(); ++k) {
      if (name != params_[k].name) continue;
      for (int32_t t : types)
        if (t == params_[k].type) return k;
      throw Error(SACCADE_ERROR_INTERNAL, "node '" + d_.id_ + "' reads param '" +
                                              std::string(name) + "' with " + accessor +
                                              ", which does not match its declared type");
    }
    throw Error(SACCADE_ERROR_INTERNAL,
                "node '" + d_.id_ + "' reads param '" + std::string(name) + "', which it does "
                "not declare");
  }

 private:
  uint32_t find(const std::vector<const saccade_port_desc_t*>& ports, std::string_view name,
                const char* what) const {
    for (uint32_t k = 0; k < ports.size(); ++k)
      if (name == ports[k]->name) return k;
    std::string known;
    for (const auto* p : ports) known += (known.empty() ? "" : ", ") + std::string(p->name);
    throw Error(SACCADE_ERROR_INTERNAL, "node '" + d_.id_ + "' has no " + what + " port '" +
                                            std::string(name) + "' (" + what + "s: " +
                                            (known.empty() ? "none" : known) + ")");
  }

  Description d_;
  std::vector<const char*> tag_ptrs_;
  std::vector<saccade_port_desc_t> ports_;
  std::vector<const saccade_port_desc_t*> port_ptrs_, inputs_, outputs_;
  std::vector<std::vector<const char*>> label_ptrs_;
  std::vector<saccade_param_desc_t> params_;
  std::vector<const saccade_param_desc_t*> param_ptrs_;
  saccade_node_descriptor_t c_{};
};

// The host of the instance being constructed (create is [main]; one at a time per thread).
inline thread_local const saccade_host_t* constructing_host = nullptr;

// The host's thread budget (saccade.ext.threads/1), or 0 when the host offers none.
inline uint32_t host_threads(const saccade_host_t* host) noexcept {
  if (!host || !host->get_extension) return 0;
  const auto* ext =
      static_cast<const saccade_ext_threads_t*>(host->get_extension(host, SACCADE_EXT_THREADS));
  if (!ext || !SACCADE_HAS_FIELD(ext, saccade_ext_threads_t, count) || !ext->count) return 0;
  return ext->count(host);
}

// Run by every node's create before the node is constructed, when set. Headers of the SDK that
// wrap a library with a worker pool of its own install it (saccade/opencv.hpp: OpenCV's pool
// follows the host's thread budget).
inline void (*create_hook)(const saccade_host_t* host) noexcept = nullptr;

inline void report(const saccade_host_t* host, const char* message) noexcept {
  if (host && host->set_error) host->set_error(host, (message && *message) ? message
                                                                            : "unspecified error");
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Params: typed read access in the constructor
// ---------------------------------------------------------------------------------------------

// Values handed to create, already checked by the host against type and range. Reading a param
// the node does not declare, or with the wrong accessor, throws (a bug in the node).
// Strings and lists are copied: the host's storage is valid only during create.
class Params {
 public:
  Params(const detail::Descriptor& d, const saccade_value_t* values)
      : d_(&d), values_(values) {}

  bool get_bool(std::string_view name) const {
    return at(name, {SACCADE_PARAM_BOOL}, "get_bool").b;
  }
  int64_t get_int(std::string_view name) const {
    return at(name, {SACCADE_PARAM_INT}, "get_int").i;
  }
  double get_float(std::string_view name) const {
    const saccade_value_t& v = at(name, {SACCADE_PARAM_FLOAT, SACCADE_PARAM_INT}, "get_float");
    return v.type == SACCADE_PARAM_INT ? static_cast<double>(v.i) : v.f;
  }
  std::string get_string(std::string_view name) const {
    const saccade_value_t& v =
        at(name, {SACCADE_PARAM_STRING, SACCADE_PARAM_PATH, SACCADE_PARAM_ENUM}, "get_string");
    return v.s ? v.s : "";
  }
  std::string get_path(std::string_view name) const {
    const saccade_value_t& v = at(name, {SACCADE_PARAM_PATH}, "get_path");
    return v.s ? v.s : "";
  }
  // Index of the chosen label.
  int64_t get_enum(std::string_view name) const {
    return at(name, {SACCADE_PARAM_ENUM}, "get_enum").i;
  }
  std::string get_enum_label(std::string_view name) const {
    const saccade_value_t& v = at(name, {SACCADE_PARAM_ENUM}, "get_enum_label");
    return v.s ? v.s : "";
  }
  std::vector<double> get_list(std::string_view name) const {
    const saccade_value_t& v = at(name, {SACCADE_PARAM_FLOAT_LIST}, "get_list");
    return v.list ? std::vector<double>(v.list, v.list + v.count) : std::vector<double>{};
  }
  const saccade_value_t& raw(uint32_t index) const { return values_[index]; }

 private:
  const saccade_value_t& at(std::string_view name, std::initializer_list<int32_t> types,
                            const char* accessor) const {
    return values_[d_->param_index(name, types, accessor)];
  }
  const detail::Descriptor* d_;
  const saccade_value_t* values_;
};

// ---------------------------------------------------------------------------------------------
// Packets
// ---------------------------------------------------------------------------------------------

// Read-only view of an image payload. Rows are `stride` bytes apart: always use row().
class ImageView {
 public:
  ImageView() = default;
  explicit ImageView(const saccade_image_t* image) : image_(image) {}
  uint32_t width() const { return image_->width; }
  uint32_t height() const { return image_->height; }
  uint32_t stride() const { return image_->stride; }
  int32_t format() const { return image_->format; }
  const uint8_t* data() const { return image_->data; }
  template <class T = uint8_t>
  const T* row(uint32_t y) const {
    return reinterpret_cast<const T*>(image_->data + static_cast<size_t>(y) * image_->stride);
  }
  bool has_intrinsics() const { return image_->has_intrinsics != 0; }
  const saccade_intrinsics_t& intrinsics() const { return image_->intrinsics; }
  const saccade_image_t& raw() const { return *image_; }

 private:
  const saccade_image_t* image_ = nullptr;
};

// An image output packet being filled by the node (it is already in its output slot).
class OutputImage {
 public:
  OutputImage(saccade_packet_t* packet, saccade_image_t* image) : packet_(packet), image_(image) {}
  uint32_t width() const { return image_->width; }
  uint32_t height() const { return image_->height; }
  uint32_t stride() const { return image_->stride; }
  int32_t format() const { return image_->format; }
  uint8_t* data() const { return image_->data; }
  template <class T = uint8_t>
  T* row(uint32_t y) const {
    return reinterpret_cast<T*>(image_->data + static_cast<size_t>(y) * image_->stride);
  }
  void set_intrinsics(const saccade_intrinsics_t& k) const {
    image_->intrinsics = k;
    image_->has_intrinsics = 1;
  }
  ImageView view() const { return ImageView(image_); }
  saccade_image_t& raw() const { return *image_; }
  saccade_packet_t* packet() const { return packet_; }

 private:
  saccade_packet_t* packet_;
  saccade_image_t* image_;
};

// Any other output packet being filled: its packet and typed payload.
template <class Payload>
struct Output {
  saccade_packet_t* packet;
  Payload* payload;
  Payload* operator->() const { return payload; }
  Payload& operator*() const { return *payload; }
};

// One reference to a packet kept across calls (a previous frame). Releases on destruction.
class Retained {
 public:
  Retained() = default;
  // Adds a reference to `packet`.
  Retained(const saccade_host_t* host, const saccade_packet_t* packet)
      : host_(host), packet_(packet) {
    if (packet_) host_->retain(host_, packet_);
  }
  Retained(const Retained& o) : Retained(o.host_, o.packet_) {}
  Retained(Retained&& o) noexcept : host_(o.host_), packet_(o.packet_) { o.packet_ = nullptr; }
  Retained& operator=(Retained o) noexcept {
    std::swap(host_, o.host_);
    std::swap(packet_, o.packet_);
    return *this;
  }
  ~Retained() { reset(); }
  void reset() noexcept {
    if (packet_) host_->release(host_, packet_);
    packet_ = nullptr;
  }
  const saccade_packet_t* get() const { return packet_; }
  const saccade_host_t* host() const { return host_; }
  explicit operator bool() const { return packet_ != nullptr; }
  // The image payload, or an error if the packet is not an image.
  ImageView image() const {
    if (!packet_ || !packet_->type || std::strcmp(packet_->type, SACCADE_TYPE_IMAGE) != 0)
      throw Error(SACCADE_ERROR_INTERNAL, "retained packet is not an image");
    return ImageView(static_cast<const saccade_image_t*>(packet_->payload));
  }

 private:
  const saccade_host_t* host_ = nullptr;
  const saccade_packet_t* packet_ = nullptr;
};

// A packet received on an input port, valid during process (retain() to keep it longer). The
// typed accessors check the type and throw SACCADE_ERROR_BAD_INPUT naming the port.
class Packet {
 public:
  Packet(const saccade_packet_t* packet, const saccade_port_desc_t* port,
         const saccade_host_t* host)
      : p_(packet), port_(port), host_(host) {}
  const saccade_packet_t* raw() const { return p_; }
  std::string_view type() const { return p_->type ? p_->type : ""; }
  int64_t timestamp_ns() const { return p_->timestamp_ns; }
  uint64_t seq() const { return p_->seq; }
  const char* frame_id() const { return p_->frame_id; }
  bool is(std::string_view type_id) const { return type() == type_id; }
  Retained retain() const { return Retained(host_, p_); }

  // The image, checked: non-empty, a known pixel format the port accepts, stride large enough,
  // data present.
  ImageView image() const {
    const auto* im = static_cast<const saccade_image_t*>(payload(SACCADE_TYPE_IMAGE));
    const uint32_t bpp = pixel_size(im->format);
    if (bpp == 0) fail("unknown pixel format " + std::to_string(im->format));
    if (port_->format_count > 0) {
      bool accepted = false;
      for (uint32_t k = 0; k < port_->format_count; ++k)
        accepted = accepted || port_->formats[k] == im->format;
      if (!accepted) {
        // Built only on failure: the accepted path must not allocate (steady state).
        std::string list;
        for (uint32_t k = 0; k < port_->format_count; ++k)
          list += (k ? ", " : "") + std::string(format_name(port_->formats[k]));
        fail(std::string("pixel format ") + format_name(im->format) + " is not accepted (" +
             list + ")");
      }
    }
    if (im->width == 0 || im->height == 0)
      fail("empty image (" + std::to_string(im->width) + "x" + std::to_string(im->height) + ")");
    if (static_cast<uint64_t>(im->stride) < static_cast<uint64_t>(im->width) * bpp)
      fail("stride " + std::to_string(im->stride) + " is smaller than width " +
           std::to_string(im->width) + " x " + std::to_string(bpp) + " bytes");
    if (!im->data) fail("image has no data");
    return ImageView(im);
  }
  const saccade_audio_t& audio() const {
    return *static_cast<const saccade_audio_t*>(payload(SACCADE_TYPE_AUDIO));
  }
  const saccade_points_t& points() const {
    return *static_cast<const saccade_points_t*>(payload(SACCADE_TYPE_POINTS));
  }
  const saccade_objects_t& objects() const {
    return *static_cast<const saccade_objects_t*>(payload(SACCADE_TYPE_OBJECTS));
  }
  const saccade_vector_t& vector() const {
    return *static_cast<const saccade_vector_t*>(payload(SACCADE_TYPE_VECTOR));
  }
  const saccade_text_t& text() const {
    return *static_cast<const saccade_text_t*>(payload(SACCADE_TYPE_TEXT));
  }
  // Payload of a third-party type id.
  const saccade_blob_t& blob() const {
    if (!p_->payload) fail("packet has no payload");
    return *static_cast<const saccade_blob_t*>(p_->payload);
  }

 private:
  const void* payload(const char* type_id) const {
    if (!is(type_id))
      fail(std::string("expected a ") + type_id + " packet, got '" + std::string(type()) + "'");
    if (!p_->payload) fail("packet has no payload");
    return p_->payload;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(SACCADE_ERROR_BAD_INPUT, std::string("input '") + port_->name + "': " + what);
  }
  const saccade_packet_t* p_;
  const saccade_port_desc_t* port_;
  const saccade_host_t* host_;
};

// All packets an input received for this call, oldest first: 0 or 1, several with the `window`
// sync policy, 0 for an optional input that is unconnected or has nothing this tick.
class Input {
 public:
  Input(const saccade_input_t* in, const saccade_port_desc_t* port, const saccade_host_t* host)
      : in_(in), port_(port), host_(host) {}
  bool present() const { return in_ && in_->count > 0; }
  uint32_t size() const { return in_ ? in_->count : 0; }
  Packet operator[](uint32_t i) const { return Packet(in_->packets[i], port_, host_); }
  // The newest packet; SACCADE_ERROR_BAD_INPUT if there is none.
  Packet latest() const {
    if (!present())
      throw Error(SACCADE_ERROR_BAD_INPUT, std::string("input '") + port_->name +
                                               "' has no packet for this call");
    return (*this)[in_->count - 1];
  }
  const char* name() const { return port_->name; }

  class iterator {
   public:
    iterator(const Input* in, uint32_t i) : in_(in), i_(i) {}
    Packet operator*() const { return (*in_)[i_]; }
    iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator==(const iterator& o) const { return i_ == o.i_; }

   private:
    const Input* in_;
    uint32_t i_;
  };
  iterator begin() const { return iterator(this, 0); }
  iterator end() const { return iterator(this, size()); }

 private:
  const saccade_input_t* in_;
  const saccade_port_desc_t* port_;
  const saccade_host_t* host_;
};

// ---------------------------------------------------------------------------------------------
// Context: what process sees
// ---------------------------------------------------------------------------------------------

class Context {
 public:
  Context(const detail::Descriptor& d, const saccade_host_t* host,
          const saccade_process_args_t* args)
      : d_(&d), host_(host), args_(args) {}

  int64_t timestamp_ns() const { return args_->timestamp_ns; }
  const saccade_host_t* host() const { return host_; }
  const saccade_process_args_t& raw() const { return *args_; }

  Input input(uint32_t index) const {
    if (index >= d_->inputs().size())
      throw Error(SACCADE_ERROR_INTERNAL, "node '" + d_->id() + "' has no input " +
                                              std::to_string(index));
    const saccade_input_t* in = index < args_->input_count ? &args_->inputs[index] : nullptr;
    return Input(in, d_->inputs()[index], host_);
  }
  Input input(std::string_view name) const { return input(d_->input_index(name)); }
  // True if the input has at least one packet this call.
  bool has(std::string_view name) const { return input(name).present(); }
  // The newest packet of an input as a checked image.
  ImageView image(std::string_view name) const { return input(name).latest().image(); }
  ImageView image(uint32_t index) const { return input(index).latest().image(); }

  // Output allocation: the packet goes straight into the output slot (replacing and releasing
  // anything stored there before); the host releases it if process then fails.
  OutputImage alloc_image(std::string_view port, uint32_t width, uint32_t height,
                          int32_t format) const {
    return alloc_image(d_->output_index(port), width, height, format);
  }
  OutputImage alloc_image(uint32_t port, uint32_t width, uint32_t height, int32_t format) const {
    check_port(port, SACCADE_TYPE_IMAGE);
    if (pixel_size(format) == 0)
      throw Error(SACCADE_ERROR_INTERNAL, std::string("output '") + out_name(port) +
                                              "': unknown pixel format " + std::to_string(format));
    saccade_packet_t* p = store(port, host_->alloc_image(host_, port, width, height, format));
    return OutputImage(p, static_cast<saccade_image_t*>(p->payload));
  }
  template <class Port>
  Output<saccade_audio_t> alloc_audio(Port port, uint32_t sample_rate, uint32_t channels,
                                      uint32_t frames) const {
    const uint32_t i = index(port);
    check_port(i, SACCADE_TYPE_AUDIO);
    return typed<saccade_audio_t>(i, host_->alloc_audio(host_, i, sample_rate, channels, frames));
  }
  template <class Port>
  Output<saccade_points_t> alloc_points(Port port, uint32_t width, uint32_t height,
                                        uint32_t fields) const {
    const uint32_t i = index(port);
    check_port(i, SACCADE_TYPE_POINTS);
    return typed<saccade_points_t>(i, host_->alloc_points(host_, i, width, height, fields));
  }
  template <class Port>
  Output<saccade_objects_t> alloc_objects(Port port, uint32_t capacity) const {
    const uint32_t i = index(port);
    check_port(i, SACCADE_TYPE_OBJECTS);
    return typed<saccade_objects_t>(i, host_->alloc_objects(host_, i, capacity));
  }
  template <class Port>
  Output<saccade_vector_t> alloc_vector(Port port, uint32_t count, bool with_names) const {
    const uint32_t i = index(port);
    check_port(i, SACCADE_TYPE_VECTOR);
    return typed<saccade_vector_t>(i, host_->alloc_vector(host_, i, count, with_names));
  }
  template <class Port>
  Output<saccade_text_t> alloc_text(Port port, uint32_t capacity) const {
    const uint32_t i = index(port);
    check_port(i, SACCADE_TYPE_TEXT);
    return typed<saccade_text_t>(i, host_->alloc_text(host_, i, capacity));
  }
  // A text output holding `value`.
  template <class Port>
  Output<saccade_text_t> set_text(Port port, std::string_view value) const {
    Output<saccade_text_t> out = alloc_text(port, static_cast<uint32_t>(value.size()));
    std::memcpy(out->data, value.data(), value.size());
    out->data[value.size()] = '\0';
    out->length = static_cast<uint32_t>(value.size());
    return out;
  }
  template <class Port>
  Output<saccade_blob_t> alloc_blob(Port port, uint32_t size) const {
    const uint32_t i = index(port);
    return typed<saccade_blob_t>(i, host_->alloc_blob(host_, i, size));
  }

  // Sends an input (or a retained) packet unchanged on an output: retain + store, no copy.
  template <class Port>
  void forward(Port port, const Packet& packet) const {
    forward_raw(index(port), packet.raw());
  }
  template <class Port>
  void forward(Port port, const Retained& packet) const {
    forward_raw(index(port), packet.get());
  }

 private:
  uint32_t index(uint32_t port) const { return port; }
  uint32_t index(std::string_view port) const { return d_->output_index(port); }
  uint32_t index(const char* port) const { return d_->output_index(port); }
  const char* out_name(uint32_t port) const {
    return port < d_->outputs().size() ? d_->outputs()[port]->name : "?";
  }
  void check_port(uint32_t port, const char* type) const {
    if (port >= d_->outputs().size() || port >= args_->output_count)
      throw Error(SACCADE_ERROR_INTERNAL, "node '" + d_->id() + "' has no output " +
                                              std::to_string(port));
    if (std::strcmp(d_->outputs()[port]->type, type) != 0)
      throw Error(SACCADE_ERROR_INTERNAL, std::string("output '") + out_name(port) +
                                              "' is of type " + d_->outputs()[port]->type +
                                              ", not " + type);
  }
  saccade_packet_t* store(uint32_t port, saccade_packet_t* p) const {
    // The host has already recorded why the allocation failed.
    if (!p) throw detail::Reported(SACCADE_ERROR_OUT_OF_MEMORY, "");
    saccade_packet_t*& slot = args_->outputs[port];
    if (slot) host_->release(host_, slot);
    slot = p;
    return p;
  }
  template <class Payload>
  Output<Payload> typed(uint32_t port, saccade_packet_t* p) const {
    store(port, p);
    return Output<Payload>{p, static_cast<Payload*>(p->payload)};
  }
  void forward_raw(uint32_t port, const saccade_packet_t* p) const {
    if (port >= d_->outputs().size() || port >= args_->output_count)
      throw Error(SACCADE_ERROR_INTERNAL, "node '" + d_->id() + "' has no output " +
                                              std::to_string(port));
    if (!p) throw Error(SACCADE_ERROR_INTERNAL, "forwarding an empty packet");
    host_->retain(host_, p);
    // Inputs are read-only for everyone; the host only reads a forwarded packet.
    store(port, const_cast<saccade_packet_t*>(p));
  }

  const detail::Descriptor* d_;
  const saccade_host_t* host_;
  const saccade_process_args_t* args_;
};

// ---------------------------------------------------------------------------------------------
// Node: base class with host services
// ---------------------------------------------------------------------------------------------

// One health figure of a node (saccade.ext.counters/1): a short [a-z0-9_] name unique within
// the node (at most SACCADE_COUNTER_NAME_SIZE - 1 bytes), the count since create, one line of
// doc (at most SACCADE_COUNTER_DOC_SIZE - 1 bytes; longer text is cut).
struct Counter {
  std::string name;
  uint64_t value = 0;
  std::string doc;
};

class Node {
 public:
  // Picks up the host services of the instance being created.
  Node() : host_(detail::constructing_host) {}
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  virtual ~Node() = default;

  // Lifecycle defaults; a node defines its own to do something.
  void start() {}
  void stop() {}
  void reset() {}

  // The node's counters, same names in the same order on every call. Called from any thread
  // while process runs, so a node keeps the values in std::atomic. A node that overrides it
  // offers saccade.ext.counters/1. [any-thread]
  virtual std::vector<Counter> counters() const { return {}; }

 protected:
  const saccade_host_t* host() const { return host_; }
  void debug(const std::string& m) const { log(SACCADE_LOG_DEBUG, m); }
  void info(const std::string& m) const { log(SACCADE_LOG_INFO, m); }
  void warn(const std::string& m) const { log(SACCADE_LOG_WARNING, m); }
  void error(const std::string& m) const { log(SACCADE_LOG_ERROR, m); }
  void log(int32_t level, const std::string& m) const {
    if (host_ && host_->log) host_->log(host_, level, m.c_str());
  }
  // Keeps a packet past the current call.
  Retained retain(const Packet& p) const { return Retained(host_, p.raw()); }
  int64_t now_ns() const { return host_->now_ns(host_); }
  // Threads the host runs nodes on (saccade.ext.threads/1), 0 when it sets no budget: the
  // most a library's own worker pool may use.
  uint32_t host_threads() const { return detail::host_threads(host_); }
  void progress(double fraction, const std::string& message) const {
    if (host_->progress) host_->progress(host_, fraction, message.c_str());
  }
  // A path relative to the config file's directory.
  std::string resolve_path(const std::string& path) const {
    std::vector<char> out(4096);
    if (host_->resolve_path(host_, path.c_str(), out.data(), static_cast<uint32_t>(out.size())) !=
        SACCADE_OK)
      throw Error(SACCADE_ERROR_IO, "cannot resolve path '" + path + "'");
    return out.data();
  }

 private:
  const saccade_host_t* host_;
};

// ---------------------------------------------------------------------------------------------
// ABI adapters (used by SACCADE_PLUGIN)
// ---------------------------------------------------------------------------------------------

namespace detail {

// Runs `f`, turning every exception into a status with its message.
template <class F>
saccade_status_t guarded(const saccade_host_t* host, F&& f) noexcept {
  try {
    return f();
  } catch (const Reported& e) {
    return e.status();
  } catch (const Error& e) {
    report(host, e.what());
    return e.status() < 0 ? e.status() : SACCADE_ERROR_INTERNAL;
  } catch (const std::invalid_argument& e) {
    report(host, e.what());
    return SACCADE_ERROR_INVALID_ARGUMENT;
  } catch (const std::bad_alloc&) {
    report(host, "out of memory");
    return SACCADE_ERROR_OUT_OF_MEMORY;
  } catch (const std::exception& e) {
    report(host, e.what());
    return SACCADE_ERROR_INTERNAL;
  } catch (...) {
    report(host, "unknown exception");
    return SACCADE_ERROR_INTERNAL;
  }
}

template <class F>
saccade_status_t call_status(F&& f) {
  if constexpr (std::is_void_v<decltype(f())>) {
    f();
    return SACCADE_OK;
  } else {
    return static_cast<saccade_status_t>(f());
  }
}

// True if T declares its own counters() (otherwise &T::counters names Node's).
template <class T>
constexpr bool overrides_counters() {
  if constexpr (requires { &T::counters; }) {
    return !std::is_same_v<decltype(&T::counters), std::vector<Counter> (Node::*)() const>;
  } else {
    return false;
  }
}

template <class T>
struct Adapter {
  static const Descriptor& descriptor() {
    static const Descriptor d(T::describe());
    return d;
  }

  struct Instance {
    saccade_node_t node{};
    const saccade_host_t* host = nullptr;
    std::unique_ptr<T> object;
    uint32_t class_count = 0;  // of the current training session
  };

  static const saccade_node_t* create(const saccade_host_t* host, const saccade_value_t* params,
                                      uint32_t param_count) noexcept {
    if (!host) return nullptr;
    auto inst = std::unique_ptr<Instance>(new (std::nothrow) Instance);
    if (!inst) {
      report(host, "out of memory");
      return nullptr;
    }
    const saccade_status_t status = guarded(host, [&]() -> saccade_status_t {
      const Descriptor& d = descriptor();
      if (param_count != d.c().param_count || (param_count > 0 && !params))
        throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                    "create '" + d.id() + "': expected " + std::to_string(d.c().param_count) +
                        " param values, got " + std::to_string(param_count));
      struct HostScope {
        explicit HostScope(const saccade_host_t* h) { constructing_host = h; }
        ~HostScope() { constructing_host = nullptr; }
      } scope(host);
      if (create_hook) create_hook(host);
      if constexpr (std::is_constructible_v<T, const Params&>) {
        inst->object = std::make_unique<T>(Params(d, params));
      } else {
        inst->object = std::make_unique<T>();
      }
      return SACCADE_OK;
    });
    if (status != SACCADE_OK) return nullptr;
    inst->host = host;
    inst->node.struct_size = sizeof(saccade_node_t);
    inst->node.node_data = inst.get();
    inst->node.start = &start;
    inst->node.process = &process;
    inst->node.stop = &stop;
    inst->node.reset = &reset;
    inst->node.destroy = &destroy;
    inst->node.get_extension = &get_extension;
    return &inst.release()->node;
  }

  static Instance& self(const saccade_node_t* node) {
    return *static_cast<Instance*>(node->node_data);
  }

  static saccade_status_t start(const saccade_node_t* node) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] { return call_status([&] { return i.object->start(); }); });
  }
  static saccade_status_t stop(const saccade_node_t* node) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] { return call_status([&] { return i.object->stop(); }); });
  }
  static saccade_status_t reset(const saccade_node_t* node) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] { return call_status([&] { return i.object->reset(); }); });
  }
  static saccade_status_t process(const saccade_node_t* node,
                                  const saccade_process_args_t* args) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] {
      if (!args) throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "process called without args");
      Context ctx(descriptor(), i.host, args);
      return call_status([&] { return i.object->process(ctx); });
    });
  }
  static void destroy(const saccade_node_t* node) noexcept {
    delete static_cast<Instance*>(node->node_data);
  }
  static const void* get_extension(const saccade_node_t* node, const char* id) noexcept {
    if (!id) return nullptr;
    if constexpr (requires(T& t, const char* s) { t.get_extension(s); }) {
      try {
        if (const void* ext = self(node).object->get_extension(id)) return ext;
      } catch (...) {
        return nullptr;
      }
    }
    // Function-local tables: a node without the methods never instantiates them.
    if constexpr (kHasState) {
      static const saccade_ext_state_t state{sizeof(saccade_ext_state_t), model_param(), &save,
                                             &load};
      if (std::strcmp(id, SACCADE_EXT_STATE) == 0) return &state;
    }
    if constexpr (kHasTrain) {
      static const saccade_ext_train_t train{sizeof(saccade_ext_train_t), train_flags(),
                                             &train_begin, &train_add, &train_fit};
      if (std::strcmp(id, SACCADE_EXT_TRAIN) == 0) return &train;
    }
    if constexpr (kHasCounters) {
      static const saccade_ext_counters_t counters{sizeof(saccade_ext_counters_t),
                                                   &counter_count, &counter_get};
      if (std::strcmp(id, SACCADE_EXT_COUNTERS) == 0) return &counters;
    }
    (void)node;
    return nullptr;
  }

  // State and train extensions, when T defines the methods.
  static constexpr bool kHasState = requires(T& t, const std::string& path) {
    t.save(path);
    t.load(path);
  };
  static constexpr bool kBeginWithCount =
      requires(T& t, const std::vector<std::string>& c, uint32_t n) { t.train_begin(c, n); };
  static constexpr bool kHasTrain =
      kHasState &&
      (kBeginWithCount ||
       requires(T& t, const std::vector<std::string>& c) { t.train_begin(c); }) &&
      requires(T& t, Context& ctx, uint32_t label) {
        t.train_add(ctx, label);
        t.train_fit();
      };
  // Counters extension, when T overrides Node::counters.
  static constexpr bool kHasCounters = overrides_counters<T>();
  static constexpr const char* model_param() {
    if constexpr (requires { T::model_param; }) {
      return T::model_param;
    } else {
      return nullptr;
    }
  }
  static constexpr uint32_t train_flags() {
    if constexpr (requires { T::train_flags; }) {
      return T::train_flags;
    } else {
      return 0;
    }
  }

  static saccade_status_t save(const saccade_node_t* node, const char* path) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] {
      if (!path || !*path) throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "save: empty path");
      return call_status([&] { return i.object->save(std::string(path)); });
    });
  }
  static saccade_status_t load(const saccade_node_t* node, const char* path) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] {
      if (!path || !*path) throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "load: empty path");
      return call_status([&] { return i.object->load(std::string(path)); });
    });
  }
  static saccade_status_t train_begin(const saccade_node_t* node, const char* const* names,
                                      uint32_t class_count, uint32_t sample_count) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] {
      if (class_count < 2 || !names)
        throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                    "train begin: need at least 2 classes, got " + std::to_string(class_count));
      std::vector<std::string> classes;
      for (uint32_t k = 0; k < class_count; ++k) {
        if (!names[k])
          throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                      "train begin: class name " + std::to_string(k) + " is NULL");
        classes.emplace_back(names[k]);
      }
      i.class_count = class_count;
      if constexpr (kBeginWithCount) {
        return call_status([&] { return i.object->train_begin(classes, sample_count); });
      } else {
        (void)sample_count;
        return call_status([&] { return i.object->train_begin(classes); });
      }
    });
  }
  static saccade_status_t train_add(const saccade_node_t* node, const saccade_input_t* inputs,
                                    uint32_t input_count, uint32_t label) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] {
      if (input_count > 0 && !inputs)
        throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "train add: inputs is NULL");
      if (label >= i.class_count)
        throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                    "train add: label " + std::to_string(label) + " is not below the " +
                        std::to_string(i.class_count) + " classes given to begin");
      // Same view as process, without outputs: train_add reads inputs only.
      saccade_process_args_t args{};
      args.struct_size = sizeof args;
      args.inputs = inputs;
      args.input_count = input_count;
      Context ctx(descriptor(), i.host, &args);
      return call_status([&] { return i.object->train_add(ctx, label); });
    });
  }
  static saccade_status_t train_fit(const saccade_node_t* node) noexcept {
    Instance& i = self(node);
    return guarded(i.host, [&] { return call_status([&] { return i.object->train_fit(); }); });
  }

  // Counters: no status to return, so a failure (only bad_alloc) reads as "no counter".
  static uint32_t counter_count(const saccade_node_t* node) noexcept {
    try {
      return static_cast<uint32_t>(self(node).object->counters().size());
    } catch (...) {
      return 0;
    }
  }
  static bool counter_get(const saccade_node_t* node, uint32_t index,
                          saccade_counter_t* out) noexcept {
    if (!out) return false;
    try {
      const std::vector<Counter> all = self(node).object->counters();
      if (index >= all.size()) return false;
      saccade_counter_t c{};
      c.value = all[index].value;
      copy_text(all[index].name, c.name, sizeof c.name);
      copy_text(all[index].doc, c.doc, sizeof c.doc);
      *out = c;
      return true;
    } catch (...) {
      return false;
    }
  }
  // Copies at most size - 1 bytes and terminates (the buffer is zeroed by the caller).
  static void copy_text(const std::string& text, char* buffer, size_t size) {
    std::memcpy(buffer, text.data(), text.size() < size ? text.size() : size - 1);
  }

};

// Type-erased node class: what a library's factory needs to describe and create one node.
struct NodeClass {
  const Descriptor& (*descriptor)();
  const saccade_node_t* (*create)(const saccade_host_t* host, const saccade_value_t* params,
                                  uint32_t param_count);
};

template <class T>
constexpr NodeClass node_class() {
  return NodeClass{&Adapter<T>::descriptor, &Adapter<T>::create};
}

// The node classes of a library, from a list of types (one source file sees them all).
template <class... Nodes>
struct TypeList {
  static_assert(sizeof...(Nodes) > 0, "SACCADE_PLUGIN needs at least one node class");
  static constexpr uint32_t count = sizeof...(Nodes);
  static const NodeClass* classes() {
    static constexpr NodeClass all[] = {node_class<Nodes>()...};
    return all;
  }
};

// The node classes of a library, from getters defined by SACCADE_NODE_CLASS in other files.
template <const NodeClass& (*... Getters)()>
struct GetterList {
  static_assert(sizeof...(Getters) > 0, "SACCADE_PLUGIN_NODES needs at least one node");
  static constexpr uint32_t count = sizeof...(Getters);
  static const NodeClass* classes() {
    static const NodeClass all[] = {Getters()...};
    return all;
  }
};

template <class List>
struct Plugin {
  static constexpr uint32_t node_count = List::count;

  static const std::array<const saccade_node_descriptor_t*, node_count>& descriptors() {
    static const std::array<const saccade_node_descriptor_t*, node_count> all = [] {
      std::array<const saccade_node_descriptor_t*, node_count> a{};
      for (uint32_t k = 0; k < node_count; ++k) a[k] = &List::classes()[k].descriptor().c();
      return a;
    }();
    return all;
  }

  static inline int refcount = 0;  // init/deinit are [main]

  static bool init(const char* /*library_path*/) noexcept {
    try {
      descriptors();  // built once; a description that throws makes init fail
    } catch (...) {
      return false;
    }
    ++refcount;
    return true;
  }
  static void deinit() noexcept {
    if (refcount > 0) --refcount;
  }
  static const void* get_factory(const char* id) noexcept {
    if (refcount > 0 && id && std::strcmp(id, SACCADE_NODE_FACTORY_ID) == 0) return &factory;
    return nullptr;
  }

  static uint32_t count(const saccade_node_factory_t*) noexcept { return node_count; }
  static const saccade_node_descriptor_t* descriptor(const saccade_node_factory_t*,
                                                     uint32_t index) noexcept {
    try {
      return index < node_count ? descriptors()[index] : nullptr;
    } catch (...) {
      return nullptr;
    }
  }
  static const saccade_node_t* create(const saccade_node_factory_t*, const char* id,
                                      const saccade_host_t* host, const saccade_value_t* params,
                                      uint32_t param_count) noexcept {
    try {
      for (uint32_t k = 0; k < node_count; ++k) {
        const NodeClass& c = List::classes()[k];
        if (id && c.descriptor().id() == id) return c.create(host, params, param_count);
      }
      const std::string m = "this library has no node '" + std::string(id ? id : "(null)") + "'";
      report(host, m.c_str());
    } catch (...) {
      report(host, "out of memory");
    }
    return nullptr;
  }

  static inline const saccade_node_factory_t factory = {sizeof(saccade_node_factory_t), &count,
                                                        &descriptor, &create};
};

}  // namespace detail

using detail::NodeClass;
using detail::node_class;

}  // namespace saccade

#define SACCADE_DETAIL_ENTRY(library_name, library_version, ...)                            \
  extern "C" SACCADE_EXPORT const saccade_entry_t saccade_entry = {                          \
      sizeof(saccade_entry_t), SACCADE_ABI_VERSION_INIT, library_name, library_version,      \
      &::saccade::detail::Plugin<__VA_ARGS__>::init,                                         \
      &::saccade::detail::Plugin<__VA_ARGS__>::deinit,                                       \
      &::saccade::detail::Plugin<__VA_ARGS__>::get_factory};

// Defines the library's one exported symbol, `saccade_entry`, with a factory over the listed
// node classes (all visible in this file). Use once per library:
//   SACCADE_PLUGIN("my-lib", "1.0.0", NodeA, NodeB)
#define SACCADE_PLUGIN(library_name, library_version, ...) \
  SACCADE_DETAIL_ENTRY(library_name, library_version, ::saccade::detail::TypeList<__VA_ARGS__>)

// For libraries with one node per source file, where no file sees every class. In each node's
// file, at namespace scope:
//   SACCADE_NODE_CLASS(blur_node, Blur)      // defines const saccade::NodeClass& blur_node()
// and in the one file that exports the library:
//   const saccade::NodeClass& blur_node();   // declarations
//   SACCADE_PLUGIN_NODES("my-lib", "1.0.0", blur_node, sharpen_node)
#define SACCADE_NODE_CLASS(getter, Class)                                  \
  const ::saccade::NodeClass& getter() {                                   \
    static constexpr ::saccade::NodeClass c = ::saccade::node_class<Class>(); \
    return c;                                                              \
  }
#define SACCADE_PLUGIN_NODES(library_name, library_version, ...) \
  SACCADE_DETAIL_ENTRY(library_name, library_version, ::saccade::detail::GetterList<__VA_ARGS__>)
