// Helpers of the node checks: creating instances with default params, calling process while
// telling a plugin's error from a foreign exception, synthesizing input packets of every core
// type, content checksums, and the well-formedness rules of output packets.
#include "internal.hpp"

#include <saccade/host/io.hpp>

#include <cmath>
#include <cstring>

namespace saccade::conformance::detail {

using host::PacketRef;

host::ParamValues default_params(const saccade_node_descriptor_t& d, const Context& ctx) {
  host::ParamValues pv(d);
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const auto* p = d.params[i];
    if (!(p->flags & SACCADE_PARAM_REQUIRED)) continue;
    bool has_min = p->flags & SACCADE_PARAM_HAS_MIN, has_max = p->flags & SACCADE_PARAM_HAS_MAX;
    double x = has_min ? p->min : has_max ? p->max : 1.0;
    char num[40];
    switch (p->type) {
      case SACCADE_PARAM_BOOL: pv.set(p->name, "false"); break;
      case SACCADE_PARAM_INT:
        snprintf(num, sizeof num, "%lld", (long long)std::ceil(x));
        pv.set(p->name, num);
        break;
      case SACCADE_PARAM_FLOAT:
        snprintf(num, sizeof num, "%.17g", x);
        pv.set(p->name, num);
        break;
      case SACCADE_PARAM_STRING: pv.set(p->name, "validator"); break;
      case SACCADE_PARAM_ENUM:
        if (p->enum_count && p->enum_labels[0]) pv.set(p->name, p->enum_labels[0]);
        break;
      case SACCADE_PARAM_FLOAT_LIST: {
        std::vector<double> l(std::max<uint32_t>(p->list_min_count, 1), x);
        saccade_value_t v{};
        v.type = SACCADE_PARAM_FLOAT_LIST;
        v.list = l.data();
        v.count = uint32_t(l.size());
        pv.set_value(p->name, v);
        break;
      }
      default: break;  // a required path cannot be synthesized
    }
  }
  for (const auto& [name, text] : ctx.params) {
    const std::string error = pv.set(name, text);
    if (!error.empty()) throw CheckFailure("--param " + name + "=" + text + ": " + error);
  }
  return pv;
}

std::unique_ptr<host::NodeInstance> make_instance(Context& ctx,
                                                  std::shared_ptr<host::PacketFactory> packets,
                                                  const host::ParamValues* params,
                                                  bool set_breadcrumb) {
  auto info = ctx.node_info();
  if (!info) throw CheckSkip("the host does not load the library (see library.loads)");
  host::ParamValues pv = params ? *params : default_params(*info->descriptor, ctx);
  auto missing = pv.missing_required();
  if (!missing.empty())
    throw CheckSkip("required param '" + missing[0] +
                    "' has no default and the validator cannot make up a value (give it with "
                    "--param " + missing[0] + "=VALUE)");
  host::InstanceOptions options;
  options.name = ctx.node_id;
  if (set_breadcrumb) breadcrumb("create");
  options.log = [](const std::string&, int32_t, const std::string&) {};
  try {
    return std::make_unique<host::NodeInstance>(info, pv.c_values(), std::move(packets), options);
  } catch (const host::NodeError& e) {
    std::string m = e.what();
    if (m.find("the plugin gave no message") != std::string::npos)
      throw CheckFailure("create returned NULL without a message (call host->set_error first): " + m);
    throw CheckSkip(std::string(ctx.params.empty() ? "create with the default params failed: "
                                                   : "create with the default and --param values failed: ") +
                    m + (ctx.params.empty() ? " (--param NAME=VALUE sets the values it needs)" : ""));
  } catch (const std::exception& e) {
    throw CheckFailure(std::string("a C++ exception escaped from create: ") + e.what());
  } catch (...) {
    throw CheckFailure("an exception of unknown type escaped from create");
  }
}

Call call_process(host::NodeInstance& node, const std::vector<std::vector<PacketRef>>& in,
                  int64_t timestamp_ns, const std::string& what) {
  Call c;
  breadcrumb("process on " + what);
  try {
    c.result = node.process(in, timestamp_ns);
    c.status = c.result.status;
  } catch (const host::NodeError& e) {
    c.error = true;
    c.status = e.status();
    c.message = e.what();
  } catch (const std::exception& e) {
    throw CheckFailure("a C++ exception escaped from process (" + what + "): " + e.what() +
                       "; C ABI functions must catch everything and return a status");
  } catch (...) {
    throw CheckFailure("an exception of unknown type escaped from process (" + what + ")");
  }
  if (c.error && node.error_was_set()) c.plugin_message = node.last_error();
  return c;
}

