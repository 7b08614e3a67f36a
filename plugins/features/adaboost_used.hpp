// The feature selection of a saccade.classify.adaboost model file, as a feature node reads it:
// the `feature_count` and `used` lines (the format is described in docs/nodes/classify.md; the
// classifier itself is in another library, so this reads only what a feature node needs).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace saccade::features {

// The ascending `used` feature indices of the model at `path` (errors name param 'model', the
// file and the line). The model's feature_count must equal `set_size`; `set_what` names the
// node's set in that error, e.g. "this Haar set (window, position_step, size_step)".
std::vector<uint32_t> read_adaboost_used(const std::string& path, size_t set_size,
                                         const std::string& set_what);

}  // namespace saccade::features
