// Host runtime: pooled, reference-counted packets and the host services table of each node
// instance. A packet's buffer returns to its pool when its last reference goes, so a graph in
// steady state performs no heap allocation for its packets.
#include <saccade/host/library.hpp>
#include <saccade/host/runtime.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <new>
#include <unordered_map>

namespace saccade::host {

namespace {

constexpr std::align_val_t kBufferAlignment{64};
// Sanity bound on any packet dimension: catches garbage sizes before they become huge allocations.
constexpr uint64_t kMaxPacketBytes = uint64_t(1) << 32;

// Storage of one packet: header, every payload struct (only the one matching the type is used)
// and the data buffer, reused across the packet's lives.
struct PacketBlock {
  saccade_packet_t packet{};
  saccade_image_t image{};
  saccade_audio_t audio{};
  saccade_points_t points{};
  saccade_objects_t objects{};
  saccade_vector_t vector{};
  saccade_text_t text{};
  saccade_blob_t blob{};
  std::string type;  // backs packet.type for blob types
  std::atomic<int32_t> refs{0};
  uint8_t* data = nullptr;
  size_t capacity = 0;
  struct Pool* pool = nullptr;
  PacketFactory::Impl* owner = nullptr;

  ~PacketBlock() {
    if (data) ::operator delete(data, kBufferAlignment);
  }
};

struct Pool {
  std::vector<PacketBlock*> free_blocks;
  PoolStats stats;
};

}  // namespace

struct PacketFactory::Impl {
  mutable std::mutex mutex;
  std::unordered_map<uint64_t, Pool> pools;
  std::vector<std::unique_ptr<PacketBlock>> blocks;

  // Returns a block with at least `bytes` of storage and one reference.
  PacketBlock* acquire(uint64_t pool_id, size_t bytes) {
    std::lock_guard lock(mutex);
    Pool& pool = pools[pool_id];
    PacketBlock* block = nullptr;
    // Prefer the most recently freed block that is large enough: warm in cache.
    for (auto it = pool.free_blocks.rbegin(); it != pool.free_blocks.rend(); ++it) {
      if ((*it)->capacity >= bytes) {
        block = *it;
        pool.free_blocks.erase(std::next(it).base());
        break;
      }
    }
    if (!block && !pool.free_blocks.empty()) {
      block = pool.free_blocks.back();  // too small: grow it rather than keep a useless block
      pool.free_blocks.pop_back();
    }
    if (!block) {
      blocks.push_back(std::make_unique<PacketBlock>());
      block = blocks.back().get();
      block->pool = &pool;
      block->owner = this;
    }
    if (block->capacity < bytes) {
      if (block->data) ::operator delete(block->data, kBufferAlignment);
      block->data = static_cast<uint8_t*>(::operator new(bytes, kBufferAlignment));
      block->capacity = bytes;
      ++pool.stats.heap_allocations;
    }
    ++pool.stats.allocations;
    ++pool.stats.live;
    block->refs.store(1);
    block->packet = saccade_packet_t{};
    block->packet.struct_size = sizeof(saccade_packet_t);
    block->packet.host_data = block;
    return block;
  }

