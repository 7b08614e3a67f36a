// The samples a trainable classifier collects between the saccade.ext.train/1 calls
// train_begin and train_fit: feature rows of one width, each with its class index.
#pragma once

#include <saccade/plugin.hpp>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace saccade::classify {

struct TrainingSet {
  std::vector<std::string> classes;
  std::vector<float> samples;  // row-major, `width` values a row
  std::vector<uint32_t> labels;
  uint32_t width = 0;

  void begin(const std::vector<std::string>& names, uint32_t sample_count) {
    classes = names;
    samples.clear();
    labels.clear();
    width = 0;
    if (sample_count > 0 && sample_count < (1u << 20)) labels.reserve(sample_count);
  }

  // Adds this call's `features` vector as one row of class `label`. Refused: an empty vector,
  // a width other than the first row's, a non-finite value, more than one object.
  void add(Context& ctx, uint32_t label) {
    const saccade_vector_t& v = ctx.input("features").latest().vector();
    if (v.count == 0 || !v.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': empty feature vector");
    Input objects = ctx.input("objects");
    if (objects.present() && objects.latest().objects().count != 1)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'objects': a training sample is one row, got " +
                      std::to_string(objects.latest().objects().count) + " objects");
    if (width == 0) width = v.count;
    if (v.count != width)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': " + std::to_string(v.count) +
                                               " values, the first sample had " +
                                               std::to_string(width));
    for (uint32_t j = 0; j < v.count; ++j)
      if (!std::isfinite(v.data[j]))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'features': element " + std::to_string(j) + " is not finite");
    samples.insert(samples.end(), v.data, v.data + v.count);
    labels.push_back(label);
  }

  // Frees the rows once fitted.
  void release() {
    samples = {};
    labels = {};
  }
};

}  // namespace saccade::classify
