// The saccade_stereo plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (disparity.cpp, reproject.cpp).
#include <saccade/plugin.hpp>

namespace saccade::stereo {
const NodeClass& disparity_node();
const NodeClass& reproject_node();
}  // namespace saccade::stereo

SACCADE_PLUGIN_NODES("saccade-stereo", "0.1.0", saccade::stereo::disparity_node,
                     saccade::stereo::reproject_node)