// ---- inputs ----------------------------------------------------------------------------------

namespace {

const int32_t kAllFormats[] = {SACCADE_PIXEL_GRAY8,   SACCADE_PIXEL_GRAY16, SACCADE_PIXEL_GRAY32F,
                               SACCADE_PIXEL_RGB8,    SACCADE_PIXEL_BGR8,   SACCADE_PIXEL_DEPTH16,
                               SACCADE_PIXEL_DEPTH32F};

uint32_t mix(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

bool is_core_type(const char* t) {
  for (const char* c : {SACCADE_TYPE_IMAGE, SACCADE_TYPE_AUDIO, SACCADE_TYPE_POINTS,
                        SACCADE_TYPE_OBJECTS, SACCADE_TYPE_VECTOR, SACCADE_TYPE_TEXT})
    if (t && std::strcmp(t, c) == 0) return true;
  return false;
}

void fill_image(saccade_image_t& im, uint32_t seed) {
  const uint32_t bpp = host::bytes_per_pixel(im.format);
  for (uint32_t y = 0; y < im.height; ++y) {
    uint8_t* row = im.data + size_t(y) * im.stride;
    for (uint32_t x = 0; x < im.width; ++x) {
      uint32_t r = mix(seed ^ (y * 65599u + x));
      uint8_t* px = row + size_t(x) * bpp;
      switch (im.format) {
        case SACCADE_PIXEL_GRAY16: {
          uint16_t v = uint16_t(r & 0x0fff);
          std::memcpy(px, &v, 2);
          break;
        }
        case SACCADE_PIXEL_DEPTH16: {
          uint16_t v = (r % 17 == 0) ? 0 : uint16_t(500 + r % 3500);
          std::memcpy(px, &v, 2);
          break;
        }
        case SACCADE_PIXEL_GRAY32F: {
          float v = float(r & 0xffff) / 65535.0f;
          std::memcpy(px, &v, 4);
          break;
        }
        case SACCADE_PIXEL_DEPTH32F: {
          float v = (r % 17 == 0) ? NAN : 0.5f + float(r % 3500) / 1000.0f;
          std::memcpy(px, &v, 4);
          break;
        }
        default:
          for (uint32_t k = 0; k < bpp; ++k) px[k] = uint8_t(r >> (8 * k));
      }
    }
    // Padding gets a recognizable pattern; nobody may write it either.
    for (uint32_t k = im.width * bpp; k < im.stride; ++k) row[k] = 0xA5;
  }
  im.has_intrinsics = 1;
  im.intrinsics = {double(im.width), double(im.width), im.width / 2.0, im.height / 2.0};
}

}  // namespace

std::vector<const saccade_port_desc_t*> ports_of(const saccade_node_descriptor_t& d,
                                                 int32_t direction) {
  std::vector<const saccade_port_desc_t*> v;
  for (uint32_t i = 0; i < d.port_count; ++i)
    if (d.ports[i] && d.ports[i]->direction == direction) v.push_back(d.ports[i]);
  return v;
}

namespace {
std::vector<std::pair<std::string, std::string>>& given_inputs() {
  static std::vector<std::pair<std::string, std::string>> inputs;
  return inputs;
}
const std::string* given_file(const char* port_name) {
  for (const auto& [port, file] : given_inputs())
    if (port_name && port == port_name) return &file;
  return nullptr;
}
}  // namespace

void set_given_inputs(const std::vector<std::pair<std::string, std::string>>& inputs) {
  given_inputs() = inputs;
}
bool input_given(const char* port_name) { return given_file(port_name) != nullptr; }

std::string unsupported_inputs(const saccade_node_descriptor_t& d) {
  for (const auto* p : ports_of(d, SACCADE_PORT_INPUT))
    if (!input_given(p->name) && !is_core_type(p->type))
      return std::string("input '") + p->name + "' has type " + (p->type ? p->type : "(null)") +
             ", which the validator cannot synthesize";
  return "";
}

int32_t format_for(const saccade_port_desc_t& port, size_t round) {
  if (port.format_count && port.formats) return port.formats[round % port.format_count];
  return kAllFormats[round % 7];
}

PacketRef make_packet(host::PacketFactory& f, const saccade_port_desc_t& port, size_t index,
                      const Shape& s, int frame) {
  const uint64_t pool = 0xC0F0000000000000ull + index;
  const uint32_t seed = uint32_t(frame) * 7919u + uint32_t(index) * 104729u;
  const std::string type = port.type;
  PacketRef p;
  if (type == SACCADE_TYPE_IMAGE) {
    p = f.image(pool, s.width, s.height, format_for(port, s.round), s.row_alignment);
    fill_image(*p.image(), seed);
  } else if (type == SACCADE_TYPE_AUDIO) {
    p = f.audio(pool + 0x100, 16000, s.audio_channels, s.audio_frames);
    auto* a = p.audio();
    for (uint32_t i = 0; i < a->frames * a->channels; ++i)
      a->data[i] = 0.5f * std::sin(float(frame * s.audio_frames + i / a->channels) * 0.1728f) +
                   0.01f * (float(mix(seed + i) & 0xff) / 255.0f - 0.5f);
  } else if (type == SACCADE_TYPE_POINTS) {
    p = f.points(pool + 0x200, 32, 1, SACCADE_POINT_INTENSITY);
    auto* pts = p.points();
    for (uint32_t i = 0; i < pts->count; ++i) {
      uint8_t* pt = pts->data + size_t(i) * pts->point_stride;
      float xyz[3] = {float(int(mix(seed + i) % 400) - 200) / 100.0f,
                      float(int(mix(seed + i + 7) % 400) - 200) / 100.0f,
                      0.5f + float(mix(seed + i + 13) % 350) / 100.0f};
      std::memcpy(pt, xyz, sizeof xyz);
      float intensity = float(mix(seed ^ i) & 0xff);
      std::memcpy(pt + pts->offset_intensity, &intensity, 4);
    }
  } else if (type == SACCADE_TYPE_OBJECTS) {
    p = f.objects(pool + 0x300, 4);
    auto* o = p.objects();
    o->count = 3;
    for (uint32_t i = 0; i < o->count; ++i) {
      auto* ob = reinterpret_cast<saccade_object_t*>(reinterpret_cast<uint8_t*>(o->items) +
                                                     size_t(i) * o->item_size);
      *ob = saccade_object_t{};
      ob->id = int64_t(i);
      std::snprintf(ob->label, sizeof ob->label, "%s", i == 0 ? "person" : "chair");
      ob->score = 0.5f + 0.1f * float(i);
      ob->flags = SACCADE_OBJECT_HAS_BOX | SACCADE_OBJECT_HAS_POSITION;
      float bx[4] = {float(4 + 10 * i + frame % 3), float(6 + 5 * i), 12.0f, 16.0f};
      std::memcpy(ob->box, bx, sizeof bx);
      float pos[3] = {0.2f * float(i), 0.1f, 1.5f + 0.5f * float(i)};
      std::memcpy(ob->position, pos, sizeof pos);
      ob->attribute_count = 1;
      std::snprintf(ob->attributes[0].name, SACCADE_NAME_SIZE, "attention");
      ob->attributes[0].value = 0.25f * float(i + 1);
    }
  } else if (type == SACCADE_TYPE_VECTOR) {
    p = f.vector(pool + 0x400, 8, false);
    auto* v = p.vector();
    for (uint32_t i = 0; i < v->count; ++i)
      v->data[i] = float(int(mix(seed + i) % 2000) - 1000) / 1000.0f;
  } else if (type == SACCADE_TYPE_TEXT) {
    p = f.text(pool + 0x500, frame % 2 ? std::string("this is the kitchen")
                                       : std::string("look at me"));
  } else {
    return {};
  }
  p->timestamp_ns = int64_t(frame) * 33333333 + 1000;
  std::snprintf(p->frame_id, sizeof p->frame_id, "validator_%zu", index);
  return p;
}

std::vector<std::vector<PacketRef>> make_inputs(host::PacketFactory& f,
                                                const saccade_node_descriptor_t& d,
                                                const Shape& shape, int frame) {
  std::vector<std::vector<PacketRef>> in;
  auto ports = ports_of(d, SACCADE_PORT_INPUT);
  for (size_t i = 0; i < ports.size(); ++i) {
    in.emplace_back();
    PacketRef p;
    if (const std::string* file = given_file(ports[i]->name)) {
      // A fresh read per call: the node may have retained the previous one.
      try {
        p = host::read_packet(f, 0xC0F0000000000000ull + 0x600 + i, *ports[i], *file);
      } catch (const std::exception& e) {
        throw CheckFailure(std::string("--input ") + ports[i]->name + "=" + *file + ": " +
                           e.what());
      }
      p->timestamp_ns = int64_t(frame) * 33333333 + 1000;
    } else {
      p = make_packet(f, *ports[i], i, shape, frame);
    }
    if (p) in.back().push_back(std::move(p));
  }
  return in;
}

std::string describe(const saccade_packet_t* p) {
  if (!p) return "no packet";
  PacketRef ref = PacketRef::share(p);
  char b[128];
  if (auto* im = ref.image())
    snprintf(b, sizeof b, "%ux%u %s image (stride %u)", im->width, im->height,
             host::pixel_format_name(im->format), im->stride);
  else if (auto* a = ref.audio())
    snprintf(b, sizeof b, "%u-frame %u-channel audio", a->frames, a->channels);
  else if (auto* pts = ref.points())
    snprintf(b, sizeof b, "%u-point cloud", pts->count);
  else if (auto* o = ref.objects())
    snprintf(b, sizeof b, "list of %u objects", o->count);
  else if (auto* v = ref.vector())
    snprintf(b, sizeof b, "%u-element vector", v->count);
  else if (auto* t = ref.text())
    snprintf(b, sizeof b, "%u-byte text", t->length);
  else
    snprintf(b, sizeof b, "%s packet", p->type ? p->type : "untyped");
  return b;
}

// ---- content ---------------------------------------------------------------------------------

namespace {
// resize + memcpy rather than insert: GCC 12 warns (-Wstringop-overflow) on the insert path.
void put_bytes(std::vector<uint8_t>& out, const void* data, size_t n) {
  if (!data || !n) return;
  const size_t at = out.size();
  out.resize(at + n);
  std::memcpy(out.data() + at, data, n);
}
template <class T>
void put(std::vector<uint8_t>& out, const T& v) {
  put_bytes(out, &v, sizeof v);
}
void put_str(std::vector<uint8_t>& out, const char* s, size_t max) {
  size_t n = strnlen(s, max);
  put(out, uint32_t(n));
  put_bytes(out, s, n);
}
}  // namespace

std::vector<uint8_t> content_bytes(const saccade_packet_t* p, bool with_padding) {
  std::vector<uint8_t> out;
  if (!p) return out;
  if (p->type) put_str(out, p->type, 256);
  put(out, p->timestamp_ns);
  put_str(out, p->frame_id, SACCADE_FRAME_ID_SIZE);
  if (!p->payload) return out;
  PacketRef ref = PacketRef::share(p);
  if (auto* im = ref.image()) {
    put(out, im->width);
    put(out, im->height);
    put(out, im->format);
    put(out, im->has_intrinsics);
    if (im->has_intrinsics) put(out, im->intrinsics);
    if (with_padding) {
      put(out, im->stride);
      put_bytes(out, im->data, size_t(im->stride) * im->height);
    } else if (im->data) {
      const size_t row = size_t(im->width) * host::bytes_per_pixel(im->format);
      for (uint32_t y = 0; y < im->height; ++y)
        put_bytes(out, im->data + size_t(y) * im->stride, row);
    }
  } else if (auto* a = ref.audio()) {
    put(out, a->sample_rate);
    put(out, a->channels);
    put(out, a->frames);
    put_bytes(out, a->data, size_t(a->frames) * a->channels * sizeof(float));
  } else if (auto* pts = ref.points()) {
    put(out, pts->count);
    put(out, pts->width);
    put(out, pts->height);
    put(out, pts->fields);
    put(out, pts->point_stride);
    put_bytes(out, pts->data, size_t(pts->count) * pts->point_stride);
  } else if (auto* o = ref.objects()) {
    put(out, o->count);
    if (with_padding) {
      put(out, o->capacity);
      put(out, o->item_size);
      put_bytes(out, o->items, size_t(o->capacity) * o->item_size);
    } else {
      for (uint32_t i = 0; i < o->count && o->items; ++i) {
        const auto* ob = reinterpret_cast<const saccade_object_t*>(
            reinterpret_cast<const uint8_t*>(o->items) + size_t(i) * o->item_size);
        put(out, ob->id);
        put_str(out, ob->label, SACCADE_NAME_SIZE);
        put(out, ob->score);
        put(out, ob->flags);
        put(out, ob->box);
        put(out, ob->position);
        put(out, ob->attribute_count);
        for (uint32_t k = 0; k < ob->attribute_count && k < SACCADE_OBJECT_MAX_ATTRIBUTES; ++k) {
          put_str(out, ob->attributes[k].name, SACCADE_NAME_SIZE);
          put(out, ob->attributes[k].value);
        }
      }
    }
  } else if (auto* v = ref.vector()) {
    put(out, v->count);
    put_bytes(out, v->data, size_t(v->count) * sizeof(float));
    if (v->names) put_bytes(out, v->names, size_t(v->count) * SACCADE_NAME_SIZE);
  } else if (auto* t = ref.text()) {
    put(out, t->length);
    put_bytes(out, t->data, with_padding ? size_t(t->capacity) + 1 : t->length);
  } else if (auto* b = ref.blob()) {
    put(out, b->size);
    put_bytes(out, b->data, b->size);
  }
  return out;
}

// ---- outputs ---------------------------------------------------------------------------------

namespace {

bool valid_utf8(const char* s, size_t n) {
  const auto* u = reinterpret_cast<const unsigned char*>(s);
  for (size_t i = 0; i < n;) {
    unsigned c = u[i];
    size_t len = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
    if (!len || i + len > n) return false;
    for (size_t k = 1; k < len; ++k)
      if ((u[i + k] & 0xC0) != 0x80) return false;
    i += len;
  }
  return true;
}

std::string float_problem(const float* data, size_t n, bool nan_allowed) {
  for (size_t i = 0; i < n; ++i) {
    if (std::isinf(data[i])) return "Inf at element " + std::to_string(i);
    if (std::isnan(data[i]) && !nan_allowed) return "NaN at element " + std::to_string(i);
  }
  return "";
}

}  // namespace

std::string check_output(const saccade_port_desc_t& port, const saccade_packet_t* p) {
  const std::string where = std::string("output '") + port.name + "': ";
  if (!p->type || std::strcmp(p->type, port.type) != 0)
    return where + "packet type " + (p->type ? p->type : "(null)") + ", the port declares " +
           port.type;
  if (strnlen(p->frame_id, SACCADE_FRAME_ID_SIZE) == SACCADE_FRAME_ID_SIZE)
    return where + "frame_id is not NUL-terminated";
  if (!p->payload) return where + "NULL payload";
  PacketRef ref = PacketRef::share(p);
  if (auto* im = ref.image()) {
    const uint32_t bpp = host::bytes_per_pixel(im->format);
    if (!bpp) return where + "unknown pixel format " + std::to_string(im->format);
    if (port.format_count && port.formats) {
      bool declared = false;
      std::string list;
      for (uint32_t k = 0; k < port.format_count; ++k) {
        declared |= port.formats[k] == im->format;
        list += std::string(k ? ", " : "") + host::pixel_format_name(port.formats[k]);
      }
      if (!declared)
        return where + "pixel format " + host::pixel_format_name(im->format) +
               " is not among the declared formats (" + list + ")";
    }
    if (im->width == 0 || im->height == 0 || im->width > 65536 || im->height > 65536)
      return where + "implausible size " + std::to_string(im->width) + "x" +
             std::to_string(im->height);
    if (im->stride < im->width * bpp)
      return where + "stride " + std::to_string(im->stride) + " < width * bytes per pixel";
    if (!im->data) return where + "NULL image data";
    if (im->has_intrinsics && !(std::isfinite(im->intrinsics.fx) && std::isfinite(im->intrinsics.fy) &&
                                std::isfinite(im->intrinsics.cx) && std::isfinite(im->intrinsics.cy)))
      return where + "intrinsics are not finite";
    if (im->format == SACCADE_PIXEL_GRAY32F || im->format == SACCADE_PIXEL_DEPTH32F) {
      for (uint32_t y = 0; y < im->height; ++y) {
        auto m = float_problem(reinterpret_cast<const float*>(im->data + size_t(y) * im->stride),
                               im->width, im->format == SACCADE_PIXEL_DEPTH32F);
        if (!m.empty())
          return where + host::pixel_format_name(im->format) + " image has " + m + " of row " +
                 std::to_string(y) + " (only DEPTH32F may hold NaN, meaning no reading)";
      }
    }
  } else if (auto* a = ref.audio()) {
    if (a->sample_rate == 0 || a->channels == 0)
      return where + "audio with sample_rate " + std::to_string(a->sample_rate) + " and " +
             std::to_string(a->channels) + " channels";
    if (a->frames && !a->data) return where + "NULL audio data";
    auto m = float_problem(a->data, size_t(a->frames) * a->channels, false);
    if (!m.empty()) return where + "audio sample " + m;
  } else if (auto* pts = ref.points()) {
    if (pts->count != pts->width * pts->height)
      return where + "point count " + std::to_string(pts->count) + " != width * height";
    if (pts->point_stride < 12) return where + "point_stride < 12 bytes";
    if (pts->count && !pts->data) return where + "NULL point data";
    for (uint32_t i = 0; i < pts->count; ++i) {
      float xyz[3];
      std::memcpy(xyz, pts->data + size_t(i) * pts->point_stride, sizeof xyz);
      for (float c : xyz)
        if (std::isinf(c)) return where + "point " + std::to_string(i) + " has an infinite coordinate";
    }
  } else if (auto* o = ref.objects()) {
    if (o->count > o->capacity)
      return where + "object count " + std::to_string(o->count) + " > capacity " +
             std::to_string(o->capacity);
    if (o->item_size < sizeof(saccade_object_t)) return where + "item_size smaller than an object";
    if (o->count && !o->items) return where + "NULL object items";
    for (uint32_t i = 0; i < o->count; ++i) {
      const auto* ob = reinterpret_cast<const saccade_object_t*>(
          reinterpret_cast<const uint8_t*>(o->items) + size_t(i) * o->item_size);
      const std::string which = where + "object " + std::to_string(i) + ": ";
      if (strnlen(ob->label, SACCADE_NAME_SIZE) == SACCADE_NAME_SIZE)
        return which + "label is not NUL-terminated";
      if (!std::isfinite(ob->score)) return which + "score is not finite";
      if (ob->attribute_count > SACCADE_OBJECT_MAX_ATTRIBUTES)
        return which + "attribute_count " + std::to_string(ob->attribute_count) + " > " +
               std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES);
      for (uint32_t k = 0; k < ob->attribute_count; ++k) {
        if (strnlen(ob->attributes[k].name, SACCADE_NAME_SIZE) == SACCADE_NAME_SIZE)
          return which + "attribute name is not NUL-terminated";
        if (!std::isfinite(ob->attributes[k].value))
          return which + "attribute '" + ob->attributes[k].name + "' is not finite";
      }
      if (ob->flags & SACCADE_OBJECT_HAS_BOX) {
        auto m = float_problem(ob->box, 4, false);
        if (!m.empty() || ob->box[2] < 0 || ob->box[3] < 0)
          return which + "box is not finite or has a negative size";
      }
      if ((ob->flags & SACCADE_OBJECT_HAS_POSITION) && !float_problem(ob->position, 3, false).empty())
        return which + "position is not finite";
    }
  } else if (auto* v = ref.vector()) {
    if (v->count && !v->data) return where + "NULL vector data";
    auto m = float_problem(v->data, v->count, false);
    if (!m.empty()) return where + "vector has " + m;
    if (v->names)
      for (uint32_t i = 0; i < v->count; ++i)
        if (strnlen(v->names + size_t(i) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE) == SACCADE_NAME_SIZE)
          return where + "vector name " + std::to_string(i) + " is not NUL-terminated";
  } else if (auto* t = ref.text()) {
    if (!t->data) return where + "NULL text data";
    if (t->length > t->capacity)
      return where + "text length " + std::to_string(t->length) + " does not fit capacity " +
             std::to_string(t->capacity);
    if (t->data[t->length] != '\0') return where + "text is not NUL-terminated at data[length]";
    if (!valid_utf8(t->data, t->length)) return where + "text is not valid UTF-8";
  }
  return "";
}

}  // namespace saccade::conformance::detail
