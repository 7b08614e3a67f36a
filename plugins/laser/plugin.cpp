// The saccade_laser plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (range_image.cpp, reflectance_image.cpp).
#include <saccade/plugin.hpp>

namespace saccade::laser {
const NodeClass& range_image_node();
const NodeClass& reflectance_image_node();
}  // namespace saccade::laser

SACCADE_PLUGIN_NODES("saccade-laser", "0.1.0", saccade::laser::range_image_node,
                     saccade::laser::reflectance_image_node)
