// The saccade_detect plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (cascade.cpp).
#include <saccade/plugin.hpp>

namespace saccade::detect {
const NodeClass& cascade_node();
}  // namespace saccade::detect

SACCADE_PLUGIN_NODES("saccade-detect", "0.1.0", saccade::detect::cascade_node)
