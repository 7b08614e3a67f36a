// Internals shared by the conformance checks: the context a check runs in (inside its child
// process), the raw loader that reads descriptors without the host's own validation, input
// synthesis, payload checksums and output well-formedness rules.
#pragma once

#include <saccade/conformance.hpp>
#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/saccade.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::conformance::detail {

struct Verdict {
  Outcome outcome = Outcome::passed;
  std::string message;
};

inline Verdict pass(std::string m = {}) { return {Outcome::passed, std::move(m)}; }
inline Verdict warn(std::string m) { return {Outcome::warning, std::move(m)}; }
inline Verdict skip(std::string m) { return {Outcome::skipped, std::move(m)}; }
inline Verdict fail(std::string m) { return {Outcome::failed, std::move(m)}; }

// The items separated by `sep` (problem lists in verdict messages).
inline std::string join(const std::vector<std::string>& v, const std::string& sep = "; ") {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// The library opened with plain dlopen, so that descriptors the host would refuse can still be
// examined. init() has been called; the destructor calls deinit() and dlclose().
class RawLibrary {
 public:
  // Returns nullptr and sets `error` if the library cannot be opened or has no usable entry.
  static std::unique_ptr<RawLibrary> open(const std::string& path, std::string& error);
  ~RawLibrary();
  const saccade_entry_t& entry() const { return *entry_; }
  const std::vector<const saccade_node_descriptor_t*>& descriptors() const { return descs_; }

 private:
  void* handle_ = nullptr;
  const saccade_entry_t* entry_ = nullptr;
  std::vector<const saccade_node_descriptor_t*> descs_;
  bool initialized_ = false;
};

// Where a check runs: inside the child process.
struct Context {
  std::string library_path;
  int node_index = -1;  // -1 for library checks
  std::string node_id;
  std::vector<std::pair<std::string, std::string>> params;  // Options::params, for this node

  // Loaded on demand.
  RawLibrary* raw();
  const std::string& raw_error() const { return raw_error_; }
  const saccade_node_descriptor_t* raw_descriptor();  // node_index in the raw library
  // The host's view: Library::open, NodeInfo of node_index. nullptr + host_error() if refused.
  std::shared_ptr<const host::NodeInfo> node_info();
  const std::string& host_error() const { return host_error_; }

 private:
  std::unique_ptr<RawLibrary> raw_;
  std::string raw_error_;
  bool raw_tried_ = false;
  std::shared_ptr<host::Library> lib_;
  std::shared_ptr<const host::NodeInfo> info_;
  std::string host_error_;
  bool host_tried_ = false;
};

using CheckFn = std::function<Verdict(Context&)>;
struct CheckDef {
  const char* name;
  bool per_node;
  const char* summary;
  CheckFn fn;
};
const std::vector<CheckDef>& check_defs();

// Checks of the library and its descriptors (checks_library.cpp) and of node behaviour
// (checks_node.cpp).
void add_library_checks(std::vector<CheckDef>& defs);
void add_node_checks(std::vector<CheckDef>& defs);
void add_extension_checks(std::vector<CheckDef>& defs);  // checks_extensions.cpp

// Thrown by helpers when a plugin call misbehaves in a way that decides the check.
struct CheckFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct CheckSkip : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Records what the check is doing now (in memory shared with the parent), so that a crash or
// a hang can be reported with the call that caused it: "while: process on a 1x1 GRAY8 image".
void breadcrumb(const std::string& what);

// ---- instances -------------------------------------------------------------------------------

// Default params with REQUIRED ones filled with plausible values.
// The values the checks create instances with: the descriptor's defaults, a made-up value for
// each required param, then the user's `params` (Options::params) over them.
host::ParamValues default_params(const saccade_node_descriptor_t& d, const Context& ctx);

// Creates an instance; throws CheckSkip if create fails with a message (the node cannot be
// exercised with synthesized params), CheckFailure if it fails without one or a foreign
// exception escapes.
std::unique_ptr<host::NodeInstance> make_instance(Context& ctx,
                                                  std::shared_ptr<host::PacketFactory> packets,
                                                  const host::ParamValues* params = nullptr,
                                                  bool set_breadcrumb = true);

// Result of one process call as seen by a check.
struct Call {
  saccade_status_t status = SACCADE_OK;
  bool error = false;        // an error status (NodeError)
  std::string message;       // the error message
  std::string plugin_message;  // the instance's last_error() after the call
  host::NodeInstance::Result result;
};
// Runs process; turns an escaped non-host exception into CheckFailure naming `what`.
Call call_process(host::NodeInstance& node, const std::vector<std::vector<host::PacketRef>>& in,
                  int64_t timestamp_ns, const std::string& what);

// ---- inputs ----------------------------------------------------------------------------------

struct Shape {
  uint32_t width = 64;
  uint32_t height = 48;
  uint32_t row_alignment = 1;
  size_t round = 0;  // picks the format among a port's allowed formats
  uint32_t audio_frames = 512;
  uint32_t audio_channels = 1;
};

// Input files the user gave (Options::inputs) for the node the checks run on. Set in each
// check's child process before the check runs; make_inputs reads these ports from them.
void set_given_inputs(const std::vector<std::pair<std::string, std::string>>& inputs);
// Whether the user gave a file for this input port.
bool input_given(const char* port_name);

// "" if the validator can synthesize (or was given) every input of the node, else the reason.
std::string unsupported_inputs(const saccade_node_descriptor_t& d);
std::vector<const saccade_port_desc_t*> ports_of(const saccade_node_descriptor_t& d,
                                                 int32_t direction);
// One packet per input port (every input, optional ones included): read from the given file,
// else synthesized for `shape` and `frame`.
std::vector<std::vector<host::PacketRef>> make_inputs(host::PacketFactory& f,
                                                      const saccade_node_descriptor_t& d,
                                                      const Shape& shape, int frame);
std::string describe(const saccade_packet_t* p);  // "64x48 GRAY8 image", "512-frame audio"

// Bytes of a packet's content: header fields and payload. With padding: every byte of the
// buffers (for "not modified"); without: only meaningful bytes (for "identical outputs").
std::vector<uint8_t> content_bytes(const saccade_packet_t* p, bool with_padding);

// "" if the packet is a well-formed output for `port`, else what is wrong.
std::string check_output(const saccade_port_desc_t& port, const saccade_packet_t* p);

// ---- allocation counting (alloc_counter.cpp) -------------------------------------------------

// Whether heap calls can be counted in this build (not under AddressSanitizer/TSan).
bool alloc_counting_available();
// Starts counting malloc/calloc/realloc/operator new calls made from code outside the
// validator's own executable image (the plugin and the libraries it uses).
// Calls made by the plugin library's own code are counted apart from those made by libraries
// it uses (OpenCV's internal temporaries, say).
void alloc_counting_begin(const std::string& plugin_path);
struct AllocCount {
  uint64_t total = 0;
  uint64_t in_plugin = 0;
};
AllocCount alloc_counting_end();
// Where the first counted calls of the last counting period came from ("libfoo.so+0x1f2 (in f)").
std::string alloc_callers();

}  // namespace saccade::conformance::detail