  void recycle(PacketBlock* block) {
    std::lock_guard lock(mutex);
    --block->pool->stats.live;
    block->pool->free_blocks.push_back(block);
  }
};

namespace {

PacketBlock* block_of(const saccade_packet_t* p) {
  return p ? static_cast<PacketBlock*>(p->host_data) : nullptr;
}

void retain_packet(const saccade_packet_t* p) {
  if (auto* b = block_of(p)) b->refs.fetch_add(1, std::memory_order_relaxed);
}

void release_packet(const saccade_packet_t* p) {
  auto* b = block_of(p);
  if (!b) return;
  if (b->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) b->owner->recycle(b);
}

template <class T>
T* payload_if(saccade_packet_t* p, const char* type) {
  if (!p || !p->type || std::strcmp(p->type, type) != 0) return nullptr;
  return static_cast<T*>(p->payload);
}

}  // namespace

// ----------------------------------------------------------------------------------------------
// PacketRef

PacketRef PacketRef::share(const saccade_packet_t* p) {
  retain_packet(p);
  return PacketRef(const_cast<saccade_packet_t*>(p));
}
PacketRef::PacketRef(const PacketRef& o) : p_(o.p_) { retain_packet(p_); }
PacketRef::~PacketRef() { release_packet(p_); }

saccade_image_t* PacketRef::image() const { return payload_if<saccade_image_t>(p_, SACCADE_TYPE_IMAGE); }
saccade_audio_t* PacketRef::audio() const { return payload_if<saccade_audio_t>(p_, SACCADE_TYPE_AUDIO); }
saccade_points_t* PacketRef::points() const { return payload_if<saccade_points_t>(p_, SACCADE_TYPE_POINTS); }
saccade_objects_t* PacketRef::objects() const { return payload_if<saccade_objects_t>(p_, SACCADE_TYPE_OBJECTS); }
saccade_vector_t* PacketRef::vector() const { return payload_if<saccade_vector_t>(p_, SACCADE_TYPE_VECTOR); }
saccade_text_t* PacketRef::text() const { return payload_if<saccade_text_t>(p_, SACCADE_TYPE_TEXT); }
saccade_blob_t* PacketRef::blob() const {
  auto* b = block_of(p_);
  return b && p_->payload == &b->blob ? &b->blob : nullptr;
}

// ----------------------------------------------------------------------------------------------
// Names

const char* status_name(saccade_status_t status) {
  switch (status) {
    case SACCADE_OK: return "SACCADE_OK";
    case SACCADE_NO_OUTPUT: return "SACCADE_NO_OUTPUT";
    case SACCADE_END_OF_STREAM: return "SACCADE_END_OF_STREAM";
    case SACCADE_TRY_AGAIN: return "SACCADE_TRY_AGAIN";
    case SACCADE_ERROR_INVALID_ARGUMENT: return "SACCADE_ERROR_INVALID_ARGUMENT";
    case SACCADE_ERROR_BAD_INPUT: return "SACCADE_ERROR_BAD_INPUT";
    case SACCADE_ERROR_UNSUPPORTED: return "SACCADE_ERROR_UNSUPPORTED";
    case SACCADE_ERROR_IO: return "SACCADE_ERROR_IO";
    case SACCADE_ERROR_DEVICE: return "SACCADE_ERROR_DEVICE";
    case SACCADE_ERROR_INTERNAL: return "SACCADE_ERROR_INTERNAL";
    case SACCADE_ERROR_OUT_OF_MEMORY: return "SACCADE_ERROR_OUT_OF_MEMORY";
    default: return status < 0 ? "unknown error status" : "unknown informational status";
  }
}

namespace {
struct FormatInfo {
  int32_t format;
  const char* name;
  uint32_t bytes;
};
constexpr FormatInfo kFormats[] = {
    {SACCADE_PIXEL_GRAY8, "GRAY8", 1},     {SACCADE_PIXEL_GRAY16, "GRAY16", 2},
    {SACCADE_PIXEL_GRAY32F, "GRAY32F", 4}, {SACCADE_PIXEL_RGB8, "RGB8", 3},
    {SACCADE_PIXEL_BGR8, "BGR8", 3},       {SACCADE_PIXEL_DEPTH16, "DEPTH16", 2},
    {SACCADE_PIXEL_DEPTH32F, "DEPTH32F", 4},
};
}  // namespace

uint32_t bytes_per_pixel(int32_t format) {
  for (const auto& f : kFormats)
    if (f.format == format) return f.bytes;
  return 0;
}

const char* pixel_format_name(int32_t format) {
  for (const auto& f : kFormats)
    if (f.format == format) return f.name;
  return "UNKNOWN";
}

int32_t parse_pixel_format(const std::string& name) {
  std::string upper(name);
  std::transform(upper.begin(), upper.end(), upper.begin(), [](unsigned char c) { return std::toupper(c); });
  for (const auto& f : kFormats)
    if (upper == f.name) return f.format;
  return SACCADE_PIXEL_UNKNOWN;
}

// ----------------------------------------------------------------------------------------------
// PacketFactory

PacketFactory::PacketFactory() : impl_(std::make_unique<Impl>()) {}
PacketFactory::~PacketFactory() = default;

namespace {
void check_bytes(uint64_t bytes, const char* what) {
  if (bytes > kMaxPacketBytes)
    throw std::invalid_argument(std::string(what) + " of " + std::to_string(bytes) +
                                " bytes exceeds the 4 GiB packet limit");
}
}  // namespace

PacketRef PacketFactory::image(uint64_t pool, uint32_t width, uint32_t height, int32_t format,
                               uint32_t row_alignment) {
  const uint32_t bpp = bytes_per_pixel(format);
  if (bpp == 0) throw std::invalid_argument("unknown pixel format " + std::to_string(format));
  if (width == 0 || height == 0)
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " is empty");
  if (row_alignment == 0) row_alignment = 1;
  const uint64_t row = uint64_t(width) * bpp;
  const uint64_t stride = (row + row_alignment - 1) / row_alignment * row_alignment;
  check_bytes(stride * height, "image");
  PacketBlock* b = impl_->acquire(pool, size_t(stride * height));
  b->image = saccade_image_t{};
  b->image.struct_size = sizeof(saccade_image_t);
  b->image.width = width;
  b->image.height = height;
  b->image.stride = uint32_t(stride);
  b->image.format = format;
  b->image.data = b->data;
  b->packet.type = SACCADE_TYPE_IMAGE;
  b->packet.payload = &b->image;
  return PacketRef::adopt(&b->packet);
}

