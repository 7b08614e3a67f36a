// The `saccade node` verb: runs one node on files. Params are checked against the descriptor,
// inputs are read with the host's file codecs (io.hpp), the node goes through
// create/start/process/stop, and its outputs are written, format by extension. Several files
// for one input make a sequence: process runs once per frame.
#include "common.hpp"
#include "verbs.hpp"

#include <saccade/host/io.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>

#include <glob.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace saccade::cli {
namespace {

namespace fs = std::filesystem;
using host::ParamValues;

struct NodeOptions {
  std::string node;       // ID or LIB.so
  std::string node_id;    // --node
  std::vector<std::string> params;   // k=v
  std::vector<std::string> inputs;   // port=FILE
  std::vector<std::string> outputs;  // port=FILE
  int64_t frames = 0;     // with frames_given; else as many as the inputs have (1 without)
  bool frames_given = false;
  double fps = 30.0;
  bool pcd_ascii = false;
  bool quiet = false;
};

// Input pools live far above the ones NodeInstance gives its outputs.
constexpr uint64_t kInputPoolBase = uint64_t(1) << 62;

std::pair<std::string, std::string> split_assignment(const std::string& arg, const char* option,
                                                     const char* what) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(std::string(option) + " '" + arg + "': expected " + what);
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

std::string port_summary(const saccade_port_desc_t& p) {
  std::string s = std::string(p.name) + " (" + p.type;
  if (p.type && std::string(p.type) == SACCADE_TYPE_IMAGE && p.format_count) {
    s += ":";
    for (uint32_t k = 0; k < p.format_count; ++k)
      s += std::string(k ? "," : " ") + host::pixel_format_name(p.formats[k]);
  }
  if (p.direction == SACCADE_PORT_INPUT && (p.flags & SACCADE_PORT_OPTIONAL)) s += ", optional";
  return s + ")";
}

std::string port_list(const std::vector<const saccade_port_desc_t*>& ports) {
  if (ports.empty()) return "none";
  std::string s;
  for (const auto* p : ports) s += (s.empty() ? "" : ", ") + port_summary(*p);
  return s;
}

struct Ports {
  std::vector<const saccade_port_desc_t*> inputs, outputs;
};

Ports ports_of(const saccade_node_descriptor_t& d) {
  Ports p;
  for (uint32_t i = 0; i < d.port_count; ++i) {
    const saccade_port_desc_t* port = d.ports[i];
    (port->direction == SACCADE_PORT_INPUT ? p.inputs : p.outputs).push_back(port);
  }
  return p;
}

// Index of port `name` among `ports`, or an Error with a did-you-mean and the list of ports.
size_t find_port(const std::string& name, const std::vector<const saccade_port_desc_t*>& ports,
                 const std::vector<const saccade_port_desc_t*>& other_direction,
                 const saccade_node_descriptor_t& d, bool input) {
  for (size_t i = 0; i < ports.size(); ++i)
    if (name == ports[i]->name) return i;
  const char* kind = input ? "input" : "output";
  for (const auto* p : other_direction)
    if (name == p->name)
      throw Error(std::string("'") + name + "' is an " + (input ? "output" : "input") +
                  " port of " + d.id + "; use " + (input ? "--output " : "--input ") + name +
                  "=FILE");
  std::string best;
  size_t best_distance = SIZE_MAX;
  for (const auto* p : ports) {
    const size_t dist = host::edit_distance(name, p->name);
    if (dist < best_distance) best_distance = dist, best = p->name;
  }
  std::string message = std::string("unknown ") + kind + " port '" + name + "' of " + d.id;
  if (!best.empty() && best_distance <= std::max<size_t>(2, name.size() / 3))
    message += " (did you mean '" + best + "'?)";
  message += std::string("; its ") + kind + "s: " + port_list(ports);
  throw Error(message);
}

// Expands a FILE argument: a pattern with * ? [ is globbed (sorted), anything else is kept.
std::vector<fs::path> expand(const std::string& pattern, const std::string& port) {
  if (pattern.empty()) throw Error("--input " + port + "=: no file given");
  if (pattern.find_first_of("*?[") == std::string::npos) return {fs::path(pattern)};
  glob_t g{};
  const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
  std::vector<fs::path> files;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) files.emplace_back(g.gl_pathv[i]);
  ::globfree(&g);
  if (files.empty()) throw Error("--input " + port + "=" + pattern + ": no file matches");
  return files;  // glob sorts by default
}

