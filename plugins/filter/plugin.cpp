// The saccade_filter plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (smooth.cpp, majority_vote.cpp).
#include <saccade/plugin.hpp>

namespace saccade::filter {
const NodeClass& smooth_node();
const NodeClass& majority_vote_node();
}  // namespace saccade::filter

SACCADE_PLUGIN_NODES("saccade-filter", "0.1.0", saccade::filter::smooth_node,
                     saccade::filter::majority_vote_node)
