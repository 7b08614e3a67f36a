// The saccade_features plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (haar.cpp, gist.cpp).
#include <saccade/plugin.hpp>

namespace saccade::features {
const NodeClass& haar_node();
const NodeClass& gist_node();
}  // namespace saccade::features

SACCADE_PLUGIN_NODES("saccade-features", "0.1.0", saccade::features::haar_node,
                     saccade::features::gist_node)
