// The saccade_fusion plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (product.cpp, weighted_sum.cpp, uniqueness.cpp, itti_normalize.cpp).
#include <saccade/plugin.hpp>

namespace saccade::fusion {
const NodeClass& product_node();
const NodeClass& weighted_sum_node();
const NodeClass& uniqueness_node();
const NodeClass& itti_normalize_node();
}  // namespace saccade::fusion

SACCADE_PLUGIN_NODES("saccade-fusion", "0.1.0", saccade::fusion::product_node,
                     saccade::fusion::weighted_sum_node, saccade::fusion::uniqueness_node,
                     saccade::fusion::itti_normalize_node)
