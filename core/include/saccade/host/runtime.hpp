// Host runtime: reference-counted packets from per-port pools, the host services table given to
// each node instance, and NodeInstance, which drives one instance through its lifecycle and
// turns its statuses into exceptions carrying the plugin's message.
#pragma once

#include <saccade/saccade.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::host {

// Thrown when a node call fails; what() is "<node>: <plugin message>".
class NodeError : public std::runtime_error {
 public:
  NodeError(saccade_status_t status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  saccade_status_t status() const { return status_; }

 private:
  saccade_status_t status_;
};

// Owning handle to one reference of a packet.
class PacketRef {
 public:
  PacketRef() = default;
  // Adopts one existing reference.
  static PacketRef adopt(saccade_packet_t* p) { return PacketRef(p); }
  // Adds a reference.
  static PacketRef share(const saccade_packet_t* p);
  PacketRef(const PacketRef& o);
  PacketRef(PacketRef&& o) noexcept : p_(o.p_) { o.p_ = nullptr; }
  PacketRef& operator=(PacketRef o) noexcept {
    std::swap(p_, o.p_);
    return *this;
  }
  ~PacketRef();

  saccade_packet_t* get() const { return p_; }
  saccade_packet_t* operator->() const { return p_; }
  explicit operator bool() const { return p_ != nullptr; }
  // Releases ownership without dropping the reference.
  saccade_packet_t* release() {
    auto* p = p_;
    p_ = nullptr;
    return p;
  }

  // Typed payload views; nullptr when the packet is of another type.
  saccade_image_t* image() const;
  saccade_audio_t* audio() const;
  saccade_points_t* points() const;
  saccade_objects_t* objects() const;
  saccade_vector_t* vector() const;
  saccade_text_t* text() const;
  saccade_blob_t* blob() const;

 private:
  explicit PacketRef(saccade_packet_t* p) : p_(p) {}
  saccade_packet_t* p_ = nullptr;
};

// "SACCADE_ERROR_BAD_INPUT" style name of a status, for messages.
const char* status_name(saccade_status_t status);

// Bytes per pixel of a format, 0 if unknown.
uint32_t bytes_per_pixel(int32_t format);
// "GRAY8", "DEPTH16", ...; "UNKNOWN" otherwise. parse returns SACCADE_PIXEL_UNKNOWN if unknown.
const char* pixel_format_name(int32_t format);
int32_t parse_pixel_format(const std::string& name);

// Counters of one pool, for tests and the profile table.
struct PoolStats {
  uint64_t allocations = 0;  // packets handed out
  uint64_t heap_allocations = 0;  // of those, how many needed a fresh heap buffer
  uint64_t live = 0;  // packets currently referenced
};

// Makes packets. Each (owner, port) pair has its own pool of recycled buffers; a packet whose
// last reference is dropped returns to its pool. Thread-safe. Must outlive every packet it made.
class PacketFactory {
 public:
  PacketFactory();
  ~PacketFactory();
  PacketFactory(const PacketFactory&) = delete;
  PacketFactory& operator=(const PacketFactory&) = delete;

  // `pool` identifies the pool (e.g. one per node output port); the host chooses the keys.
  // Image rows are padded to `row_alignment` bytes (1 = tightly packed).
  PacketRef image(uint64_t pool, uint32_t width, uint32_t height, int32_t format,
                  uint32_t row_alignment = 1);
  PacketRef audio(uint64_t pool, uint32_t sample_rate, uint32_t channels, uint32_t frames);
  PacketRef points(uint64_t pool, uint32_t width, uint32_t height, uint32_t fields);
  PacketRef objects(uint64_t pool, uint32_t capacity);
  PacketRef vector(uint64_t pool, uint32_t count, bool with_names);
  PacketRef text(uint64_t pool, uint32_t capacity);
  PacketRef text(uint64_t pool, const std::string& value);
  // A blob carrying a third-party type id.
  PacketRef blob(uint64_t pool, const std::string& type, uint32_t size);

