// The saccade_saliency plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (spectral_residual.cpp, depth_bias.cpp, center_surround.cpp,
// gabor_orientation.cpp).
#include <saccade/plugin.hpp>

namespace saccade::saliency {
const NodeClass& spectral_residual_node();
const NodeClass& depth_bias_node();
const NodeClass& center_surround_node();
const NodeClass& gabor_orientation_node();
}  // namespace saccade::saliency

SACCADE_PLUGIN_NODES("saccade-saliency", "0.1.0", saccade::saliency::spectral_residual_node,
                     saccade::saliency::depth_bias_node, saccade::saliency::center_surround_node,
                     saccade::saliency::gabor_orientation_node)
