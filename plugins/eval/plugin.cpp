// The saccade_eval plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (box_overlap.cpp).
#include <saccade/plugin.hpp>

namespace saccade::eval {
const NodeClass& box_overlap_node();
}  // namespace saccade::eval

SACCADE_PLUGIN_NODES("saccade-eval", "0.1.0", saccade::eval::box_overlap_node)