// out.png -> out_0007.png when there are several frames.
fs::path frame_path(const fs::path& path, int64_t frame, int64_t frames) {
  if (frames <= 1) return path;
  const size_t width = std::max<size_t>(4, std::to_string(frames - 1).size());
  std::string index = std::to_string(frame);
  index.insert(0, width - std::min(width, index.size()), '0');
  fs::path out = path;
  out.replace_filename(path.stem().string() + "_" + index + path.extension().string());
  return out;
}

std::string describe_packet(const host::PacketRef& p) {
  if (auto* i = p.image())
    return std::string(host::pixel_format_name(i->format)) + " " + std::to_string(i->width) + "x" +
           std::to_string(i->height);
  if (auto* a = p.audio())
    return std::to_string(a->channels) + " ch, " + std::to_string(a->frames) + " frames at " +
           std::to_string(a->sample_rate) + " Hz";
  if (auto* c = p.points())
    return std::to_string(c->count) + " points (" + std::to_string(c->width) + "x" +
           std::to_string(c->height) + ")";
  if (auto* o = p.objects()) return std::to_string(o->count) + " objects";
  if (auto* v = p.vector()) return std::to_string(v->count) + " values";
  if (auto* t = p.text()) return std::to_string(t->length) + " bytes of text";
  if (auto* b = p.blob()) return std::to_string(b->size) + " bytes";
  return "";
}

std::shared_ptr<const host::NodeInfo> pick_node(const NodeOptions& o) {
  const Resolved r = resolve_nodes(o.node);
  std::string ids;
  for (const auto& n : r.nodes) {
    if (o.node_id.empty() ? r.nodes.size() == 1 : o.node_id == n->descriptor->id) return n;
    ids += (ids.empty() ? "" : ", ") + std::string(n->descriptor->id);
  }
  if (o.node_id.empty())
    throw Error(o.node + " provides " + std::to_string(r.nodes.size()) + " nodes (" + ids +
                "); choose one with --node ID");
  throw Error("--node " + o.node_id + ": " + o.node + " has no such node; it has " + ids);
}

