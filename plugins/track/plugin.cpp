// The saccade_track plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (people.cpp, head_crop.cpp).
#include <saccade/plugin.hpp>

namespace saccade::track {
const NodeClass& people_node();
const NodeClass& head_crop_node();
}  // namespace saccade::track

SACCADE_PLUGIN_NODES("saccade-track", "0.1.0", saccade::track::people_node,
                     saccade::track::head_crop_node)
