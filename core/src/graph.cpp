// The graph spec's helpers and its structural check: edges name existing nodes and ports of the
// right direction, port types match, image formats overlap, every required input is connected
// exactly once, triggers are connected inputs, sync options fit their policy, and every cycle
// has an edge with a delay. Each problem is reported with the place in the config it came from.
#include "graph_check.hpp"

#include <saccade/host/runtime.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <functional>
#include <map>
#include <set>

namespace saccade::host {

std::string SourceLocation::prefix() const {
  if (line <= 0) return file.empty() ? "" : file + ": ";
  std::string out = file.empty() ? "line " : file + ":";
  out += std::to_string(line);
  if (column > 0) out += ":" + std::to_string(column);
  return out + ": ";
}

namespace {

std::string join_messages(const std::vector<Diagnostic>& problems) {
  std::string out;
  for (const auto& p : problems) {
    if (!out.empty()) out += '\n';  // appended piecewise: GCC 12 warns (-Wrestrict) otherwise
    out += p.str();
  }
  if (out.empty()) out = "invalid config";
  return out;
}

}  // namespace

ConfigError::ConfigError(std::vector<Diagnostic> problems)
    : std::runtime_error(join_messages(problems)), problems_(std::move(problems)) {}

const NodeSpec* GraphSpec::node(const std::string& wanted) const {
  for (const auto& n : nodes)
    if (n.name == wanted) return &n;
  return nullptr;
}

namespace {

const SourceLocation& or_else(const SourceLocation& preferred, const SourceLocation& fallback) {
  return preferred.line > 0 ? preferred : fallback;
}

std::vector<const saccade_port_desc_t*> ports(const NodeSpec& n, int32_t direction) {
  std::vector<const saccade_port_desc_t*> out;
  if (!n.info || !n.info->descriptor) return out;
  const auto& d = *n.info->descriptor;
  for (uint32_t i = 0; i < d.port_count; ++i)
    if (d.ports[i]->direction == direction) out.push_back(d.ports[i]);
  return out;
}

const saccade_port_desc_t* find_port(const NodeSpec& n, const std::string& name,
                                     int32_t direction) {
  for (const auto* p : ports(n, direction))
    if (p->name && name == p->name) return p;
  return nullptr;
}

std::vector<std::string> port_names(const NodeSpec& n, int32_t direction) {
  std::vector<std::string> out;
  for (const auto* p : ports(n, direction)) out.push_back(p->name ? p->name : "");
  return out;
}

std::string name_list(const std::vector<std::string>& names) {
  if (names.empty()) return "none";
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string formats_text(const saccade_port_desc_t& p) {
  std::string out;
  for (uint32_t k = 0; k < p.format_count; ++k)
    out += std::string(k ? ", " : "") + pixel_format_name(p.formats[k]);
  return out;
}

bool is_image(const saccade_port_desc_t& p) {
  return p.type && std::string(p.type) == SACCADE_TYPE_IMAGE;
}

// What an unknown port name should have been, including the case of the wrong direction.
std::string unknown_port(const NodeSpec& n, const std::string& port, int32_t wanted) {
  const bool want_input = wanted == SACCADE_PORT_INPUT;
  const std::string kind = want_input ? "input" : "output";
  std::string message = "node '" + n.name + "' (" + n.plugin + ") has no " + kind + " port '" +
                        port + "'";
  const int32_t other = want_input ? SACCADE_PORT_OUTPUT : SACCADE_PORT_INPUT;
  if (find_port(n, port, other))
    return message + "; '" + port + "' is an " + (want_input ? "output" : "input") + "; " +
           kind + "s are: " + name_list(port_names(n, wanted));
  const auto names = port_names(n, wanted);
  const std::string hint = detail::did_you_mean(port, names);
  if (!hint.empty()) return message + hint;
  return message + "; " + kind + "s are: " + name_list(names);
}

// Stepped like a source: a node of kind source, one whose every connected input comes through a
// delayed edge (a device steered by feedback), or a node flagged SACCADE_NODE_STEPPED with no
// input connected without delay. Such a node has no trigger.
bool stepped(const GraphSpec& graph, const NodeSpec& node) {
  const saccade_node_descriptor_t* d = node.info ? node.info->descriptor : nullptr;
  if (d && d->kind == SACCADE_KIND_SOURCE) return true;
  bool delayed = false, undelayed = false;
  for (const auto& e : graph.edges)
    if (e.to_node == node.name) (e.delay == 0 ? undelayed : delayed) = true;
  if (d && (d->flags & SACCADE_NODE_STEPPED)) return !undelayed;
  return delayed && !undelayed;
}

const EdgeSpec* edge_into(const GraphSpec& graph, const std::string& node, const std::string& port) {
  for (const auto& e : graph.edges)
    if (e.to_node == node && e.to_port == port) return &e;
  return nullptr;
}

}  // namespace

std::string trigger_of(const GraphSpec& graph, const NodeSpec& node) {
  if (stepped(graph, node)) return "";
  if (!node.trigger.empty()) return node.trigger;
  const auto inputs = ports(node, SACCADE_PORT_INPUT);
  for (int pass = 0; pass < 2; ++pass)
    for (const auto* p : inputs) {
      const EdgeSpec* e = edge_into(graph, node.name, p->name);
      if (e && e->delay == 0 && (pass == 1 || !(p->flags & SACCADE_PORT_OPTIONAL))) return p->name;
    }
  return "";
}

namespace detail {

std::string closest(const std::string& word, const std::vector<std::string>& candidates) {
  const auto lower = [](std::string t) {
    for (char& c : t) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return t;
  };
  const std::string lowered = lower(word);
  std::string best, extended;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1, extensions = 0;
  for (const auto& c : candidates) {
    if (c == word) continue;
    const std::string candidate = lower(c);
    const size_t d = edit_distance(lowered, candidate);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
    if (lowered.size() >= 3 && candidate.size() > lowered.size() &&
        candidate.compare(0, lowered.size(), lowered) == 0) {
      extended = c;
      ++extensions;
    }
  }
  // A word cut short ("satur" for "saturate") is farther than the typo bound, yet as plain.
  if (best.empty() && extensions == 1) return extended;
  return best;
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = closest(word, candidates);
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::vector<Diagnostic> check_graph_impl(const GraphSpec& graph, bool report_unbound) {
  std::vector<Diagnostic> out;
  auto report = [&](const SourceLocation& where, std::string message) {
    out.push_back({where, std::move(message)});
  };

  // Nodes: unique names, bound to a plugin.
  std::map<std::string, const NodeSpec*> by_name;
  std::vector<std::string> node_names;
  for (const auto& n : graph.nodes) {
    if (!by_name.emplace(n.name, &n).second) {
      report(n.where, "duplicate node name '" + n.name + "'");
      continue;
    }
    node_names.push_back(n.name);
    if (!n.info && report_unbound)
      report(or_else(n.plugin_where, n.where),
             "node '" + n.name + "' has no plugin info for '" + n.plugin + "'");
  }
  auto bound = [](const NodeSpec* n) { return n && n->info && n->info->descriptor; };

  // Edges: endpoints exist, directions right, types and formats compatible, one per input.
  std::map<std::pair<std::string, std::string>, const EdgeSpec*> into;
  for (const auto& e : graph.edges) {
    const SourceLocation& to_loc = or_else(e.to_where, e.where);
    const auto consumer_it = by_name.find(e.to_node);
    const auto producer_it = by_name.find(e.from_node);
    const NodeSpec* consumer = consumer_it == by_name.end() ? nullptr : consumer_it->second;
    const NodeSpec* producer = producer_it == by_name.end() ? nullptr : producer_it->second;
    if (!consumer) {
      report(to_loc, "edge into unknown node '" + e.to_node + "'" +
                         did_you_mean(e.to_node, node_names));
      continue;
    }
    const saccade_port_desc_t* in = nullptr;
    if (bound(consumer)) {
      in = find_port(*consumer, e.to_port, SACCADE_PORT_INPUT);
      if (!in) report(to_loc, unknown_port(*consumer, e.to_port, SACCADE_PORT_INPUT));
    }
    if (in && !into.emplace(std::make_pair(e.to_node, e.to_port), &e).second)
      report(to_loc, "input '" + e.to_node + "." + e.to_port + "' has more than one edge");

    const saccade_port_desc_t* outp = nullptr;
    if (!producer) {
      report(e.where, "unknown node '" + e.from_node + "' in '" + e.from_node + "." +
                          e.from_port + "'" + did_you_mean(e.from_node, node_names));
    } else if (bound(producer)) {
      outp = find_port(*producer, e.from_port, SACCADE_PORT_OUTPUT);
      if (!outp) report(e.where, unknown_port(*producer, e.from_port, SACCADE_PORT_OUTPUT));
    }

    if (in && outp) {
      const std::string from = e.from_node + "." + e.from_port;
      const std::string to = e.to_node + "." + e.to_port;
      const std::string out_type = outp->type ? outp->type : "";
      const std::string in_type = in->type ? in->type : "";
      if (out_type != in_type) {
        report(e.where, "type mismatch: " + from + " gives " + out_type + " but " + to +
                            " takes " + in_type);
      } else if (is_image(*in) && in->format_count > 0 && outp->format_count > 0) {
        bool overlap = false;
        for (uint32_t a = 0; a < outp->format_count && !overlap; ++a)
          for (uint32_t b = 0; b < in->format_count && !overlap; ++b)
            overlap = outp->formats[a] == in->formats[b];
        if (!overlap)
          report(e.where, "format mismatch: " + from + " gives " + formats_text(*outp) +
                              " but " + to + " accepts " + formats_text(*in));
      }
    }

    // Sync options (the config loader refuses these with their own positions first).
    if (e.sync != SyncPolicy::latest && e.max_age_ms)
      report(e.where, "max_age_ms applies only to sync: latest");
    if (e.max_age_ms && !(*e.max_age_ms > 0 && std::isfinite(*e.max_age_ms)))
      report(e.where, "max_age_ms must be a positive number of milliseconds");
    if (e.sync == SyncPolicy::window && !(e.span_ms > 0 && std::isfinite(e.span_ms)))
      report(e.where, "sync: window needs a positive span_ms");
    if (e.sync != SyncPolicy::window && e.span_ms != 0)
      report(e.where, "span_ms applies only to sync: window");
    if (e.delay < 0 || e.delay > 1) report(e.where, "delay must be 0 or 1");
    if (e.queue < 1) report(e.where, "queue must be at least 1");
  }

  // Per node: required inputs connected, a trigger that can fire it (the runner's rules, see
  // docs/scheduling.md).
  for (const auto& n : graph.nodes) {
    if (by_name.at(n.name) != &n || !bound(&n)) continue;
    bool missing_required = false;
    for (const auto* p : ports(n, SACCADE_PORT_INPUT)) {
      if ((p->flags & SACCADE_PORT_OPTIONAL) || into.count({n.name, p->name})) continue;
      missing_required = true;
      report(n.where, "node '" + n.name + "' (" + n.plugin + "): required input '" + p->name +
                          "' (" + (p->type ? p->type : "") + ") is not connected");
    }
    const SourceLocation& trigger_loc = or_else(n.trigger_where, n.where);
    const std::string who = "node '" + n.name + "' (" + n.plugin + ")";
    if (stepped(graph, n)) {
      // The runner steps it like a source: nothing fires it, and its inputs may stay empty.
      const bool source = n.info->descriptor->kind == SACCADE_KIND_SOURCE;
      if (!n.trigger.empty() && !source)
        report(trigger_loc, who + " is stepped like a source (its inputs all come through "
                                  "delay edges), so it has no trigger");
      else if (!n.trigger.empty())
        report(trigger_loc, "trigger: " + unknown_port(n, n.trigger, SACCADE_PORT_INPUT));
      for (const auto* p : ports(n, SACCADE_PORT_INPUT))
        if (!(p->flags & SACCADE_PORT_OPTIONAL) && into.count({n.name, p->name}))
          report(n.where, who + " is stepped like a source (its inputs all come through delay "
                                "edges), so its input '" + std::string(p->name) +
                                "' would have to be optional");
      continue;
    }
    if (!n.trigger.empty()) {
      if (!find_port(n, n.trigger, SACCADE_PORT_INPUT)) {
        report(trigger_loc, "trigger: " + unknown_port(n, n.trigger, SACCADE_PORT_INPUT));
      } else if (!into.count({n.name, n.trigger})) {
        report(trigger_loc, "node '" + n.name + "': trigger input '" + n.trigger + "' is not connected");
      } else if (into.at({n.name, n.trigger})->delay > 0) {
        report(trigger_loc, "node '" + n.name + "': trigger input '" + n.trigger +
                                "' comes through a delay edge, which cannot fire a node");
      }
    } else if (trigger_of(graph, n).empty() && !missing_required) {
      report(n.where, who + " has no connected input without a delay to fire it");
    }
  }

  // Cycles through edges without delay: strongly connected components (Tarjan).
  std::map<std::string, std::vector<const EdgeSpec*>> successors;
  for (const auto& e : graph.edges)
    if (e.delay == 0 && by_name.count(e.from_node) && by_name.count(e.to_node))
      successors[e.from_node].push_back(&e);
  std::map<std::string, int> index, low;
  std::set<std::string> on_stack;
  std::vector<std::string> stack;
  std::vector<std::vector<std::string>> components;
  int counter = 0;
  std::function<void(const std::string&)> visit = [&](const std::string& v) {
    index[v] = low[v] = counter++;
    stack.push_back(v);
    on_stack.insert(v);
    for (const EdgeSpec* e : successors[v]) {
      const std::string& w = e->to_node;
      if (!index.count(w)) {
        visit(w);
        low[v] = std::min(low[v], low[w]);
      } else if (on_stack.count(w)) {
        low[v] = std::min(low[v], index[w]);
      }
    }
    if (low[v] == index[v]) {
      std::vector<std::string> component;
      std::string w;
      do {
        w = stack.back();
        stack.pop_back();
        on_stack.erase(w);
        component.push_back(w);
      } while (w != v);
      components.push_back(component);
    }
  };
  for (const auto& name : node_names)
    if (!index.count(name)) visit(name);

  for (const auto& component : components) {
    const std::set<std::string> members(component.begin(), component.end());
    // The member declared first starts the reported cycle.
    std::string start;
    for (const auto& name : node_names)
      if (members.count(name)) {
        start = name;
        break;
      }
    // Shortest cycle back to `start` inside the component (breadth-first).
    std::map<std::string, const EdgeSpec*> reached_by;
    std::deque<std::string> queue{start};
    const EdgeSpec* closing = nullptr;
    while (!queue.empty() && !closing) {
      const std::string v = queue.front();
      queue.pop_front();
      for (const EdgeSpec* e : successors[v]) {
        if (!members.count(e->to_node)) continue;
        if (e->to_node == start) {
          closing = e;
          break;
        }
        if (reached_by.emplace(e->to_node, e).second) queue.push_back(e->to_node);
      }
    }
    if (!closing) continue;  // a single node without a self-loop
    std::vector<std::string> path{start};
    for (std::string v = closing->from_node; v != start; v = reached_by.at(v)->from_node)
      path.insert(path.begin() + 1, v);
    std::string text;
    for (const auto& v : path) text += v + " -> ";
    text += start;
    report(or_else(closing->to_where, closing->where),
           "cycle without a delay: " + text + "; add 'delay: 1' to one of its inputs, e.g. " +
               closing->to_node + "." + closing->to_port);
  }
  return out;
}

}  // namespace detail

std::vector<Diagnostic> check_graph(const GraphSpec& graph) {
  return detail::check_graph_impl(graph, true);
}

}  // namespace saccade::host
