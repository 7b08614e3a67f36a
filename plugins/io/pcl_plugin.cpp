// The saccade_io_pcl plugin library: its one exported entry, listing the PCD nodes defined in
// pcd_source.cpp and pcd_writer.cpp. Kept apart from saccade_io so that PCL (and the VTK it
// pulls in) is loaded only by configurations that read or write point clouds.
#include <saccade/plugin.hpp>

namespace saccade::io {
const NodeClass& pcd_source_node();
const NodeClass& pcd_writer_node();
}  // namespace saccade::io

SACCADE_PLUGIN_NODES("saccade-io-pcl", "0.1.0", saccade::io::pcd_source_node,
                     saccade::io::pcd_writer_node)