void run_node(const NodeOptions& o) {
  const std::shared_ptr<const host::NodeInfo> info = pick_node(o);
  const saccade_node_descriptor_t& d = *info->descriptor;
  const Ports ports = ports_of(d);

  // Params.
  ParamValues values(d);
  for (const std::string& arg : o.params) {
    const auto [name, text] = split_assignment(arg, "--param", "NAME=VALUE");
    const std::string problem = values.set(name, text);
    if (!problem.empty()) throw Error(std::string(d.id) + ": " + problem);
  }
  const auto missing = values.missing_required();
  if (!missing.empty())
    throw Error(std::string(d.id) + ": missing required param '" + missing.front() +
                "' (give it with --param " + missing.front() + "=VALUE)");
  values.resolve_paths(fs::current_path());

  // Inputs: files per input port, in the order given.
  std::vector<std::vector<fs::path>> input_files(ports.inputs.size());
  for (const std::string& arg : o.inputs) {
    const auto [name, file] = split_assignment(arg, "--input", "PORT=FILE");
    const size_t i = find_port(name, ports.inputs, ports.outputs, d, true);
    for (fs::path& f : expand(file, name)) {
      if (!host::can_read(ports.inputs[i]->type, f))
        throw Error("--input " + name + "=" + f.string() + ": port '" + name + "' takes " +
                    ports.inputs[i]->type + "; " + f.extension().string() +
                    " files cannot be read as that (see 'saccade node --help' for formats)");
      std::error_code ec;
      if (!fs::is_regular_file(f, ec)) throw Error(f.string() + ": no such file");
      input_files[i].push_back(std::move(f));
    }
  }
  for (size_t i = 0; i < ports.inputs.size(); ++i)
    if (input_files[i].empty() && !(ports.inputs[i]->flags & SACCADE_PORT_OPTIONAL))
      throw Error(std::string(d.id) + ": missing required input '" + ports.inputs[i]->name +
                  "' (" + ports.inputs[i]->type + "); give it with --input " +
                  ports.inputs[i]->name + "=FILE");

  // Outputs.
  std::vector<fs::path> output_files(ports.outputs.size());
  std::set<fs::path> output_paths;
  for (const std::string& arg : o.outputs) {
    const auto [name, file] = split_assignment(arg, "--output", "PORT=FILE");
    const size_t i = find_port(name, ports.outputs, ports.inputs, d, false);
    if (!output_files[i].empty()) throw Error("--output " + name + " is given twice");
    if (file.empty()) throw Error("--output " + name + "=: no file given");
    if (!host::can_write(ports.outputs[i]->type, file))
      throw Error("--output " + name + "=" + file + ": port '" + name + "' gives " +
                  ports.outputs[i]->type + "; " + fs::path(file).extension().string() +
                  " files cannot hold that (see 'saccade node --help' for formats)");
    // An image port whose every declared format the file cannot hold fails now, not after
    // the run.
    const saccade_port_desc_t& out = *ports.outputs[i];
    if (std::string(out.type) == SACCADE_TYPE_IMAGE && out.format_count > 0) {
      std::string problem;
      for (uint32_t k = 0; k < out.format_count; ++k) {
        problem = host::image_write_problem(out.formats[k], file);
        if (problem.empty()) break;
      }
      if (!problem.empty()) {
        std::string formats;
        for (uint32_t k = 0; k < out.format_count; ++k)
          formats += (k ? ", " : "") + std::string(host::pixel_format_name(out.formats[k]));
        throw Error("--output " + name + "=" + file + ": port '" + name + "' gives " + formats +
                    " images; " + problem);
      }
    }
    if (!output_paths.insert(fs::path(file).lexically_normal()).second)
      throw Error("--output " + name + "=" + file + ": the same file is given to another output");
    output_files[i] = file;
  }

  // Frames: inputs with several files must agree; an input with one file is reused.
  int64_t sequence = 0;
  std::string sequence_port;
  for (size_t i = 0; i < ports.inputs.size(); ++i) {
    const int64_t n = static_cast<int64_t>(input_files[i].size());
    if (n <= 1) continue;
    if (sequence && n != sequence)
      throw Error("inputs have different numbers of files: '" + sequence_port + "' has " +
                  std::to_string(sequence) + ", '" + ports.inputs[i]->name + "' has " +
                  std::to_string(n) + " (an input with one file is reused every frame)");
    sequence = n;
    sequence_port = ports.inputs[i]->name;
  }
  if (o.frames_given && o.frames < 1)
    throw Error("--frames " + std::to_string(o.frames) + ": must be at least 1");
  if (!(o.fps > 0)) throw Error("--fps " + std::to_string(o.fps) + ": must be positive");
  int64_t frames = sequence ? sequence : 1;
  if (o.frames_given) {
    if (sequence && o.frames > sequence)
      throw Error("--frames " + std::to_string(o.frames) + ": input '" + sequence_port +
                  "' has only " + std::to_string(sequence) + " files");
    frames = o.frames;
  }

  if (o.outputs.empty() && !ports.outputs.empty() && !o.quiet)
    warn(std::string("no --output given; the node's outputs are: ") + port_list(ports.outputs));

  auto packets = std::make_shared<host::PacketFactory>();
  host::InstanceOptions options;
  options.name = d.id;
  options.base_dir = fs::current_path().string();
  host::NodeInstance node(info, values.c_values(), packets, options);
  node.start();

  std::vector<bool> produced(ports.outputs.size(), false);
  const double period_ns = 1e9 / o.fps;
  for (int64_t frame = 0; frame < frames; ++frame) {
    const int64_t t = static_cast<int64_t>(static_cast<double>(frame) * period_ns);
    std::vector<std::vector<host::PacketRef>> inputs(ports.inputs.size());
    for (size_t i = 0; i < ports.inputs.size(); ++i) {
      if (input_files[i].empty()) continue;
      // Re-read every frame: a node may have retained last frame's packet.
      const fs::path& file = input_files[i].size() == 1 ? input_files[i][0] : input_files[i][frame];
      host::PacketRef p = host::read_packet(*packets, kInputPoolBase + i, *ports.inputs[i], file);
      p->timestamp_ns = t;
      p->seq = static_cast<uint64_t>(frame);
      inputs[i].push_back(std::move(p));
    }
    const host::NodeInstance::Result result = node.process(inputs, t);
    if (result.status == SACCADE_END_OF_STREAM) {
      if (!o.quiet && frame + 1 < frames)
        warn(std::string(d.id) + " reported end of stream after " + std::to_string(frame + 1) +
             " of " + std::to_string(frames) + " frames");
      frames = frame + 1;
    }
    for (size_t k = 0; k < result.outputs.size() && k < output_files.size(); ++k) {
      if (!result.outputs[k] || output_files[k].empty()) continue;
      const fs::path path = frame_path(output_files[k], frame, frames);
      host::WriteOptions write_options;
      write_options.pcd_ascii = o.pcd_ascii;
      host::write_packet(*result.outputs[k].get(), path, write_options);
      produced[k] = true;
      if (!o.quiet)
        std::printf("%s: %s %s\n", path.string().c_str(), ports.outputs[k]->name,
                    describe_packet(result.outputs[k]).c_str());
    }
    if (result.status == SACCADE_END_OF_STREAM) break;
  }
  node.stop();
  std::fflush(stdout);
  for (size_t k = 0; k < output_files.size(); ++k)
    if (!output_files[k].empty() && !produced[k])
      warn("output '" + std::string(ports.outputs[k]->name) + "' produced nothing; " +
           output_files[k].string() + " was not written");
}

