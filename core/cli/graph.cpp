// The `saccade graph` verb: loads and checks a graph config, then prints it as Graphviz dot on
// stdout (`saccade graph g.yaml | dot -Tsvg > g.svg`). Nodes are records with their input
// ports on the left and output ports on the right; edges go port to port, labelled with the
// port type and the input's sync policy, delay and queue; delayed (feedback) edges are dashed.
#include "check.hpp"

#include "common.hpp"
#include "verbs.hpp"

#include <saccade/host/runtime.hpp>

#include <iostream>
#include <memory>
#include <sstream>

namespace saccade::cli {

namespace {

struct GraphOptions {
  std::string config;
  std::vector<std::string> sets;
};

// A double-quoted dot string. Backslashes pass through: in labels they are dot's own escapes
// (\n, record escapes); names and ids cannot contain them.
std::string dot_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '\\';
    out += c;
  }
  return out + "\"";
}

// Text inside a record label field: the record syntax characters are escaped.
std::string field(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("{}|<>\"\\ ").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string ports_field(const saccade_node_descriptor_t& d, int32_t direction) {
  std::string out;
  for (uint32_t i = 0; i < d.port_count; ++i) {
    const saccade_port_desc_t& p = *d.ports[i];
    if (p.direction != direction) continue;
    std::string text = p.name;
    if (direction == SACCADE_PORT_INPUT && (p.flags & SACCADE_PORT_OPTIONAL)) text += " (optional)";
    out += (out.empty() ? "" : "|") + std::string("<") +
           (direction == SACCADE_PORT_INPUT ? "in_" : "out_") + p.name + "> " + field(text);
  }
  return out;
}

const saccade_port_desc_t* port(const host::NodeSpec& n, const std::string& name,
                                int32_t direction) {
  const auto& d = *n.info->descriptor;
  for (uint32_t i = 0; i < d.port_count; ++i)
    if (d.ports[i]->direction == direction && name == d.ports[i]->name) return d.ports[i];
  return nullptr;
}

std::string edge_label(const host::GraphSpec& g, const host::EdgeSpec& e) {
  const host::NodeSpec& producer = *g.node(e.from_node);
  const saccade_port_desc_t* out = port(producer, e.from_port, SACCADE_PORT_OUTPUT);
  std::string label = out && out->type ? out->type : "";
  if (out && out->type && std::string(out->type) == SACCADE_TYPE_IMAGE && out->format_count > 0) {
    label += " ";
    for (uint32_t k = 0; k < out->format_count; ++k)
      label += std::string(k ? "," : "") + host::pixel_format_name(out->formats[k]);
  }
  std::string how;
  if (host::trigger_of(g, *g.node(e.to_node)) == e.to_port) {
    how = "trigger";
  } else if (e.sync == host::SyncPolicy::exact) {
    how = "exact";
  } else if (e.sync == host::SyncPolicy::window) {
    how = "window " + number(e.span_ms) + " ms";
  } else {
    how = "latest";
    if (e.max_age_ms) how += ", max age " + number(*e.max_age_ms) + " ms";
  }
  if (e.delay > 0) how += ", delay " + std::to_string(e.delay);
  if (g.mode == host::Mode::live) how += ", queue " + std::to_string(e.queue);
  return label + "\\n" + how;
}

void run_graph(const GraphOptions& opts) {
  const host::LoadedConfig loaded = load_checked_config(opts.config, opts.sets);
  const host::GraphSpec& g = loaded.graph;
  std::ostringstream dot;
  dot << "digraph " << dot_string(g.name) << " {\n"
      << "  rankdir=LR;\n"
      << "  node [shape=record, fontname=\"Helvetica\", fontsize=10];\n"
      << "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  for (const auto& n : g.nodes) {
    const auto& d = *n.info->descriptor;
    const std::string inputs = ports_field(d, SACCADE_PORT_INPUT);
    const std::string outputs = ports_field(d, SACCADE_PORT_OUTPUT);
    // Under rankdir=LR the outer braces lay the three parts out left to right and the inner
    // ones stack the ports vertically.
    std::string label = "{";
    if (!inputs.empty()) label += "{" + inputs + "}|";
    label += field(n.name) + "\\n" + field(n.plugin);
    if (!outputs.empty()) label += "|{" + outputs + "}";
    label += "}";
    dot << "  " << dot_string(n.name) << " [label=" << dot_string(label) << "];\n";
  }
  for (const auto& e : g.edges) {
    dot << "  " << dot_string(e.from_node) << ":" << dot_string("out_" + e.from_port) << ":e -> "
        << dot_string(e.to_node) << ":" << dot_string("in_" + e.to_port) << ":w [label="
        << dot_string(edge_label(g, e)) << (e.delay > 0 ? ", style=dashed, constraint=false" : "")
        << "];\n";
  }
  dot << "}\n";
  std::cout << dot.str();
}

}  // namespace

void add_graph_verb(CLI::App& app) {
  auto opts = std::make_shared<GraphOptions>();
  CLI::App* cmd = app.add_subcommand(
      "graph", "Print a checked graph config as Graphviz dot (ports, types, sync policies)");
  cmd->add_option("config", opts->config, "The graph config (YAML)")->required();
  cmd->add_option("--set", opts->sets, "Override a param: NODE.PARAM=VALUE (repeatable)")
      ->type_name("NODE.PARAM=VALUE")
      ->allow_extra_args(false);
  cmd->callback([opts] { run_graph(*opts); });
}

}  // namespace saccade::cli
