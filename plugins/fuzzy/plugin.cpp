// The saccade_fuzzy plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (engine.cpp).
#include <saccade/plugin.hpp>

namespace saccade::fuzzy {
const NodeClass& engine_node();
}  // namespace saccade::fuzzy

SACCADE_PLUGIN_NODES("saccade-fuzzy", "0.1.0", saccade::fuzzy::engine_node)
