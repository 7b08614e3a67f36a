// The saccade_audio plugin library: its one exported entry, listing the nodes defined one per
// file in this folder (butterworth.cpp, energy_gate.cpp, itd_localizer.cpp).
#include <saccade/plugin.hpp>

namespace saccade::audio {
const NodeClass& butterworth_node();
const NodeClass& energy_gate_node();
const NodeClass& itd_localizer_node();
}  // namespace saccade::audio

SACCADE_PLUGIN_NODES("saccade-audio", "0.1.0", saccade::audio::butterworth_node,
                     saccade::audio::energy_gate_node, saccade::audio::itd_localizer_node)
