// The saccade_fusion plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (product.cpp, weighted_sum.cpp).
#include <saccade/plugin.hpp>

namespace saccade::fusion {
const NodeClass& product_node();
const NodeClass& weighted_sum_node();
}  // namespace saccade::fusion

SACCADE_PLUGIN_NODES("saccade-fusion", "0.1.0", saccade::fusion::product_node,
                     saccade::fusion::weighted_sum_node)