std::string formats_table() {
  std::string s;
  for (const host::FileFormat& f : host::file_formats())
    s += std::string("  ") + f.type + std::string(17 - std::min<size_t>(16, std::strlen(f.type)), ' ') +
         f.extensions + "\n" + std::string(19, ' ') + f.notes + "\n";
  return s;
}

}  // namespace

void add_node_verb(CLI::App& app) {
  auto opts = std::make_shared<NodeOptions>();
  CLI::App* cmd = app.add_subcommand("node", "Run one node on files");
  cmd->add_option("node", opts->node, "Node id, or a plugin library file (LIB.so)")->required();
  cmd->add_option("--node", opts->node_id, "Which node of LIB.so, when it has several");
  cmd->add_option("-p,--param", opts->params, "Param value NAME=VALUE (repeatable)")
      ->allow_extra_args(false);
  cmd->add_option("-i,--input", opts->inputs,
                  "Input file PORT=FILE (repeatable; several files for one port, or a quoted "
                  "glob such as 'frames/*.png', make a sequence)")
      ->allow_extra_args(false);
  cmd->add_option("-o,--output", opts->outputs,
                  "Output file PORT=FILE (repeatable); with several frames a frame index is "
                  "inserted before the extension: out.png -> out_0000.png, out_0001.png, ...")
      ->allow_extra_args(false);
  CLI::Option* frames = cmd->add_option("--frames", opts->frames,
                  "Number of process calls (default: the number of files of the inputs, 1 "
                  "without inputs; with only single-file inputs, the files are reused)");
  cmd->add_option("--fps", opts->fps,
                  "Frame rate giving the timestamps of the frames (frame k at k/fps s)")
      ->capture_default_str();
  cmd->add_flag("--pcd-ascii", opts->pcd_ascii, "Write PCD outputs as DATA ascii (default binary)");
  cmd->add_flag("-q,--quiet", opts->quiet, "Do not list the files written");
  cmd->footer(
      "Runs create, start, process (once per frame), stop on one node. Params are checked "
      "against the node's descriptor (see 'saccade inspect ID'); relative path params resolve "
      "against the current directory. Every required input must be given; each --output file "
      "is written in the format its extension names. An input given several files is a "
      "sequence: all sequences must have the same length, and an input with one file is reused "
      "every frame.\n\n"
      "Examples:\n"
      "  saccade node saccade.image.threshold --param mode=fixed --param value=128 \\\n"
      "      --input image=photo.png --output thresholded=mask.png\n"
      "  saccade node saccade.image.temporal_blend --param alpha=0.5 \\\n"
      "      --input 'image=frames/*.png' --output reference=ref.tiff   # ref_0000.tiff ...\n"
      "  saccade node ./libmy_plugins.so --node org.example.edges --input image=a.jpg "
      "--output edges=e.png\n\n"
      "File formats (chosen by extension):\n" +
      formats_table() +
      "  An image port gets the first of the listed pixel formats that it accepts; a file whose "
      "bit depth the port does not accept is refused (nothing is rescaled).");
  cmd->callback([opts, frames] {
    opts->frames_given = frames->count() > 0;
    run_node(*opts);
  });
}

}  // namespace saccade::cli
