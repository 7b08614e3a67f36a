// The `saccade inspect ID|LIB.so [--json]` verb: shows everything a node descriptor says
// (library, ABI, identity, flags, every port with its type and formats, every param with its
// type, default, range, step, unit, labels, flags and doc), like gst-inspect. The JSON form is
// documented in docs/cli.md ("inspect --json").
#include "common.hpp"
#include "verbs.hpp"

#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>

#include <nlohmann/json.hpp>

#include <charconv>
#include <iostream>
#include <memory>

namespace saccade::cli {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

struct InspectOptions {
  std::string target;
  bool json = false;
};

std::string text(const char* s) { return s ? s : ""; }

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string version_text(const saccade_version_t& v) {
  return std::to_string(v.major) + "." + std::to_string(v.minor) + "." + std::to_string(v.patch);
}

std::vector<std::string> format_names(const saccade_port_desc_t& port) {
  std::vector<std::string> names;
  for (uint32_t i = 0; port.formats && i < port.format_count; ++i)
    names.push_back(host::pixel_format_name(port.formats[i]));
  return names;
}

bool is_image(const saccade_port_desc_t& port) {
  return port.type && std::string(port.type) == SACCADE_TYPE_IMAGE;
}

json typed_default(const saccade_param_desc_t& p) {
  if (p.flags & SACCADE_PARAM_REQUIRED) return nullptr;
  const saccade_value_t& v = p.default_value;
  switch (p.type) {
    case SACCADE_PARAM_BOOL: return v.b;
    case SACCADE_PARAM_INT: return v.i;
    case SACCADE_PARAM_FLOAT: return v.f;
    case SACCADE_PARAM_STRING:
    case SACCADE_PARAM_PATH:
    case SACCADE_PARAM_ENUM: return host::ParamValues::format(p, v);
    case SACCADE_PARAM_FLOAT_LIST: {
      json list = json::array();
      for (uint32_t i = 0; v.list && i < v.count; ++i) list.push_back(v.list[i]);
      return list;
    }
    default: return nullptr;
  }
}

json library_json(const host::Library& lib) {
  return {{"path", fs::absolute(lib.path()).lexically_normal().string()},
          {"name", text(lib.entry().library_name)},
          {"version", text(lib.entry().library_version)},
          {"abi_version", version_text(lib.entry().abi_version)}};
}

json node_json(const saccade_node_descriptor_t& d) {
  json node = {{"id", text(d.id)},
               {"name", text(d.name)},
               {"version", text(d.version)},
               {"summary", text(d.summary)},
               {"vendor", text(d.vendor)},
               {"license", text(d.license)},
               {"kind", kind_name(d.kind)},
               {"tags", json::array()},
               {"paper", d.paper ? json(d.paper) : json(nullptr)},
               {"flags",
                {{"deterministic", (d.flags & SACCADE_NODE_DETERMINISTIC) != 0},
                 {"serial_instances", (d.flags & SACCADE_NODE_SERIAL_INSTANCES) != 0},
                 {"realtime", (d.flags & SACCADE_NODE_REALTIME) != 0}}},
               {"ports", json::array()},
               {"params", json::array()}};
  for (uint32_t i = 0; i < d.tag_count; ++i) node["tags"].push_back(text(d.tags[i]));
  for (uint32_t i = 0; i < d.port_count; ++i) {
    const auto& port = *d.ports[i];
    node["ports"].push_back({{"name", text(port.name)},
                             {"direction", port.direction == SACCADE_PORT_INPUT ? "input" : "output"},
                             {"type", text(port.type)},
                             {"formats", is_image(port) ? json(format_names(port)) : json::array()},
                             {"optional", (port.flags & SACCADE_PORT_OPTIONAL) != 0},
                             {"doc", text(port.doc)}});
  }
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const auto& p = *d.params[i];
    const bool required = p.flags & SACCADE_PARAM_REQUIRED;
    json labels = json::array();
    for (uint32_t k = 0; p.type == SACCADE_PARAM_ENUM && p.enum_labels && k < p.enum_count; ++k)
      labels.push_back(text(p.enum_labels[k]));
    node["params"].push_back(
        {{"name", text(p.name)},
         {"type", host::ParamValues::type_name(p.type)},
         {"default", typed_default(p)},
         {"default_text", required ? json(nullptr) : json(host::ParamValues::format(p, p.default_value))},
         {"min", (p.flags & SACCADE_PARAM_HAS_MIN) ? json(p.min) : json(nullptr)},
         {"max", (p.flags & SACCADE_PARAM_HAS_MAX) ? json(p.max) : json(nullptr)},
         {"step", p.step},
         {"unit", text(p.unit)},
         {"enum_labels", labels},
         {"list_min_count", p.list_min_count},
         {"list_max_count", p.list_max_count},
         {"required", required},
         {"tunable", (p.flags & SACCADE_PARAM_TUNABLE) != 0},
         {"doc", text(p.doc)}});
  }
  return node;
}

// Prints "  key  value" lines aligned on a fixed column.
void field(const std::string& indent, const std::string& key, const std::string& value) {
  std::string pad = key.size() < 16 ? std::string(16 - key.size(), ' ') : " ";
  std::cout << indent << key << pad << value << "\n";
}

void print_library(const host::Library& lib) {
  std::cout << "Library\n";
  field("  ", "File", fs::absolute(lib.path()).lexically_normal().string());
  field("  ", "Name", text(lib.entry().library_name));
  field("  ", "Version", text(lib.entry().library_version));
  field("  ", "ABI", version_text(lib.entry().abi_version) + " (host " +
                         std::to_string(SACCADE_ABI_MAJOR) + "." + std::to_string(SACCADE_ABI_MINOR) +
                         "." + std::to_string(SACCADE_ABI_PATCH) + ")");
}