  PoolStats stats(uint64_t pool) const;
  PoolStats total_stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// One log line from a node.
using LogSink = std::function<void(const std::string& node, int32_t level, const std::string&)>;

struct NodeInfo;  // library.hpp

// Options for an instance's host services.
struct InstanceOptions {
  std::string name;          // instance name used in messages ("reference")
  std::string base_dir;      // for resolve_path; "" = current directory
  uint32_t row_alignment = 1;  // image row alignment of outputs
  LogSink log;               // default: stderr
  std::function<int64_t()> clock;  // default: steady clock
  std::function<void(double, const std::string&)> progress;  // default: ignored
  // The thread budget offered as saccade.ext.threads/1 (the runner's thread count); 0: the
  // extension is not offered.
  uint32_t threads = 0;
};

// A live node instance. Not copyable. Lifecycle calls are [main]; process is serial.
class NodeInstance {
 public:
  // Creates the instance with the given parameter values (descriptor order, checked).
  // Throws NodeError with the plugin's message if create fails.
  NodeInstance(std::shared_ptr<const NodeInfo> info, std::vector<saccade_value_t> params,
               std::shared_ptr<PacketFactory> packets, InstanceOptions options);
  ~NodeInstance();  // stops if started, then destroys
  NodeInstance(const NodeInstance&) = delete;
  NodeInstance& operator=(const NodeInstance&) = delete;

  void start();
  void stop();
  void reset();

  struct Result {
    saccade_status_t status = SACCADE_OK;
    std::vector<PacketRef> outputs;  // one per output port, empty handle = nothing
  };
  // Runs process once. inputs[i] holds the packets of input port i (oldest first).
  // Informational statuses are returned; errors throw NodeError. Outputs are checked against
  // the declared port type (a mismatch throws NodeError).
  Result process(const std::vector<std::vector<PacketRef>>& inputs, int64_t timestamp_ns);
  // Same, filling `outputs` (resized to the output count) instead of a new vector: with the
  // caller reusing it, a call allocates nothing in steady state. Returns the status.
  saccade_status_t process_into(const std::vector<std::vector<PacketRef>>& inputs,
                                int64_t timestamp_ns, std::vector<PacketRef>& outputs);

  // Extensions saccade.ext.state/1 and saccade.ext.train/1 (ABI 1.2), NULL when the node
  // lacks one or offers a table smaller than this host's 1.2 definition.
  const saccade_ext_state_t* state_extension() const;
  const saccade_ext_train_t* train_extension() const;
  // Model file and training calls. Each throws NodeError naming the node and the call: with
  // SACCADE_ERROR_UNSUPPORTED when the node lacks the extension, otherwise with the plugin's
  // message. train_add takes one packet list per input port, like process.
  void save_model(const std::string& path);
  void load_model(const std::string& path);
  void train_begin(const std::vector<std::string>& classes, uint32_t sample_count);
  void train_add(const std::vector<std::vector<PacketRef>>& inputs, uint32_t label);
  void train_fit();

  // Extension saccade.ext.counters/1 (ABI 1.3), NULL when the node lacks it or offers a table
  // smaller than this host's definition. counters() reads every counter now: [any-thread],
  // also while process runs; empty without the extension.
  const saccade_ext_counters_t* counters_extension() const;
  struct CounterValue {
    std::string name;
    uint64_t value = 0;
    std::string doc;
  };
  std::vector<CounterValue> counters() const;

  const saccade_node_descriptor_t& descriptor() const;
  const std::string& name() const;
  const saccade_node_t* raw() const { return node_; }
  const saccade_host_t* host() const;

  // The message of the last set_error call, and whether one came during the last call.
  const std::string& last_error() const;
  bool error_was_set() const;

  // Ports of one direction, in index order.
  const std::vector<const saccade_port_desc_t*>& inputs() const;
  const std::vector<const saccade_port_desc_t*>& outputs() const;

  struct HostState;

 private:
  std::unique_ptr<HostState> state_;
  const saccade_node_t* node_ = nullptr;
  bool started_ = false;
};

}  // namespace saccade::host
