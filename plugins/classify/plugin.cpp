// The saccade_classify plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (adaboost.cpp).
#include <saccade/plugin.hpp>

namespace saccade::classify {
const NodeClass& adaboost_node();
}  // namespace saccade::classify

SACCADE_PLUGIN_NODES("saccade-classify", "0.1.0", saccade::classify::adaboost_node)
