// Internal to the host: the structural graph check with a switch the config loader uses to keep
// quiet about nodes whose plugin it has already reported as unknown.
#pragma once

#include <saccade/host/graph.hpp>

#include <string>
#include <vector>

namespace saccade::host::detail {

// check_graph(graph) is check_graph_impl(graph, true). With report_unbound = false, a node
// without plugin info is skipped silently (its problem was reported elsewhere), and so are the
// port checks of edges that touch it.
std::vector<Diagnostic> check_graph_impl(const GraphSpec& graph, bool report_unbound);

// The candidate closest to `word` by edit distance, ignoring case, or "" when none is close
// enough to be a plausible typo; failing that, the one candidate that `word` (3 characters or
// more) begins. Shared by every "did you mean" of the loader, the graph check and the params.
std::string closest(const std::string& word, const std::vector<std::string>& candidates);

// " (did you mean 'x'?)" or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace saccade::host::detail