PacketRef PacketFactory::audio(uint64_t pool, uint32_t sample_rate, uint32_t channels,
                               uint32_t frames) {
  if (sample_rate == 0 || channels == 0)
    throw std::invalid_argument("audio needs a sample rate and at least one channel");
  const uint64_t bytes = uint64_t(frames) * channels * sizeof(float);
  check_bytes(bytes, "audio");
  PacketBlock* b = impl_->acquire(pool, std::max<size_t>(size_t(bytes), 1));
  b->audio = saccade_audio_t{sizeof(saccade_audio_t), sample_rate, channels, frames,
                             reinterpret_cast<float*>(b->data)};
  b->packet.type = SACCADE_TYPE_AUDIO;
  b->packet.payload = &b->audio;
  return PacketRef::adopt(&b->packet);
}

PacketRef PacketFactory::points(uint64_t pool, uint32_t width, uint32_t height, uint32_t fields) {
  constexpr uint32_t known = SACCADE_POINT_INTENSITY | SACCADE_POINT_RGB | SACCADE_POINT_RING;
  if (fields & ~known) throw std::invalid_argument("unknown point field bits " + std::to_string(fields & ~known));
  if (height == 0) height = 1;
  saccade_points_t pts{};
  pts.struct_size = sizeof(saccade_points_t);
  pts.width = width;
  pts.height = height;
  pts.count = width * height;
  pts.fields = fields;
  uint32_t offset = 12;  // x, y, z
  if (fields & SACCADE_POINT_INTENSITY) { pts.offset_intensity = offset; offset += 4; }
  if (fields & SACCADE_POINT_RGB) { pts.offset_rgb = offset; offset += 4; }
  if (fields & SACCADE_POINT_RING) { pts.offset_ring = offset; offset += 2; }
  pts.point_stride = (offset + 3) / 4 * 4;
  const uint64_t bytes = uint64_t(width) * height * pts.point_stride;
  check_bytes(bytes, "point cloud");
  PacketBlock* b = impl_->acquire(pool, std::max<size_t>(size_t(bytes), 1));
  pts.data = b->data;
  b->points = pts;
  b->packet.type = SACCADE_TYPE_POINTS;
  b->packet.payload = &b->points;
  return PacketRef::adopt(&b->packet);
}

PacketRef PacketFactory::objects(uint64_t pool, uint32_t capacity) {
  const uint64_t bytes = uint64_t(capacity) * sizeof(saccade_object_t);
  check_bytes(bytes, "object list");
  PacketBlock* b = impl_->acquire(pool, std::max<size_t>(size_t(bytes), 1));
  std::memset(b->data, 0, size_t(bytes));
  b->objects = saccade_objects_t{sizeof(saccade_objects_t), 0, capacity, sizeof(saccade_object_t),
                                 reinterpret_cast<saccade_object_t*>(b->data)};
  b->packet.type = SACCADE_TYPE_OBJECTS;
  b->packet.payload = &b->objects;
  return PacketRef::adopt(&b->packet);
}

PacketRef PacketFactory::vector(uint64_t pool, uint32_t count, bool with_names) {
  const uint64_t data_bytes = uint64_t(count) * sizeof(float);
  const uint64_t name_bytes = with_names ? uint64_t(count) * SACCADE_NAME_SIZE : 0;
  check_bytes(data_bytes + name_bytes, "vector");
  PacketBlock* b = impl_->acquire(pool, std::max<size_t>(size_t(data_bytes + name_bytes), 1));
  char* names = with_names ? reinterpret_cast<char*>(b->data + data_bytes) : nullptr;
  if (names) std::memset(names, 0, size_t(name_bytes));
  b->vector = saccade_vector_t{sizeof(saccade_vector_t), count, reinterpret_cast<float*>(b->data), names};
  b->packet.type = SACCADE_TYPE_VECTOR;
  b->packet.payload = &b->vector;
  return PacketRef::adopt(&b->packet);
}

