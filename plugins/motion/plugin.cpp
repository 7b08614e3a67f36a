// The saccade_motion plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (mean_abs_diff.cpp, coarse_blobs.cpp).
#include <saccade/plugin.hpp>

namespace saccade::motion {
const NodeClass& mean_abs_diff_node();
const NodeClass& coarse_blobs_node();
}  // namespace saccade::motion

SACCADE_PLUGIN_NODES("saccade-motion", "0.1.0", saccade::motion::mean_abs_diff_node,
                     saccade::motion::coarse_blobs_node)
