// The saccade_people plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (plan_view.cpp, candidates.cpp).
#include <saccade/plugin.hpp>

namespace saccade::people {
const NodeClass& plan_view_node();
const NodeClass& candidates_node();
}  // namespace saccade::people

SACCADE_PLUGIN_NODES("saccade-people", "0.1.0", saccade::people::plan_view_node,
                     saccade::people::candidates_node)
