// The saccade_attention plugin library: its one exported entry, listing the nodes defined one
// per file in this folder (boxes.cpp, presence.cpp, foa.cpp).
#include <saccade/plugin.hpp>

namespace saccade::attention {
const NodeClass& boxes_node();
const NodeClass& presence_node();
const NodeClass& foa_node();
}  // namespace saccade::attention

SACCADE_PLUGIN_NODES("saccade-attention", "0.1.0", saccade::attention::boxes_node,
                     saccade::attention::presence_node, saccade::attention::foa_node)
