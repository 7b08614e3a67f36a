// The saccade_io plugin library: its one exported entry, listing the file and rendering nodes
// defined one per file in this folder (video_source.cpp, image_sequence_source.cpp,
// wav_source.cpp, image_writer.cpp, video_writer.cpp, jsonl_writer.cpp, wav_writer.cpp,
// overlay.cpp, text_source.cpp). The PCD nodes live in their own library, saccade_io_pcl
// (pcl_plugin.cpp).
#include <saccade/plugin.hpp>

namespace saccade::io {
const NodeClass& video_source_node();
const NodeClass& image_sequence_source_node();
const NodeClass& wav_source_node();
const NodeClass& image_writer_node();
const NodeClass& video_writer_node();
const NodeClass& jsonl_writer_node();
const NodeClass& wav_writer_node();
const NodeClass& overlay_node();
const NodeClass& text_source_node();
}  // namespace saccade::io

SACCADE_PLUGIN_NODES("saccade-io", "0.1.0", saccade::io::video_source_node,
                     saccade::io::image_sequence_source_node, saccade::io::wav_source_node,
                     saccade::io::image_writer_node, saccade::io::video_writer_node,
                     saccade::io::jsonl_writer_node, saccade::io::wav_writer_node,
                     saccade::io::overlay_node, saccade::io::text_source_node)
