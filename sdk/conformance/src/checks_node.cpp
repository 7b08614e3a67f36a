// Conformance checks of node behaviour: lifecycle, dataflow (well-formed outputs, untouched
// inputs, odd sizes, bad input, steady-state allocation), determinism and concurrent instances.
#include "internal.hpp"

#include <atomic>
#include <cstring>
#include <latch>
#include <thread>

namespace saccade::conformance::detail {

using host::NodeInstance;
using host::PacketFactory;
using host::PacketRef;
using Inputs = std::vector<std::vector<PacketRef>>;

namespace {

int64_t ts(int frame) { return int64_t(frame) * 33333333 + 1000; }

const saccade_node_descriptor_t& descriptor_of(Context& ctx) {
  auto info = ctx.node_info();
  if (!info) throw CheckSkip("the host does not load the library (see library.loads)");
  return *info->descriptor;
}

bool is_source(const saccade_node_descriptor_t& d) {
  return ports_of(d, SACCADE_PORT_INPUT).empty();
}

// Skips the check if the node has no inputs or inputs the validator cannot synthesize.
void need_inputs(const saccade_node_descriptor_t& d) {
  if (is_source(d)) throw CheckSkip("the node has no inputs");
  auto why = unsupported_inputs(d);
  if (!why.empty()) throw CheckSkip(why);
}

void need_synthesizable(const saccade_node_descriptor_t& d) {
  auto why = unsupported_inputs(d);
  if (!why.empty()) throw CheckSkip(why);
}

// A lifecycle call: failures with a message are returned, without one they fail the check.
std::string lifecycle(NodeInstance& n, const char* what, void (NodeInstance::*fn)()) {
  breadcrumb(what);
  try {
    (n.*fn)();
  } catch (const host::NodeError& e) {
    std::string m = e.what();
    if (m.find("without a message") != std::string::npos)
      throw CheckFailure(std::string(what) + " returned an error without a message: " + m);
    return m;
  } catch (const std::exception& e) {
    throw CheckFailure(std::string("a C++ exception escaped from ") + what + ": " + e.what());
  }
  return "";
}

// Creates and starts an instance; a start refused with a message skips the check (devices).
std::unique_ptr<NodeInstance> started(Context& ctx, std::shared_ptr<PacketFactory> f) {
  auto n = make_instance(ctx, std::move(f));
  auto m = lifecycle(*n, "start", &NodeInstance::start);
  if (!m.empty()) throw CheckSkip("start failed: " + m);
  return n;
}

bool error_without_message(const Call& c) {
  return c.error && c.message.find("without a message") != std::string::npos;
}

// Informational statuses a node may return.
std::string status_problem(const saccade_node_descriptor_t& d, const Call& c) {
  if (c.error) return "";
  if (c.status == SACCADE_OK || c.status == SACCADE_NO_OUTPUT) return "";
  if (is_source(d) && (c.status == SACCADE_END_OF_STREAM || c.status == SACCADE_TRY_AGAIN))
    return "";
  return std::string("process returned the status ") + host::status_name(c.status) + " (" +
         std::to_string(c.status) + "), which a " + (is_source(d) ? "source" : "non-source") +
         " may not return";
}

// Checks every output of a call; returns the first problem.
std::string outputs_problem(NodeInstance& n, const Call& c) {
  for (size_t i = 0; i < c.result.outputs.size() && i < n.outputs().size(); ++i)
    if (c.result.outputs[i]) {
      auto m = check_output(*n.outputs()[i], c.result.outputs[i].get());
      if (!m.empty()) return m;
    }
  return "";
}

std::string describe_inputs(const Inputs& in) {
  std::vector<std::string> v;
  for (const auto& port : in)
    for (const auto& p : port) v.push_back(describe(p.get()));
  return v.empty() ? "no inputs" : join(v, " + ");
}

size_t format_rounds(const saccade_node_descriptor_t& d) {
  size_t rounds = 1;
  for (const auto* p : ports_of(d, SACCADE_PORT_INPUT))
    if (std::strcmp(p->type, SACCADE_TYPE_IMAGE) == 0)
      rounds = std::max<size_t>(rounds, p->format_count ? p->format_count : 7);
  return std::min<size_t>(rounds, 7);
}

// ---- lifecycle ----------------------------------------------------------------------------

Verdict lifecycle_create_destroy(Context& ctx) {
  auto f = std::make_shared<PacketFactory>();
  for (int i = 0; i < 50; ++i) make_instance(ctx, f).reset();
  std::vector<std::unique_ptr<NodeInstance>> alive;
  for (int i = 0; i < 4; ++i) alive.push_back(make_instance(ctx, f));
  alive.clear();
  if (f->total_stats().live != 0)
    return fail(std::to_string(f->total_stats().live) +
                " packets still referenced after every instance was destroyed");
  return pass("50 create/destroy cycles, then 4 instances alive at once");
}

// One process call on fresh synthesized inputs; fails the check on an error without message.
Call feed(NodeInstance& n, PacketFactory& f, const Shape& s, int frame) {
  const auto& d = n.descriptor();
  Inputs in = make_inputs(f, d, s, frame);
  Call c = call_process(n, in, ts(frame), describe_inputs(in));
  if (error_without_message(c))
    throw CheckFailure("process on " + describe_inputs(in) + " returned an error without a message: " +
                       c.message);
  return c;
}

Verdict lifecycle_start_stop_reset(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  const bool can_feed = unsupported_inputs(d).empty();
  auto f = std::make_shared<PacketFactory>();
  std::vector<std::string> problems;
  {
    auto n = make_instance(ctx, f);  // destroyed without ever starting
  }
  {
    auto n = make_instance(ctx, f);
    auto m = lifecycle(*n, "reset before start", &NodeInstance::reset);
    if (!m.empty()) problems.push_back("reset before start failed: " + m);
  }
  auto n = make_instance(ctx, f);
  int frame = 0;
  const char* steps[] = {"start", "stop", "start", "reset", "stop", "reset", "start"};
  for (const char* step : steps) {
    std::string m;
    if (!std::strcmp(step, "start")) m = lifecycle(*n, step, &NodeInstance::start);
    else if (!std::strcmp(step, "stop")) m = lifecycle(*n, step, &NodeInstance::stop);
    else m = lifecycle(*n, step, &NodeInstance::reset);
    if (!m.empty()) {
      if (!std::strcmp(step, "start") && frame == 0) return skip("start failed: " + m);
      problems.push_back(std::string(step) + " failed: " + m);
      break;
    }
    if (!std::strcmp(step, "start") && can_feed)
      for (int k = 0; k < 2; ++k) feed(*n, *f, Shape{}, frame++);
  }
  n.reset();  // destroyed while started: the host stops it first
  if (!problems.empty()) return fail(join(problems));
  return pass("start/stop/start/reset/stop/reset/start then destroy, with process in between");
}

// Bad inputs for one input port: each must be refused with an error status and a message,
// or (for empty data) may give an informational status.
struct BadCase {
  std::string what;
  bool must_fail;
  Inputs inputs;
};

std::vector<BadCase> bad_cases(PacketFactory& f, const saccade_node_descriptor_t& d) {
  std::vector<BadCase> cases;
  auto ports = ports_of(d, SACCADE_PORT_INPUT);
  for (size_t i = 0; i < ports.size(); ++i) {
    const auto& port = *ports[i];
    const std::string name = std::string("input '") + port.name + "'";
    auto base = [&] { return make_inputs(f, d, Shape{}, 3); };
    const bool image = std::strcmp(port.type, SACCADE_TYPE_IMAGE) == 0;
    {  // a packet of another type
      BadCase c{"", true, base()};
      PacketRef p = image ? f.text(0xC0F1000000000000ull + i, "not an image")
                          : f.image(0xC0F1000000000000ull + i, 8, 8, SACCADE_PIXEL_GRAY8);
      c.what = "a " + describe(p.get()) + " on " + name + " of type " + port.type;
      c.inputs[i] = {p};
      cases.push_back(std::move(c));
    }
    if (image) {
      // A format the port does not accept (or no format at all when it accepts any).
      int32_t bad = 99;
      if (port.format_count && port.formats)
        for (int32_t cand = SACCADE_PIXEL_GRAY8; cand <= SACCADE_PIXEL_DEPTH32F; ++cand) {
          bool listed = false;
          for (uint32_t k = 0; k < port.format_count; ++k) listed |= port.formats[k] == cand;
          if (!listed) {
            bad = cand;
            break;
          }
        }
      BadCase c{"", true, base()};
      if (bad == 99) {
        c.inputs[i][0].image()->format = bad;
        c.what = std::string("an image of undefined pixel format 99 on ") + name;
      } else {
        c.inputs[i] = {f.image(0xC0F2000000000000ull + i, 64, 48, bad)};
        std::memset(c.inputs[i][0].image()->data, 0, size_t(c.inputs[i][0].image()->stride) * 48);
        c.what = std::string("a ") + host::pixel_format_name(bad) + " image on " + name +
                 ", which does not list that format";
      }
      cases.push_back(std::move(c));
    }
    if (std::strcmp(port.type, SACCADE_TYPE_AUDIO) == 0) {
      BadCase c{"0-frame audio on " + name, false, base()};
      c.inputs[i] = {f.audio(0xC0F3000000000000ull + i, 16000, 1, 0)};
      cases.push_back(std::move(c));
    }
    if (!(port.flags & SACCADE_PORT_OPTIONAL)) {
      BadCase c{"no packet on the required " + name, false, base()};
      c.inputs[i].clear();
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

Verdict lifecycle_destroy_after_error(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  need_inputs(d);
  auto f = std::make_shared<PacketFactory>();
  for (auto& c : bad_cases(*f, d)) {
    if (!c.must_fail) continue;
    auto n = started(ctx, f);
    Call r = call_process(*n, c.inputs, ts(3), c.what);
    if (!r.error) continue;
    // The instance must stay usable: process again, then stop and destroy.
    Call again = feed(*n, *f, Shape{}, 4);
    (void)again;
    auto m = lifecycle(*n, "stop after a failed process", &NodeInstance::stop);
    if (!m.empty()) return fail("stop after a failed process failed: " + m);
    n.reset();
    return pass("after process failed on " + c.what + ", process, stop and destroy worked");
  }
  return skip("no synthesized bad input made process fail (see dataflow.bad_input)");
}

// ---- dataflow -----------------------------------------------------------------------------

Verdict dataflow_outputs_well_formed(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  need_synthesizable(d);
  auto f = std::make_shared<PacketFactory>();
  std::vector<std::string> refusals;
  int ok = 0, calls = 0;
  const size_t rounds = is_source(d) ? 1 : format_rounds(d);
  for (size_t round = 0; round < rounds; ++round) {
    auto n = started(ctx, f);
    Shape s;
    s.round = round;
    for (int frame = 0; frame < (is_source(d) ? 6 : 3); ++frame) {
      Inputs in = make_inputs(*f, d, s, frame);
      const std::string what = describe_inputs(in);
      Call c = call_process(*n, in, ts(frame), what);
      ++calls;
      if (error_without_message(c))
        return fail("process on " + what + " returned an error without a message: " + c.message);
      if (c.error) {
        refusals.push_back(what + ": " + c.message);
        break;
      }
      auto st = status_problem(d, c);
      if (!st.empty()) return fail(st);
      auto m = outputs_problem(*n, c);
      if (!m.empty()) return fail(m + " (after process on " + what + ", frame " + std::to_string(frame) + ")");
      ++ok;
      if (c.status == SACCADE_END_OF_STREAM) break;
    }
  }
  if (ok == 0 && !refusals.empty())
    return warn("process refused every synthesized input, outputs not checked: " + refusals[0]);
  std::string msg = std::to_string(ok) + " process call(s) gave well-formed outputs";
  if (!refusals.empty())
    return warn(msg + "; refused: " + join(refusals));
  return pass(msg);
}

Verdict dataflow_inputs_unmodified(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  need_inputs(d);
  auto f = std::make_shared<PacketFactory>();
  int checked = 0;
  for (size_t round = 0; round < format_rounds(d); ++round) {
    auto n = started(ctx, f);
    Shape s;
    s.round = round;
    s.row_alignment = round % 2 ? 64 : 1;  // padded rows too
    for (int frame = 0; frame < 3; ++frame) {
      Inputs in = make_inputs(*f, d, s, frame);
      std::vector<std::vector<uint8_t>> before;
      for (const auto& port : in)
        for (const auto& p : port) before.push_back(content_bytes(p.get(), true));
      Call c = call_process(*n, in, ts(frame), describe_inputs(in));
      size_t k = 0;
      auto ports = ports_of(d, SACCADE_PORT_INPUT);
      for (size_t i = 0; i < in.size(); ++i)
        for (const auto& p : in[i]) {
          auto after = content_bytes(p.get(), true);
          const auto& b = before[k++];
          if (after != b) {
            size_t changed = 0, first = SIZE_MAX;
            for (size_t j = 0; j < std::min(after.size(), b.size()); ++j)
              if (after[j] != b[j]) {
                ++changed;
                first = std::min(first, j);
              }
            std::string where = "the first at byte " + std::to_string(first) + " of the packet";
            if (auto* im = p.image()) {
              const size_t data_bytes = size_t(im->stride) * im->height;
              const size_t bpp = std::max<uint32_t>(host::bytes_per_pixel(im->format), 1);
              if (b.size() >= data_bytes && first >= b.size() - data_bytes) {
                const size_t off = first - (b.size() - data_bytes);
                const size_t row = off / im->stride, col = (off % im->stride) / bpp;
                where = "the first at row " + std::to_string(row) +
                        (col < im->width ? ", column " + std::to_string(col)
                                         : std::string(", in the row padding"));
              } else {
                where = "in the packet header or image fields";
              }
            }
            return fail("process modified its input '" + std::string(ports[i]->name) + "' (a " +
                        describe(p.get()) + "): " + std::to_string(changed) + " bytes changed, " +
                        where + "; inputs are read-only (copy, or allocate an output)");
          }
        }
      ++checked;
      if (c.error) break;
    }
  }
  return pass(std::to_string(checked) + " call(s): every input byte unchanged, row padding included");
}

Verdict dataflow_odd_sizes(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  need_inputs(d);
  bool has_image = false, has_audio = false;
  for (const auto* p : ports_of(d, SACCADE_PORT_INPUT)) {
    has_image |= std::strcmp(p->type, SACCADE_TYPE_IMAGE) == 0;
    has_audio |= std::strcmp(p->type, SACCADE_TYPE_AUDIO) == 0;
  }
  if (!has_image && !has_audio) return skip("no image or audio input");
  std::vector<Shape> shapes;
  if (has_image) {
    const uint32_t sizes[][2] = {{1, 1}, {1, 7}, {7, 1}, {33, 17}, {641, 3}};
    size_t round = 0;
    for (auto [w, h] : sizes)
      for (uint32_t align : {1u, 64u}) {
        Shape s;
        s.width = w;
        s.height = h;
        s.row_alignment = align;
        s.round = round++;
        shapes.push_back(s);
      }
  }
  if (has_audio)
    for (uint32_t frames : {1u, 3u, 1023u})
      for (uint32_t ch : {1u, 2u}) {
        Shape s;
        s.audio_frames = frames;
        s.audio_channels = ch;
        shapes.push_back(s);
      }
  auto f = std::make_shared<PacketFactory>();
  int ok = 0, refused = 0;
  for (const auto& s : shapes) {
    auto n = started(ctx, f);
    for (int frame = 0; frame < 2; ++frame) {
      Inputs in = make_inputs(*f, d, s, frame);
      const std::string what = describe_inputs(in);
      Call c = call_process(*n, in, ts(frame), what);
      if (error_without_message(c))
        return fail("process on " + what + " returned an error without a message: " + c.message);
      if (c.error) {
        ++refused;
        break;
      }
      auto m = outputs_problem(*n, c);
      if (!m.empty()) return fail(m + " (after process on " + what + ")");
      ++ok;
    }
  }
  return pass(std::to_string(shapes.size()) + " odd shapes (1x1, odd widths, padded strides" +
              (has_audio ? ", short audio" : "") + "): " + std::to_string(ok) +
              " call(s) well-formed, " + std::to_string(refused) + " refused with a message");
}

Verdict dataflow_bad_input(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  need_inputs(d);
  auto f = std::make_shared<PacketFactory>();
  std::vector<std::string> problems;
  int cases = 0;
  for (auto& c : bad_cases(*f, d)) {
    auto n = started(ctx, f);
    Call r = call_process(*n, c.inputs, ts(3), c.what);
    ++cases;
    if (error_without_message(r)) {
      problems.push_back(c.what + ": an error status without a message (call host->set_error before "
                                  "returning an error)");
    } else if (r.error) {
      continue;
    } else if (c.must_fail) {
      problems.push_back(c.what + ": accepted with status " + host::status_name(r.status) +
                         "; a bad input must give an error status with a message");
    } else {
      auto m = outputs_problem(*n, r);
      if (!m.empty()) problems.push_back(c.what + ": " + m);
    }
  }
  if (!problems.empty()) return fail(join(problems));
  return pass(std::to_string(cases) + " bad input(s) handled (error with a message, or no output)");
}

Verdict dataflow_steady_state_allocation(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  need_synthesizable(d);
  auto f = std::make_shared<PacketFactory>();
  auto n = started(ctx, f);
  const int warmup = 10, frames = 40;
  int frame = 0;
  uint64_t heap_calls = 0, plugin_calls = 0;
  std::string callers;
  host::PoolStats before;
  for (; frame < warmup + frames; ++frame) {
    if (frame == warmup) before = f->total_stats();
    Inputs in = make_inputs(*f, d, Shape{}, frame);
    const std::string what = "frame " + std::to_string(frame);
    const bool measured = frame >= warmup && alloc_counting_available();
    if (measured) alloc_counting_begin(ctx.library_path);
    Call c = call_process(*n, in, ts(frame), what);
    if (measured) {
      auto count = alloc_counting_end();
      heap_calls += count.total;
      plugin_calls += count.in_plugin;
      if (callers.empty()) callers = alloc_callers();
    }
    if (error_without_message(c)) return fail("process returned an error without a message: " + c.message);
    if (c.error) return skip("process refused the synthesized input: " + c.message);
    if (c.status == SACCADE_END_OF_STREAM) return skip("the source ended after " + std::to_string(frame + 1) + " frames");
  }
  const auto after = f->total_stats();
  std::vector<std::string> problems;
  if (after.live > before.live)
    problems.push_back(std::to_string(after.live - before.live) + " more packets alive after " +
                       std::to_string(frames) + " steady-state frames (" +
                       std::to_string(before.live) + " -> " + std::to_string(after.live) +
                       "): the node retains packets and never releases them");
  if (after.heap_allocations > before.heap_allocations)
    problems.push_back("the packet pools allocated " +
                       std::to_string(after.heap_allocations - before.heap_allocations) +
                       " new buffers during " + std::to_string(frames) +
                       " steady-state frames (packets are not returned)");
  std::string heap_note;
  if (!alloc_counting_available()) {
    heap_note = "heap calls not counted: this build's sanitizer replaces malloc";
  } else if (plugin_calls >= uint64_t(frames) / 2) {
    problems.push_back("the plugin's code made " + std::to_string(plugin_calls) + " heap allocations in " +
                       std::to_string(frames) +
                       " steady-state frames (first calls from " + callers +
                       "); allocate buffers once (create, start or the first frame) and reuse them");
  } else if (heap_calls > 0) {
    heap_note = std::to_string(heap_calls) + " heap allocation(s) in " + std::to_string(frames) +
                " frames (" + std::to_string(plugin_calls) + " by the plugin's own code, the rest "
                "by libraries it calls; first from " + callers + ")";
  }
  if (!problems.empty()) return fail(join(problems));
  if (!alloc_counting_available())
    return skip("packet pools steady; " + heap_note);
  if (!heap_note.empty()) return warn(heap_note);
  return pass("no pool growth, no retained packets, no heap allocation in " +
              std::to_string(frames) + " frames after warm-up");
}

// ---- determinism and threading ------------------------------------------------------------

using Trace = std::vector<std::vector<std::vector<uint8_t>>>;  // frame -> output -> bytes

// Runs a fresh instance over `frames` frames of synthesized inputs and records its outputs.
Trace trace(NodeInstance& n, PacketFactory& f, int frames, std::string& error) {
  Trace t;
  const auto& d = n.descriptor();
  for (int frame = 0; frame < frames; ++frame) {
    Inputs in = make_inputs(f, d, Shape{}, frame);
    Call c = call_process(n, in, ts(frame), "frame " + std::to_string(frame));
    if (error_without_message(c)) {
      error = "process returned an error without a message: " + c.message;
      return t;
    }
    if (c.error) {
      error = c.message;
      return t;
    }
    auto m = outputs_problem(n, c);
    if (!m.empty()) {
      error = m;
      return t;
    }
    t.emplace_back();
    for (const auto& p : c.result.outputs) t.back().push_back(content_bytes(p.get(), false));
    if (c.status == SACCADE_END_OF_STREAM) break;
  }
  return t;
}

std::string compare(const NodeInstance& n, const Trace& a, const Trace& b) {
  if (a.size() != b.size())
    return "one run gave " + std::to_string(a.size()) + " frames, the other " + std::to_string(b.size());
  for (size_t fr = 0; fr < a.size(); ++fr)
    for (size_t o = 0; o < a[fr].size() && o < b[fr].size(); ++o)
      if (a[fr][o] != b[fr][o]) {
        size_t j = 0;
        while (j < a[fr][o].size() && j < b[fr][o].size() && a[fr][o][j] == b[fr][o][j]) ++j;
        return "frame " + std::to_string(fr) + ", output '" + n.outputs()[o]->name +
               "': outputs differ (first at byte " + std::to_string(j) + " of " +
               std::to_string(a[fr][o].size()) + ")";
      }
  return "";
}

Verdict determinism(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  if (!(d.flags & SACCADE_NODE_DETERMINISTIC))
    return skip("the node is not flagged SACCADE_NODE_DETERMINISTIC");
  need_synthesizable(d);
  auto f = std::make_shared<PacketFactory>();
  std::string ea, eb;
  auto a = started(ctx, f);
  Trace ta = trace(*a, *f, 5, ea);
  a.reset();
  auto b = started(ctx, f);
  Trace tb = trace(*b, *f, 5, eb);
  if (!ea.empty() || !eb.empty()) {
    if (ea.find("without a message") != std::string::npos) return fail(ea);
    if (ea != eb) return fail("two runs on identical inputs failed differently: '" + ea + "' vs '" + eb + "'");
    return skip("process refused the synthesized input: " + ea);
  }
  auto diff = compare(*b, ta, tb);
  if (!diff.empty())
    return fail("flagged deterministic, but two fresh instances on identical inputs differ: " + diff);
  return pass(std::to_string(ta.size()) + " frames byte-identical across two fresh instances");
}

Verdict threading_concurrent_instances(Context& ctx) {
  const auto& d = descriptor_of(ctx);
  if (d.flags & SACCADE_NODE_SERIAL_INSTANCES)
    return skip("the node is flagged SACCADE_NODE_SERIAL_INSTANCES: the host never runs instances "
                "concurrently");
  need_synthesizable(d);
  const bool deterministic = d.flags & SACCADE_NODE_DETERMINISTIC;
  const int frames = 6, threads = 4, per_thread = 2;
  auto f = std::make_shared<PacketFactory>();
  std::string err;
  Trace reference;
  {
    auto n = started(ctx, f);
    reference = trace(*n, *f, frames, err);
  }
  if (!err.empty()) {
    if (err.find("without a message") != std::string::npos) return fail(err);
    return skip("process refused the synthesized input: " + err);
  }
  std::vector<std::unique_ptr<NodeInstance>> nodes;
  for (int i = 0; i < threads * per_thread; ++i) nodes.push_back(started(ctx, f));
  std::vector<std::string> problems(static_cast<size_t>(threads));
  std::vector<std::thread> pool;
  // All threads begin together: started one by one, a few frames' work would be done before the
  // next thread runs, and nothing would overlap (nor would ThreadSanitizer see a race).
  std::latch start(threads);
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      start.arrive_and_wait();
      try {
        std::vector<Trace> got(per_thread);
        for (int frame = 0; frame < frames; ++frame)
          for (int k = 0; k < per_thread; ++k) {
            auto& n = *nodes[size_t(t * per_thread + k)];
            Inputs in = make_inputs(*f, d, Shape{}, frame);
            Call c = call_process(n, in, ts(frame), "frame " + std::to_string(frame));
            if (c.error) throw CheckFailure("process failed on thread " + std::to_string(t) + ": " + c.message);
            auto m = outputs_problem(n, c);
            if (!m.empty()) throw CheckFailure(m);
            got[size_t(k)].emplace_back();
            for (const auto& p : c.result.outputs)
              got[size_t(k)].back().push_back(content_bytes(p.get(), false));
          }
        if (deterministic)
          for (const auto& g : got) {
            Trace truncated(g.begin(), g.begin() + long(std::min(g.size(), reference.size())));
            auto diff = compare(*nodes[0], reference, truncated);
            if (!diff.empty()) throw CheckFailure("thread " + std::to_string(t) + ": " + diff);
          }
      } catch (const std::exception& e) {
        problems[size_t(t)] = e.what();
      }
    });
  for (auto& th : pool) th.join();
  nodes.clear();
  for (const auto& p : problems)
    if (!p.empty())
      return fail(p + " (" + std::to_string(threads * per_thread) + " instances on " +
                  std::to_string(threads) + " threads)");
  return pass(std::to_string(threads * per_thread) + " instances on " + std::to_string(threads) +
              " threads" +
              (deterministic ? ", outputs identical to the single-threaded run"
                             : ", outputs well-formed (not deterministic: not compared)"));
}

}  // namespace

void add_node_checks(std::vector<CheckDef>& defs) {
  defs.push_back({"lifecycle.create_destroy", true, "create and destroy 50 times",
                  lifecycle_create_destroy});
  defs.push_back({"lifecycle.start_stop_reset", true, "start/stop/reset sequences",
                  lifecycle_start_stop_reset});
  defs.push_back({"lifecycle.destroy_after_error", true,
                  "after a failed process the instance still processes, stops and destroys",
                  lifecycle_destroy_after_error});
  defs.push_back({"dataflow.outputs_well_formed", true,
                  "outputs have the declared type and format, sane sizes, no NaN/Inf",
                  dataflow_outputs_well_formed});
  defs.push_back({"dataflow.inputs_unmodified", true, "process never writes into its inputs",
                  dataflow_inputs_unmodified});
  defs.push_back({"dataflow.odd_sizes", true, "1x1, odd widths, padded strides, short audio",
                  dataflow_odd_sizes});
  defs.push_back({"dataflow.bad_input", true,
                  "wrong types/formats and empty input give an error with a message",
                  dataflow_bad_input});
  defs.push_back({"dataflow.steady_state_allocation", true,
                  "no pool growth, retained packets or heap allocation after warm-up",
                  dataflow_steady_state_allocation});
  defs.push_back({"determinism", true,
                  "a deterministic node gives byte-identical outputs for identical inputs",
                  determinism});
  defs.push_back({"threading.concurrent_instances", true,
                  "instances process concurrently on 4 threads with the same outputs",
                  threading_concurrent_instances});
}

}  // namespace saccade::conformance::detail