PacketRef PacketFactory::text(uint64_t pool, uint32_t capacity) {
  check_bytes(uint64_t(capacity) + 1, "text");
  PacketBlock* b = impl_->acquire(pool, size_t(capacity) + 1);
  b->data[0] = 0;
  b->text = saccade_text_t{sizeof(saccade_text_t), 0, capacity, reinterpret_cast<char*>(b->data)};
  b->packet.type = SACCADE_TYPE_TEXT;
  b->packet.payload = &b->text;
  return PacketRef::adopt(&b->packet);
}

PacketRef PacketFactory::text(uint64_t pool, const std::string& value) {
  PacketRef p = text(pool, uint32_t(value.size()));
  std::memcpy(p.text()->data, value.c_str(), value.size() + 1);
  p.text()->length = uint32_t(value.size());
  return p;
}

PacketRef PacketFactory::blob(uint64_t pool, const std::string& type, uint32_t size) {
  if (type.empty()) throw std::invalid_argument("a blob needs a type id");
  PacketBlock* b = impl_->acquire(pool, std::max<size_t>(size, 1));
  if (b->type != type) b->type = type;  // no reallocation when a pool keeps its type
  b->blob = saccade_blob_t{sizeof(saccade_blob_t), size, b->data};
  b->packet.type = b->type.c_str();
  b->packet.payload = &b->blob;
  return PacketRef::adopt(&b->packet);
}

PoolStats PacketFactory::stats(uint64_t pool) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->pools.find(pool);
  return it == impl_->pools.end() ? PoolStats{} : it->second.stats;
}

PoolStats PacketFactory::total_stats() const {
  std::lock_guard lock(impl_->mutex);
  PoolStats total;
  for (const auto& [id, pool] : impl_->pools) {
    total.allocations += pool.stats.allocations;
    total.heap_allocations += pool.stats.heap_allocations;
    total.live += pool.stats.live;
  }
  return total;
}

// ----------------------------------------------------------------------------------------------
// NodeInstance

namespace {
std::atomic<uint64_t> next_instance_id{1};
}

struct NodeInstance::HostState {
  saccade_host_t host{};  // host.host_data points back here
  std::shared_ptr<const NodeInfo> info;
  std::shared_ptr<PacketFactory> packets;
  InstanceOptions options;
  uint64_t pool_base = 0;
  std::vector<const saccade_port_desc_t*> inputs, outputs;

  std::mutex error_mutex;
  std::string last_error;
  bool error_set = false;

  // The call in progress: what alloc_* pre-fills.
  int64_t trigger_timestamp = 0;
  const char* trigger_frame_id = "";

  // Reused on every process call so that calling it allocates nothing in steady state.
  std::vector<saccade_input_t> c_inputs;
  std::vector<std::vector<const saccade_packet_t*>> c_input_packets;
  std::vector<saccade_packet_t*> c_outputs;

  static HostState& of(const saccade_host_t* h) { return *static_cast<HostState*>(h->host_data); }

  void fail(const std::string& message) {
    std::lock_guard lock(error_mutex);
    last_error = message;
    error_set = true;
  }

  // Checks an alloc_* request against the output port; returns the port or nullptr (error set).
  const saccade_port_desc_t* output_port(uint32_t port, const char* type) {
    if (port >= outputs.size()) {
      fail("alloc on output port index " + std::to_string(port) + ", but the node has " +
           std::to_string(outputs.size()) + " outputs");
      return nullptr;
    }
    const saccade_port_desc_t* p = outputs[port];
    if (type && std::strcmp(p->type, type) != 0) {
      fail(std::string("output '") + p->name + "' has type " + p->type + ", not " + type);
      return nullptr;
    }
    return p;
  }

  saccade_packet_t* stamp(PacketRef packet) {
    packet->timestamp_ns = trigger_timestamp;
    std::snprintf(packet->frame_id, sizeof packet->frame_id, "%s", trigger_frame_id);
    return packet.release();
  }

  template <class Make>
  saccade_packet_t* alloc(uint32_t port, const char* type, Make&& make) {
    if (!output_port(port, type)) return nullptr;
    try {
      return stamp(make(pool_base + port));
    } catch (const std::bad_alloc&) {
      fail("out of memory allocating an output packet");
    } catch (const std::exception& e) {
      fail(std::string("output '") + outputs[port]->name + "': " + e.what());
    }
    return nullptr;
  }

