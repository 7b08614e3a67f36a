// The saccade_image plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (convert.cpp, resize.cpp, temporal_blend.cpp, normalize.cpp,
// threshold.cpp).
#include <saccade/plugin.hpp>

namespace saccade::image {
const NodeClass& convert_node();
const NodeClass& resize_node();
const NodeClass& temporal_blend_node();
const NodeClass& normalize_node();
const NodeClass& threshold_node();
}  // namespace saccade::image

SACCADE_PLUGIN_NODES("saccade-image", "0.1.0", saccade::image::convert_node,
                     saccade::image::resize_node, saccade::image::temporal_blend_node,
                     saccade::image::normalize_node, saccade::image::threshold_node)