std::string param_line(const saccade_param_desc_t& p) {
  std::vector<std::string> parts{host::ParamValues::type_name(p.type)};
  if (p.flags & SACCADE_PARAM_REQUIRED) {
    parts.push_back("required");
  } else {
    std::string value = host::ParamValues::format(p, p.default_value);
    if (p.type == SACCADE_PARAM_STRING || p.type == SACCADE_PARAM_PATH) value = "\"" + value + "\"";
    parts.push_back("default " + value);
  }
  if (p.flags & (SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX))
    parts.push_back(std::string(p.type == SACCADE_PARAM_FLOAT_LIST ? "each in " : "range ") +
                    host::ParamValues::range_text(p));
  if (p.step > 0) parts.push_back("step " + num(p.step));
  if (p.unit && *p.unit) parts.push_back(std::string("unit ") + p.unit);
  if (p.type == SACCADE_PARAM_ENUM) {
    std::vector<std::string> labels;
    for (uint32_t k = 0; p.enum_labels && k < p.enum_count; ++k) labels.push_back(text(p.enum_labels[k]));
    parts.push_back("one of " + joined(labels, " | "));
  }
  if (p.type == SACCADE_PARAM_FLOAT_LIST) {
    if (p.list_max_count == 0)
      parts.push_back("at least " + std::to_string(p.list_min_count) + " elements");
    else
      parts.push_back(std::to_string(p.list_min_count) + " to " + std::to_string(p.list_max_count) +
                      " elements");
  }
  if (p.flags & SACCADE_PARAM_TUNABLE) parts.push_back("tunable");
  return joined(parts, ", ");
}

void print_ports(const saccade_node_descriptor_t& d, int32_t direction, const char* title) {
  std::vector<const saccade_port_desc_t*> ports;
  for (uint32_t i = 0; i < d.port_count; ++i)
    if (d.ports[i]->direction == direction) ports.push_back(d.ports[i]);
  std::cout << "  " << title << ":";
  if (ports.empty()) std::cout << " none";
  std::cout << "\n";
  for (const auto* port : ports) {
    std::vector<std::string> parts{text(port->type)};
    if (is_image(*port)) {
      auto names = format_names(*port);
      parts.push_back(names.empty() ? "any format" : "formats " + joined(names, " "));
    }
    if (port->flags & SACCADE_PORT_OPTIONAL) parts.push_back("optional");
    field("    ", text(port->name), joined(parts, ", "));
    if (port->doc && *port->doc) field("    ", "", port->doc);
  }
}

void print_node(const saccade_node_descriptor_t& d) {
  std::cout << "\nNode " << text(d.id) << "\n";
  field("  ", "Name", text(d.name));
  field("  ", "Version", text(d.version));
  field("  ", "Summary", text(d.summary));
  field("  ", "Vendor", text(d.vendor));
  field("  ", "License", text(d.license));
  field("  ", "Kind", kind_name(d.kind));
  std::vector<std::string> tags;
  for (uint32_t i = 0; i < d.tag_count; ++i) tags.push_back(text(d.tags[i]));
  field("  ", "Tags", tags.empty() ? "none" : joined(tags, ", "));
  field("  ", "Paper", d.paper && *d.paper ? d.paper : "none");
  auto yes_no = [](bool b) { return b ? "yes" : "no"; };
  field("  ", "Deterministic", yes_no(d.flags & SACCADE_NODE_DETERMINISTIC));
  field("  ", "Serial", std::string(yes_no(d.flags & SACCADE_NODE_SERIAL_INSTANCES)) +
                            (d.flags & SACCADE_NODE_SERIAL_INSTANCES
                                 ? " (instances never run concurrently)"
                                 : " (instances may run concurrently)"));
  field("  ", "Realtime", yes_no(d.flags & SACCADE_NODE_REALTIME));
  std::cout << "\n";
  print_ports(d, SACCADE_PORT_INPUT, "Inputs");
  print_ports(d, SACCADE_PORT_OUTPUT, "Outputs");
  std::cout << "\n  Params:";
  if (d.param_count == 0) std::cout << " none";
  std::cout << "\n";
  for (uint32_t i = 0; i < d.param_count; ++i) {
    const auto& p = *d.params[i];
    field("    ", text(p.name), param_line(p));
    if (p.doc && *p.doc) field("    ", "", p.doc);
  }
}

void run_inspect(const InspectOptions& options) {
  Resolved r = resolve_nodes(options.target);
  const host::Library& lib = *r.nodes.front()->library;
  if (options.json) {
    json out = {{"format", "saccade.inspect/1"}, {"library", library_json(lib)}, {"nodes", json::array()}};
    for (const auto& n : r.nodes) out["nodes"].push_back(node_json(*n->descriptor));
    std::cout << out.dump(2) << "\n";
    return;
  }
  print_library(lib);
  for (const auto& n : r.nodes) print_node(*n->descriptor);
}

}  // namespace

void add_inspect_verb(CLI::App& app) {
  auto options = std::make_shared<InspectOptions>();
  CLI::App* verb = app.add_subcommand(
      "inspect", "Show everything a node declares: library, ABI, identity, flags, ports, params");
  verb->add_option("plugin", options->target,
                   "A node id (e.g. saccade.image.temporal_blend), a library file (every node in "
                   "it) or LIB.so:ID")
      ->required()
      ->type_name("ID|LIB.so");
  verb->add_flag("--json", options->json, "Print JSON (format saccade.inspect/1, see docs/cli.md)");
  verb->callback([options] { run_inspect(*options); });
}

}  // namespace saccade::cli
