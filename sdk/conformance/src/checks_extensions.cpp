// Conformance checks of the node extensions: saccade.ext.state/1 (tables complete, bad model
// files refused with a message) and saccade.ext.train/1 (a session on synthesized samples, then
// save → load into a fresh instance → the same outputs), ABI 1.2; saccade.ext.counters/1 (count
// and get consistent, names well formed and unique, out-of-range get refused), ABI 1.3.
#include "internal.hpp"

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>

namespace saccade::conformance::detail {

using host::NodeInstance;
using host::PacketFactory;
using host::PacketRef;

namespace {

namespace fs = std::filesystem;

// A scratch directory for model files, removed with the check.
struct ScratchDir {
  fs::path path;
  ScratchDir() {
    path = fs::temp_directory_path() /
           ("saccade-validate-" + std::to_string(::getpid()) + "-" +
            std::to_string(reinterpret_cast<uintptr_t>(this)));
    fs::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// An extension call through NodeInstance: "" on success, the message on an error with one;
// an error without a message or an escaped exception fails the check.
template <class F>
std::string ext_call(const char* what, F&& f) {
  breadcrumb(what);
  try {
    f();
  } catch (const host::NodeError& e) {
    const std::string m = e.what();
    if (m.find("without a message") != std::string::npos)
      throw CheckFailure(std::string(what) + " returned an error without a message: " + m);
    return m;
  } catch (const std::exception& e) {
    throw CheckFailure(std::string("a C++ exception escaped from ") + what + ": " + e.what());
  }
  return "";
}

const void* raw_extension(const NodeInstance& n, const char* id) {
  const saccade_node_t* node = n.raw();
  return node->get_extension ? node->get_extension(node, id) : nullptr;
}

Verdict extensions_state_train(Context& ctx) {
  auto info = ctx.node_info();
  if (!info) throw CheckSkip("the host does not load the library (see library.loads)");
  const saccade_node_descriptor_t& d = *info->descriptor;
  auto packets = std::make_shared<PacketFactory>();
  auto node = make_instance(ctx, packets);

  const auto* raw_state = static_cast<const saccade_ext_state_t*>(raw_extension(*node, SACCADE_EXT_STATE));
  const auto* raw_train = static_cast<const saccade_ext_train_t*>(raw_extension(*node, SACCADE_EXT_TRAIN));
  if (!raw_state && !raw_train) return skip("the node offers neither " SACCADE_EXT_STATE " nor " SACCADE_EXT_TRAIN);
  if (raw_state && (raw_state->struct_size < sizeof(saccade_ext_state_t) || !raw_state->save ||
                    !raw_state->load))
    return fail(std::string(SACCADE_EXT_STATE) + " table is incomplete (struct_size " +
                std::to_string(raw_state->struct_size) + ", save/load must be set)");
  if (raw_train && (raw_train->struct_size < sizeof(saccade_ext_train_t) || !raw_train->begin ||
                    !raw_train->add || !raw_train->fit))
    return fail(std::string(SACCADE_EXT_TRAIN) + " table is incomplete (struct_size " +
                std::to_string(raw_train->struct_size) + ", begin/add/fit must be set)");
  if (raw_train && !raw_state)
    return fail("the node offers " SACCADE_EXT_TRAIN " without " SACCADE_EXT_STATE
                ": a trained model could not be saved");
  if (raw_state->model_param) {
    bool found = false;
    for (uint32_t i = 0; i < d.param_count; ++i)
      found = found || (std::strcmp(d.params[i]->name, raw_state->model_param) == 0 &&
                        d.params[i]->type == SACCADE_PARAM_PATH);
    if (!found)
      return fail(std::string("model_param '") + raw_state->model_param +
                  "' is not a PATH param of the node");
  }

  ScratchDir scratch;
  // Bad model files: refused with a message, never a crash.
  const fs::path missing = scratch.path / "missing.model";
  if (ext_call("load of a missing file", [&] { node->load_model(missing.string()); }).empty())
    return fail("load of a missing file (" + missing.string() + ") succeeded");
  const fs::path garbage = scratch.path / "garbage.model";
  {
    std::ofstream out(garbage, std::ios::binary);
    for (int i = 0; i < 4096; ++i) out.put(char((i * 131 + 7) & 0xff));
  }
  if (ext_call("load of a file of garbage", [&] { node->load_model(garbage.string()); }).empty())
    return fail("load of a file of garbage bytes succeeded");

  if (!raw_train) {
    // A state-only node (a fixed model): saving what it has either works or says why.
    ext_call("save", [&] { node->save_model((scratch.path / "fixed.model").string()); });
    return pass("missing and garbage model files refused with a message");
  }

  // A session on synthesized samples: frames 0-3 as class "a", 4-7 as class "b".
  auto why = unsupported_inputs(d);
  if (!why.empty()) return pass("model files refused with a message; training not exercised: " + why);
  Shape shape;
  if (auto m = ext_call("train begin", [&] { node->train_begin({"a", "b"}, 8); }); !m.empty())
    return fail("train begin with 2 classes failed: " + m);
  for (int k = 0; k < 8; ++k) {
    auto in = make_inputs(*packets, d, shape, k);
    if (auto m = ext_call("train add", [&] { node->train_add(in, k < 4 ? 0u : 1u); }); !m.empty())
      return pass("model files refused with a message; training refused the synthesized samples: " + m);
  }
  if (auto m = ext_call("train fit", [&] { node->train_fit(); }); !m.empty())
    return pass("model files refused with a message; fit refused the synthesized samples: " + m);
  const fs::path model = scratch.path / "trained.model";
  if (auto m = ext_call("save", [&] { node->save_model(model.string()); }); !m.empty())
    return fail("save after a successful fit failed: " + m);

  auto fresh = make_instance(ctx, packets);
  if (auto m = ext_call("load", [&] { fresh->load_model(model.string()); }); !m.empty())
    return fail("load of the file save wrote failed: " + m);
  if (!(d.flags & SACCADE_NODE_DETERMINISTIC))
    return pass("trained on 8 synthesized samples, saved and loaded (not deterministic: outputs "
                "not compared)");
  breadcrumb("start");
  node->start();
  fresh->start();
  const auto outputs = ports_of(d, SACCADE_PORT_OUTPUT);
  for (int k = 0; k < 8; ++k) {
    auto in = make_inputs(*packets, d, shape, k);
    Call a = call_process(*node, in, 1000 + k, "process (trained)");
    Call b = call_process(*fresh, in, 1000 + k, "process (loaded)");
    if (a.error != b.error || a.status != b.status)
      return fail("frame " + std::to_string(k) + ": the trained instance returned " +
                  (a.error ? a.message : host::status_name(a.status)) + ", the loaded one " +
                  (b.error ? b.message : host::status_name(b.status)));
    for (size_t i = 0; i < a.result.outputs.size() && i < b.result.outputs.size(); ++i) {
      const saccade_packet_t* pa = a.result.outputs[i].get();
      const saccade_packet_t* pb = b.result.outputs[i].get();
      if (!pa && !pb) continue;
      if (!pa || !pb || content_bytes(pa, false) != content_bytes(pb, false))
        return fail("frame " + std::to_string(k) + ", output '" + outputs[i]->name +
                    "': the instance that loaded the saved model differs from the trained one");
    }
  }
  return pass("trained on 8 synthesized samples; save → load gives identical outputs");
}

// The names of every counter, or the first problem found with them ("" in `problem`).
std::vector<std::string> counter_names(const saccade_ext_counters_t& ext, const saccade_node_t* node,
                                       std::string& problem) {
  std::vector<std::string> names;
  breadcrumb("counters count");
  const uint32_t count = ext.count(node);
  if (count > 4096) {
    problem = "count returned " + std::to_string(count) + " (more than 4096: not a handful of figures)";
    return names;
  }
  for (uint32_t i = 0; i < count; ++i) {
    saccade_counter_t c;
    std::memset(&c, 0xff, sizeof c);  // no NUL anywhere unless get writes one
    breadcrumb("counters get " + std::to_string(i));
    if (!ext.get(node, i, &c)) {
      problem = "get(" + std::to_string(i) + ") returned false although count is " + std::to_string(count);
      return names;
    }
    const std::string where = "counter " + std::to_string(i);
    if (!std::memchr(c.name, '\0', sizeof c.name) || !std::memchr(c.doc, '\0', sizeof c.doc)) {
      problem = where + ": name or doc is not NUL-terminated within its array";
      return names;
    }
    const std::string name = c.name;
    if (name.empty()) {
      problem = where + ": empty name";
      return names;
    }
    for (char ch : name)
      if (!((ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_')) {
        problem = where + ": name '" + name + "' has a character outside [a-z0-9_]";
        return names;
      }
    for (const auto& earlier : names)
      if (earlier == name) {
        problem = where + ": name '" + name + "' is used twice";
        return names;
      }
    names.push_back(name);
  }
  return names;
}

Verdict extensions_counters(Context& ctx) {
  auto info = ctx.node_info();
  if (!info) throw CheckSkip("the host does not load the library (see library.loads)");
  const saccade_node_descriptor_t& d = *info->descriptor;
  auto packets = std::make_shared<PacketFactory>();
  auto node = make_instance(ctx, packets);
  const auto* ext = static_cast<const saccade_ext_counters_t*>(raw_extension(*node, SACCADE_EXT_COUNTERS));
  if (!ext) return skip("the node does not offer " SACCADE_EXT_COUNTERS);
  if (ext->struct_size < sizeof(saccade_ext_counters_t) || !ext->count || !ext->get)
    return fail(std::string(SACCADE_EXT_COUNTERS) + " table is incomplete (struct_size " +
                std::to_string(ext->struct_size) + ", count/get must be set)");
  const saccade_node_t* raw = node->raw();
  std::string problem;
  const std::vector<std::string> names = counter_names(*ext, raw, problem);
  if (!problem.empty()) return fail(problem);

  // Out of range and NULL: false, the caller's struct untouched.
  saccade_counter_t sentinel;
  std::memset(&sentinel, 0x5a, sizeof sentinel);
  saccade_counter_t probe = sentinel;
  const uint32_t count = uint32_t(names.size());
  breadcrumb("counters get out of range");
  if (ext->get(raw, count, &probe))
    return fail("get(" + std::to_string(count) + ") returned true with count " + std::to_string(count));
  if (std::memcmp(&probe, &sentinel, sizeof probe) != 0)
    return fail("get(" + std::to_string(count) + ") (out of range) wrote into the caller's struct");
  breadcrumb("counters get with NULL");
  if (count > 0 && ext->get(raw, 0, nullptr)) return fail("get(0, NULL) returned true");

  // The set stays the same while the node works.
  std::string worked;
  if (unsupported_inputs(d).empty()) {
    breadcrumb("start");
    node->start();
    Shape shape;
    for (int k = 0; k < 3; ++k) call_process(*node, make_inputs(*packets, d, shape, k), 1000 + k, "process");
    const std::vector<std::string> after = counter_names(*ext, raw, problem);
    if (!problem.empty()) return fail("after 3 process calls: " + problem);
    if (after != names)
      return fail("the counters changed after 3 process calls: [" + join(names, ", ") + "] became [" +
                  join(after, ", ") + "]; the set must be fixed from create to destroy");
    breadcrumb("stop");
    node->stop();
    worked = ", the same after 3 process calls";
  }
  return pass(std::to_string(count) + " counter" + (count == 1 ? "" : "s") + " (" + join(names, ", ") +
              ")" + worked + "; out-of-range get refused");
}

}  // namespace

void add_extension_checks(std::vector<CheckDef>& defs) {
  defs.push_back({"extensions.state_train", true,
                  "state/train tables complete, bad model files refused, save → load identical",
                  extensions_state_train});
  defs.push_back({"extensions.counters", true,
                  "counters: count/get consistent, names [a-z0-9_] and unique, out-of-range get false",
                  extensions_counters});
}

}  // namespace saccade::conformance::detail
