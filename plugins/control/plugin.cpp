// The saccade_control plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (active_view.cpp).
#include <saccade/plugin.hpp>

namespace saccade::control {
const NodeClass& active_view_node();
}  // namespace saccade::control

SACCADE_PLUGIN_NODES("saccade-control", "0.1.0", saccade::control::active_view_node)
