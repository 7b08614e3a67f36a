// Reads the feature selection (`feature_count`, `used`) of a saccade.classify.adaboost model
// file for the feature nodes (haar, gist); see adaboost_used.hpp.
#include "adaboost_used.hpp"

#include <saccade/plugin.hpp>

#include <fstream>
#include <optional>
#include <sstream>

namespace saccade::features {

std::vector<uint32_t> read_adaboost_used(const std::string& path, size_t set_size,
                                         const std::string& set_what) {
  std::ifstream in(path);
  if (!in) throw Error(SACCADE_ERROR_IO, "param 'model': cannot read '" + path + "'");
  std::string line, key;
  std::optional<uint64_t> count;
  std::optional<std::vector<uint32_t>> used;
  bool header = false;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream s(line);
    if (!(s >> key) || key[0] == '#') continue;
    const std::string where = "param 'model': '" + path + "' line " + std::to_string(number);
    if (!header) {
      int version = 0;
      if (key != "saccade_adaboost" || !(s >> version) || version != 1)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    where + ": expected 'saccade_adaboost 1' (a saccade.classify.adaboost model)");
      header = true;
    } else if (key == "feature_count") {
      uint64_t n = 0;
      if (!(s >> n)) throw Error(SACCADE_ERROR_BAD_INPUT, where + ": expected feature_count N");
      count = n;
    } else if (key == "used") {
      uint64_t n = 0;
      if (!(s >> n)) throw Error(SACCADE_ERROR_BAD_INPUT, where + ": expected used N i1 ... iN");
      std::vector<uint32_t> v;
      for (uint64_t k = 0; k < n; ++k) {
        int64_t i = -1;
        if (!(s >> i) || i < 0 || uint64_t(i) >= set_size ||
            (!v.empty() && uint32_t(i) <= v.back()))
          throw Error(SACCADE_ERROR_BAD_INPUT,
                      where + ": 'used' needs " + std::to_string(n) +
                          " ascending feature indices below " + std::to_string(set_size));
        v.push_back(uint32_t(i));
      }
      used = std::move(v);
    }
  }
  if (!header) throw Error(SACCADE_ERROR_BAD_INPUT, "param 'model': '" + path + "' is empty");
  if (!count || !used)
    throw Error(SACCADE_ERROR_BAD_INPUT, "param 'model': '" + path +
                                             "' lacks its 'feature_count' or 'used' line");
  if (*count != set_size)
    throw Error(SACCADE_ERROR_BAD_INPUT,
                "param 'model': '" + path + "' was trained on " + std::to_string(*count) +
                    " features, but " + set_what + " has " + std::to_string(set_size));
  return *used;
}

}  // namespace saccade::features