  // --- the C table ---
  static void log(const saccade_host_t* h, int32_t level, const char* message) {
    auto& s = of(h);
    const std::string text = message ? message : "";
    if (s.options.log) {
      s.options.log(s.options.name, level, text);
      return;
    }
    static const char* names[] = {"debug", "info", "warning", "error"};
    const char* lvl = level >= 0 && level <= 3 ? names[level] : "log";
    std::fprintf(stderr, "[%s] %s: %s\n", s.options.name.c_str(), lvl, text.c_str());
  }
  static void set_error(const saccade_host_t* h, const char* message) {
    of(h).fail(message && *message ? message : "(empty error message)");
  }
  static saccade_packet_t* alloc_image(const saccade_host_t* h, uint32_t port, uint32_t w,
                                       uint32_t ht, int32_t format) {
    auto& s = of(h);
    const saccade_port_desc_t* p = s.output_port(port, SACCADE_TYPE_IMAGE);
    if (!p) return nullptr;
    if (p->format_count > 0 &&
        std::find(p->formats, p->formats + p->format_count, format) == p->formats + p->format_count) {
      s.fail(std::string("output '") + p->name + "': pixel format " + pixel_format_name(format) +
             " is not among the formats the port declares");
      return nullptr;
    }
    return s.alloc(port, SACCADE_TYPE_IMAGE, [&](uint64_t pool) {
      return s.packets->image(pool, w, ht, format, s.options.row_alignment);
    });
  }
  static saccade_packet_t* alloc_audio(const saccade_host_t* h, uint32_t port, uint32_t rate,
                                       uint32_t channels, uint32_t frames) {
    auto& s = of(h);
    return s.alloc(port, SACCADE_TYPE_AUDIO,
                   [&](uint64_t pool) { return s.packets->audio(pool, rate, channels, frames); });
  }
  static saccade_packet_t* alloc_points(const saccade_host_t* h, uint32_t port, uint32_t w,
                                        uint32_t ht, uint32_t fields) {
    auto& s = of(h);
    return s.alloc(port, SACCADE_TYPE_POINTS,
                   [&](uint64_t pool) { return s.packets->points(pool, w, ht, fields); });
  }
  static saccade_packet_t* alloc_objects(const saccade_host_t* h, uint32_t port, uint32_t capacity) {
    auto& s = of(h);
    return s.alloc(port, SACCADE_TYPE_OBJECTS,
                   [&](uint64_t pool) { return s.packets->objects(pool, capacity); });
  }
  static saccade_packet_t* alloc_vector(const saccade_host_t* h, uint32_t port, uint32_t count,
                                        bool with_names) {
    auto& s = of(h);
    return s.alloc(port, SACCADE_TYPE_VECTOR,
                   [&](uint64_t pool) { return s.packets->vector(pool, count, with_names); });
  }
  static saccade_packet_t* alloc_text(const saccade_host_t* h, uint32_t port, uint32_t capacity) {
    auto& s = of(h);
    return s.alloc(port, SACCADE_TYPE_TEXT,
                   [&](uint64_t pool) { return s.packets->text(pool, capacity); });
  }
  static saccade_packet_t* alloc_blob(const saccade_host_t* h, uint32_t port, uint32_t size) {
    auto& s = of(h);
    const saccade_port_desc_t* p = s.output_port(port, nullptr);
    if (!p) return nullptr;
    return s.alloc(port, nullptr, [&](uint64_t pool) { return s.packets->blob(pool, p->type, size); });
  }
  static void retain(const saccade_host_t*, const saccade_packet_t* p) { retain_packet(p); }
  static void release(const saccade_host_t*, const saccade_packet_t* p) { release_packet(p); }
  static int64_t now_ns(const saccade_host_t* h) {
    auto& s = of(h);
    if (s.options.clock) return s.options.clock();
    return std::chrono::duration_cast<std::chrono::nanoseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  static saccade_status_t resolve_path(const saccade_host_t* h, const char* path, char* out,
                                       uint32_t out_size) {
    auto& s = of(h);
    if (!path || !out || out_size == 0) {
      s.fail("resolve_path: path and output buffer are required");
      return SACCADE_ERROR_INVALID_ARGUMENT;
    }
    std::filesystem::path p(path);
    if (p.is_relative() && !s.options.base_dir.empty()) p = std::filesystem::path(s.options.base_dir) / p;
    const std::string text = p.lexically_normal().string();
    if (text.size() + 1 > out_size) {
      s.fail("resolve_path: '" + text + "' needs " + std::to_string(text.size() + 1) +
             " bytes, the buffer has " + std::to_string(out_size));
      return SACCADE_ERROR_INVALID_ARGUMENT;
    }
    std::memcpy(out, text.c_str(), text.size() + 1);
    return SACCADE_OK;
  }
  static void progress(const saccade_host_t* h, double fraction, const char* message) {
    auto& s = of(h);
    if (s.options.progress) s.options.progress(fraction, message ? message : "");
  }
  static uint32_t thread_count(const saccade_host_t* h) { return of(h).options.threads; }
  static const void* get_extension(const saccade_host_t* h, const char* id) {
    static const saccade_ext_threads_t threads{sizeof(saccade_ext_threads_t), &thread_count};
    if (id && std::strcmp(id, SACCADE_EXT_THREADS) == 0 && of(h).options.threads > 0)
      return &threads;
    return nullptr;
  }
};

NodeInstance::NodeInstance(std::shared_ptr<const NodeInfo> info, std::vector<saccade_value_t> params,
                           std::shared_ptr<PacketFactory> packets, InstanceOptions options)
    : state_(std::make_unique<HostState>()) {
  auto& s = *state_;
  s.info = std::move(info);
  s.packets = packets ? std::move(packets) : std::make_shared<PacketFactory>();
  s.options = std::move(options);
  const saccade_node_descriptor_t& d = *s.info->descriptor;
  if (s.options.name.empty()) s.options.name = d.id;
  s.pool_base = next_instance_id.fetch_add(1) << 16;
  for (uint32_t i = 0; i < d.port_count; ++i)
    (d.ports[i]->direction == SACCADE_PORT_INPUT ? s.inputs : s.outputs).push_back(d.ports[i]);
  s.c_inputs.resize(s.inputs.size());
  s.c_input_packets.resize(s.inputs.size());
  s.c_outputs.resize(s.outputs.size());

  saccade_host_t& h = s.host;
  h.struct_size = sizeof(saccade_host_t);
  h.abi_version = SACCADE_ABI_VERSION_INIT;
  h.host_name = "saccade " SACCADE_VERSION;
  h.host_data = &s;
  h.log = &HostState::log;
  h.set_error = &HostState::set_error;
  h.alloc_image = &HostState::alloc_image;
  h.alloc_audio = &HostState::alloc_audio;
  h.alloc_points = &HostState::alloc_points;
  h.alloc_objects = &HostState::alloc_objects;
  h.alloc_vector = &HostState::alloc_vector;
  h.alloc_text = &HostState::alloc_text;
  h.alloc_blob = &HostState::alloc_blob;
  h.retain = &HostState::retain;
  h.release = &HostState::release;
  h.now_ns = &HostState::now_ns;
  h.resolve_path = &HostState::resolve_path;
  h.progress = &HostState::progress;
  h.get_extension = &HostState::get_extension;

  if (params.size() != d.param_count)
    throw NodeError(SACCADE_ERROR_INVALID_ARGUMENT,
                    s.options.name + ": " + std::to_string(params.size()) + " param values for " +
                        std::to_string(d.param_count) + " params");
  const saccade_node_factory_t& f = s.info->library->factory();
  node_ = f.create(&f, d.id, &h, params.data(), uint32_t(params.size()));
  if (!node_) {
    throw NodeError(SACCADE_ERROR_INVALID_ARGUMENT,
                    s.options.name + ": create failed: " +
                        (s.error_set ? s.last_error : std::string("the plugin gave no message")));
  }
}

NodeInstance::~NodeInstance() {
  if (!node_) return;
  if (started_ && node_->stop) node_->stop(node_);
  if (node_->destroy) node_->destroy(node_);
}

namespace {
[[noreturn]] void throw_status(const std::string& name, const char* call, saccade_status_t status,
                               bool error_set, const std::string& message) {
  throw NodeError(status, name + ": " + call + " failed: " +
                              (error_set ? message
                                         : std::string(status_name(status)) + " without a message"));
}
}  // namespace

#define SACCADE_LIFECYCLE_CALL(fn, started_after)                                 \
  do {                                                                            \
    auto& s = *state_;                                                            \
    s.error_set = false;                                                          \
    saccade_status_t status = node_->fn ? node_->fn(node_) : SACCADE_OK;          \
    if (status < 0) throw_status(s.options.name, #fn, status, s.error_set, s.last_error); \
    started_ = started_after;                                                     \
  } while (0)

void NodeInstance::start() { SACCADE_LIFECYCLE_CALL(start, true); }
void NodeInstance::stop() { SACCADE_LIFECYCLE_CALL(stop, false); }
void NodeInstance::reset() { SACCADE_LIFECYCLE_CALL(reset, started_); }
#undef SACCADE_LIFECYCLE_CALL

NodeInstance::Result NodeInstance::process(const std::vector<std::vector<PacketRef>>& inputs,
                                           int64_t timestamp_ns) {
  Result result;
  result.status = process_into(inputs, timestamp_ns, result.outputs);
  return result;
}

saccade_status_t NodeInstance::process_into(const std::vector<std::vector<PacketRef>>& inputs,
                                            int64_t timestamp_ns, std::vector<PacketRef>& outputs) {
  auto& s = *state_;
  if (inputs.size() > s.inputs.size())
    throw NodeError(SACCADE_ERROR_INVALID_ARGUMENT,
                    s.options.name + ": " + std::to_string(inputs.size()) + " inputs given, the node has " +
                        std::to_string(s.inputs.size()));
  s.trigger_timestamp = timestamp_ns;
  s.trigger_frame_id = "";
  bool have_trigger = false;
  for (size_t i = 0; i < s.inputs.size(); ++i) {
    auto& list = s.c_input_packets[i];
    list.clear();
    if (i < inputs.size())
      for (const PacketRef& p : inputs[i])
        if (p) list.push_back(p.get());
    s.c_inputs[i] = saccade_input_t{uint32_t(list.size()), list.data()};
    if (!have_trigger && !list.empty()) {
      s.trigger_frame_id = list.back()->frame_id;
      have_trigger = true;
    }
  }
  std::fill(s.c_outputs.begin(), s.c_outputs.end(), nullptr);
  saccade_process_args_t args{};
  args.struct_size = sizeof args;
  args.inputs = s.c_inputs.data();
  args.input_count = uint32_t(s.c_inputs.size());
  args.outputs = s.c_outputs.data();
  args.output_count = uint32_t(s.c_outputs.size());
  args.timestamp_ns = timestamp_ns;

  s.error_set = false;
  const saccade_status_t status = node_->process(node_, &args);

  outputs.resize(s.c_outputs.size());
  for (size_t i = 0; i < s.c_outputs.size(); ++i) outputs[i] = PacketRef::adopt(s.c_outputs[i]);
  if (status < 0) {
    for (PacketRef& p : outputs) p = PacketRef();  // the host releases what an error left
    throw_status(s.options.name, "process", status, s.error_set, s.last_error);
  }
  for (size_t i = 0; i < outputs.size(); ++i) {
    const PacketRef& p = outputs[i];
    if (!p) continue;
    if (!p->type || std::strcmp(p->type, s.outputs[i]->type) != 0)
      throw NodeError(SACCADE_ERROR_INTERNAL,
                      s.options.name + ": output '" + s.outputs[i]->name + "' carries a packet of type " +
                          (p->type ? p->type : "(null)") + ", the port declares " + s.outputs[i]->type);
  }
  return status;
}

namespace {
// A node's extension table, if it is at least as large as this host's definition.
template <class Ext>
const Ext* node_extension(const saccade_node_t* node, const char* id) {
  if (!node || !node->get_extension) return nullptr;
  const auto* ext = static_cast<const Ext*>(node->get_extension(node, id));
  return ext && ext->struct_size >= sizeof(Ext) ? ext : nullptr;
}
}  // namespace

const saccade_ext_state_t* NodeInstance::state_extension() const {
  return node_extension<saccade_ext_state_t>(node_, SACCADE_EXT_STATE);
}
const saccade_ext_train_t* NodeInstance::train_extension() const {
  return node_extension<saccade_ext_train_t>(node_, SACCADE_EXT_TRAIN);
}
const saccade_ext_counters_t* NodeInstance::counters_extension() const {
  const auto* ext = node_extension<saccade_ext_counters_t>(node_, SACCADE_EXT_COUNTERS);
  return ext && ext->count && ext->get ? ext : nullptr;
}

std::vector<NodeInstance::CounterValue> NodeInstance::counters() const {
  std::vector<CounterValue> all;
  const saccade_ext_counters_t* ext = counters_extension();
  if (!ext) return all;
  // A bound against a corrupt count: real nodes have a handful.
  const uint32_t count = std::min<uint32_t>(ext->count(node_), 4096);
  all.reserve(count);
  for (uint32_t i = 0; i < count; ++i) {
    saccade_counter_t c{};
    if (!ext->get(node_, i, &c)) continue;
    // The plugin should terminate both texts; read no further than the arrays anyway.
    all.push_back({std::string(c.name, strnlen(c.name, sizeof c.name)), c.value,
                   std::string(c.doc, strnlen(c.doc, sizeof c.doc))});
  }
  return all;
}

namespace {
[[noreturn]] void throw_missing(const NodeInstance& node, const char* ext, const char* what) {
  throw NodeError(SACCADE_ERROR_UNSUPPORTED,
                  node.name() + ": node '" + node.descriptor().id + "' does not offer " + ext +
                      " (" + what + ")");
}
}  // namespace

#define SACCADE_EXTENSION_CALL(ext, call, ...)                                          \
  do {                                                                                \
    auto& s = *state_;                                                                \
    s.error_set = false;                                                              \
    const saccade_status_t status = ext->call(node_, __VA_ARGS__);                    \
    if (status < 0) throw_status(s.options.name, #call, status, s.error_set, s.last_error); \
  } while (0)

void NodeInstance::save_model(const std::string& path) {
  const saccade_ext_state_t* ext = state_extension();
  if (!ext) throw_missing(*this, SACCADE_EXT_STATE, "saving a model");
  SACCADE_EXTENSION_CALL(ext, save, path.c_str());
}

void NodeInstance::load_model(const std::string& path) {
  const saccade_ext_state_t* ext = state_extension();
  if (!ext) throw_missing(*this, SACCADE_EXT_STATE, "loading a model");
  SACCADE_EXTENSION_CALL(ext, load, path.c_str());
}

void NodeInstance::train_begin(const std::vector<std::string>& classes, uint32_t sample_count) {
  const saccade_ext_train_t* ext = train_extension();
  if (!ext) throw_missing(*this, SACCADE_EXT_TRAIN, "training");
  std::vector<const char*> names;
  for (const std::string& c : classes) names.push_back(c.c_str());
  SACCADE_EXTENSION_CALL(ext, begin, names.data(), uint32_t(names.size()), sample_count);
}

void NodeInstance::train_add(const std::vector<std::vector<PacketRef>>& inputs, uint32_t label) {
  const saccade_ext_train_t* ext = train_extension();
  if (!ext) throw_missing(*this, SACCADE_EXT_TRAIN, "training");
  auto& s = *state_;
  if (inputs.size() > s.inputs.size())
    throw NodeError(SACCADE_ERROR_INVALID_ARGUMENT,
                    s.options.name + ": " + std::to_string(inputs.size()) +
                        " inputs given, the node has " + std::to_string(s.inputs.size()));
  for (size_t i = 0; i < s.inputs.size(); ++i) {
    auto& list = s.c_input_packets[i];
    list.clear();
    if (i < inputs.size())
      for (const PacketRef& p : inputs[i])
        if (p) list.push_back(p.get());
    s.c_inputs[i] = saccade_input_t{uint32_t(list.size()), list.data()};
  }
  SACCADE_EXTENSION_CALL(ext, add, s.c_inputs.data(), uint32_t(s.c_inputs.size()), label);
}

void NodeInstance::train_fit() {
  const saccade_ext_train_t* ext = train_extension();
  if (!ext) throw_missing(*this, SACCADE_EXT_TRAIN, "training");
  auto& s = *state_;
  s.error_set = false;
  const saccade_status_t status = ext->fit(node_);
  if (status < 0) throw_status(s.options.name, "fit", status, s.error_set, s.last_error);
}
#undef SACCADE_EXTENSION_CALL

const saccade_node_descriptor_t& NodeInstance::descriptor() const { return *state_->info->descriptor; }
const std::string& NodeInstance::name() const { return state_->options.name; }
const saccade_host_t* NodeInstance::host() const { return &state_->host; }
const std::string& NodeInstance::last_error() const { return state_->last_error; }
bool NodeInstance::error_was_set() const { return state_->error_set; }
const std::vector<const saccade_port_desc_t*>& NodeInstance::inputs() const { return state_->inputs; }
const std::vector<const saccade_port_desc_t*>& NodeInstance::outputs() const { return state_->outputs; }

}  // namespace saccade::host
