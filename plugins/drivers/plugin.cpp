// The saccade_drivers plugin library: its one exported entry, listing the sensor drivers defined
// one per file in this folder (xtion.cpp, bumblebee.cpp, sick3d.cpp, pantilt.cpp). See
// docs/drivers.md.
#include <saccade/plugin.hpp>

namespace saccade::drivers {
const NodeClass& xtion_node();
const NodeClass& bumblebee_node();
const NodeClass& sick3d_node();
const NodeClass& pantilt_node();
}  // namespace saccade::drivers

SACCADE_PLUGIN_NODES("saccade-drivers", "0.1.0", saccade::drivers::xtion_node,
                     saccade::drivers::bumblebee_node, saccade::drivers::sick3d_node,
                     saccade::drivers::pantilt_node)
