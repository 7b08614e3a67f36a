// The `saccade train` verb: fits a node that offers saccade.ext.train/1 on labeled samples, saves
// its model with saccade.ext.state/1, and measures it on a held-out split.
//
// Samples come from a feature file (CSV or libsvm, one vector per line into the node's vector
// input) or from a folder per class of images. With --config CONFIG --node NAME the node and its
// params come from a graph config, and each sample enters the graph where the source would have
// produced it: the chain of single-input filters between the source and the node runs on it
// (process, in order) before the node's train add. The model written to --model is then loaded
// into a fresh instance, whose process() on the held-out samples gives the accuracy and the
// confusion matrix: what is measured is the model as saved.
#include "common.hpp"
#include "graph_run.hpp"
#include "verbs.hpp"

#include <saccade/host/io.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace saccade::cli {
namespace {

namespace fs = std::filesystem;

struct TrainOptions {
  std::string node;       // ID or LIB.so, without --config
  std::string config;     // --config
  std::string node_name;  // --node: instance name in the config, or which node of LIB.so
  std::vector<std::string> params;  // --param k=v (without --config)
  std::vector<std::string> sets;    // --set node.k=v (with --config)
  std::string features;   // --features FILE
  std::string format;     // --format csv|libsvm ("" = by extension)
  std::string images;     // --images DIR
  std::vector<std::string> classes;  // --classes: order (and selection of folders)
  std::string model;      // --model FILE
  std::string report;     // --report FILE (JSON)
  double holdout = 0.2;
  uint64_t seed = 1;
  std::string group_delimiter;
  int passes = 1;
  bool quiet = false;
};

// One labeled sample: a feature vector or an image file.
struct Sample {
  std::vector<float> features;
  fs::path image;
  uint32_t label = 0;
  std::string origin;  // "file:line" or the image path, for messages
  std::string group;   // --group-delimiter
};

struct Dataset {
  std::vector<std::string> classes;
  std::vector<Sample> samples;
  std::vector<std::string> feature_names;  // CSV header, if any
  bool images = false;
};

// ---------------------------------------------------------------------------------------------
// Feature files
// ---------------------------------------------------------------------------------------------

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

bool parse_float(const std::string& text, float& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  out = v;
  return true;
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

// Labels in file order become class names; the caller orders them.
struct RawSample {
  std::string label;
  std::vector<float> features;
  std::string origin;
};

// CSV: one sample per line, comma-separated, no quoting. The label column is the one a header
// names "label" or "class", else the first. The first line is a header when one of its other
// fields is not a number. Blank lines and lines starting with '#' are skipped.
std::vector<RawSample> read_csv(const fs::path& path, std::vector<std::string>& names) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot read the feature file");
  std::vector<RawSample> rows;
  std::string line;
  size_t label_column = 0, field_count = 0, first_line = 0;
  bool first = true;
  for (size_t number = 1; std::getline(in, line); ++number) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::vector<std::string> fields = split_csv(t);
    const std::string where = path.string() + ":" + std::to_string(number);
    if (first) {
      first = false;
      first_line = number;
      field_count = fields.size();
      if (field_count < 2)
        throw Error(where + ": " + std::to_string(field_count) +
                    " field; a CSV sample needs a label and at least one feature");
      bool header = false;
      float v = 0;
      for (size_t k = 0; k < fields.size(); ++k) {
        if (fields[k] == "label" || fields[k] == "class") {
          header = true;
          label_column = k;
          break;
        }
        if (k > 0 && !parse_float(fields[k], v)) header = true;
      }
      if (header) {
        for (size_t k = 0; k < fields.size(); ++k)
          if (k != label_column) names.push_back(fields[k]);
        continue;
      }
    }
    if (fields.size() != field_count)
      throw Error(where + ": " + std::to_string(fields.size()) + " fields, expected " +
                  std::to_string(field_count) + " (as on line " + std::to_string(first_line) +
                  ")");
    RawSample s;
    s.origin = where;
    for (size_t k = 0; k < fields.size(); ++k) {
      if (k == label_column) {
        if (fields[k].empty()) throw Error(where + ": empty label (column " +
                                           std::to_string(k + 1) + ")");
        s.label = fields[k];
        continue;
      }
      float v = 0;
      if (!parse_float(fields[k], v))
        throw Error(where + ": column " + std::to_string(k + 1) +
                    (names.empty() ? "" : " ('" + names[k < label_column ? k : k - 1] + "')") +
                    ": '" + fields[k] + "' is not a finite number");
      s.features.push_back(v);
    }
    rows.push_back(std::move(s));
  }
  return rows;
}

// libsvm: "LABEL INDEX:VALUE ..." with 1-based, strictly ascending indices; absent indices are
// 0; the vector length is the largest index in the file. '#' starts a comment.
std::vector<RawSample> read_libsvm(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot read the feature file");
  std::vector<RawSample> rows;
  std::vector<std::vector<std::pair<size_t, float>>> entries;
  size_t dim = 0;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    const std::string t = trim(line.substr(0, line.find('#')));
    if (t.empty()) continue;
    const std::string where = path.string() + ":" + std::to_string(number);
    std::istringstream tokens(t);
    RawSample s;
    s.origin = where;
    tokens >> s.label;
    std::vector<std::pair<size_t, float>> row;
    std::string token;
    while (tokens >> token) {
      const size_t colon = token.find(':');
      float v = 0;
      char* end = nullptr;
      const std::string index_text = token.substr(0, colon);
      const unsigned long index = std::strtoul(index_text.c_str(), &end, 10);
      if (colon == std::string::npos || index_text.empty() || *end != '\0' ||
          !parse_float(token.substr(colon + 1), v))
        throw Error(where + ": '" + token + "' is not INDEX:VALUE");
      if (index == 0) throw Error(where + ": '" + token + "': libsvm indices start at 1");
      if (!row.empty() && index <= row.back().first)
        throw Error(where + ": '" + token + "': indices must be strictly ascending");
      if (index > (1u << 24)) throw Error(where + ": '" + token + "': index too large");
      row.emplace_back(size_t(index), v);
      dim = std::max<size_t>(dim, index);
    }
    rows.push_back(std::move(s));
    entries.push_back(std::move(row));
  }
  if (dim == 0 && !rows.empty()) throw Error(path.string() + ": no features on any line");
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i].features.assign(dim, 0.0f);
    for (const auto& [index, v] : entries[i]) rows[i].features[index - 1] = v;
  }
  return rows;
}

// Class names in ascending order: numerically when every label is a number, else by text.
std::vector<std::string> sorted_labels(const std::set<std::string>& labels) {
  std::vector<std::string> out(labels.begin(), labels.end());
  bool numeric = true;
  float v = 0;
  for (const auto& l : out) numeric = numeric && parse_float(l, v);
  if (numeric)
    std::stable_sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
      return std::strtod(a.c_str(), nullptr) < std::strtod(b.c_str(), nullptr);
    });
  return out;
}

Dataset load_features(const TrainOptions& o) {
  const fs::path path = o.features;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error("--features " + o.features + ": no such file");
  std::string format = o.format;
  if (format.empty()) {
    const std::string ext = path.extension().string();
    if (ext == ".csv") format = "csv";
    else if (ext == ".libsvm" || ext == ".svm") format = "libsvm";
    else
      throw Error("--features " + o.features + ": cannot tell the format from '" + ext +
                  "' (.csv or .libsvm/.svm); give --format csv or --format libsvm");
  }
  Dataset data;
  std::vector<RawSample> rows;
  if (format == "csv") rows = read_csv(path, data.feature_names);
  else rows = read_libsvm(path);
  if (rows.empty()) throw Error(path.string() + ": no samples");

  std::set<std::string> labels;
  for (const auto& r : rows) labels.insert(r.label);
  data.classes = o.classes.empty() ? sorted_labels(labels) : o.classes;
  std::map<std::string, uint32_t> index;
  for (size_t k = 0; k < data.classes.size(); ++k) index[data.classes[k]] = uint32_t(k);
  for (auto& r : rows) {
    const auto it = index.find(r.label);
    if (it == index.end())
      throw Error(r.origin + ": label '" + r.label + "' is not one of --classes");
    Sample s;
    s.features = std::move(r.features);
    s.label = it->second;
    s.origin = r.origin;
    data.samples.push_back(std::move(s));
  }
  return data;
}

// ---------------------------------------------------------------------------------------------
// Image folders
// ---------------------------------------------------------------------------------------------

bool is_image_file(const fs::path& p) {
  static const std::set<std::string> exts = {".png", ".jpg", ".jpeg", ".bmp", ".pgm", ".ppm",
                                             ".pnm", ".tif", ".tiff", ".exr"};
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return exts.count(e) > 0;
}

Dataset load_images(const TrainOptions& o) {
  const fs::path root = o.images;
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw Error("--images " + o.images + ": no such directory");
  Dataset data;
  data.images = true;
  if (o.classes.empty()) {
    for (const auto& e : fs::directory_iterator(root))
      if (e.is_directory() && e.path().filename().string()[0] != '.')
        data.classes.push_back(e.path().filename().string());
    std::sort(data.classes.begin(), data.classes.end());
  } else {
    data.classes = o.classes;
  }
  for (size_t k = 0; k < data.classes.size(); ++k) {
    const fs::path dir = root / data.classes[k];
    if (!fs::is_directory(dir, ec))
      throw Error("class '" + data.classes[k] + "': " + dir.string() + " is not a directory");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && is_image_file(e.path()) &&
          e.path().filename().string()[0] != '.')
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty())
      throw Error("class '" + data.classes[k] + "': " + dir.string() +
                  " holds no images (.png, .jpg, .bmp, .pgm, .ppm, .tif, .exr)");
    for (fs::path& f : files) {
      Sample s;
      s.label = uint32_t(k);
      s.origin = f.string();
      if (!o.group_delimiter.empty()) {
        const std::string name = f.filename().string();
        const size_t cut = name.find(o.group_delimiter);
        if (cut == std::string::npos || cut == 0)
          throw Error(f.string() + ": the file name has no group before '" + o.group_delimiter +
                      "' (--group-delimiter)");
        s.group = name.substr(0, cut);
      }
      s.image = std::move(f);
      data.samples.push_back(std::move(s));
    }
  }
  return data;
}

// ---------------------------------------------------------------------------------------------
// Split
// ---------------------------------------------------------------------------------------------

// Fisher-Yates with mt19937_64, whose output the standard fixes (std::shuffle's is not).
template <class T>
void seeded_shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng() % i]);
}

struct Split {
  std::vector<size_t> train, heldout;
  std::string description;
};

Split split_samples(const Dataset& data, const TrainOptions& o) {
  Split s;
  std::mt19937_64 rng(o.seed);
  std::vector<bool> held(data.samples.size(), false);
  if (!o.group_delimiter.empty()) {
    std::set<std::string> unique;
    for (const auto& x : data.samples) unique.insert(x.group);
    std::vector<std::string> groups(unique.begin(), unique.end());
    seeded_shuffle(groups, rng);
    size_t n = size_t(std::lround(o.holdout * double(groups.size())));
    if (o.holdout > 0) n = std::clamp<size_t>(n, 1, groups.size() > 1 ? groups.size() - 1 : 0);
    const std::set<std::string> out(groups.begin(), groups.begin() + long(n));
    for (size_t i = 0; i < data.samples.size(); ++i) held[i] = out.count(data.samples[i].group) > 0;
    std::string names;
    for (const auto& g : out) names += (names.empty() ? "" : ", ") + g;
    s.description = "by group, seed " + std::to_string(o.seed) + ": " + std::to_string(n) + " of " + std::to_string(groups.size()) +
                    " groups held out" + (names.empty() ? "" : " (" + names + ")");
  } else {
    // Stratified: the same fraction of every class, at least one sample of each left to train.
    for (uint32_t k = 0; k < data.classes.size(); ++k) {
      std::vector<size_t> members;
      for (size_t i = 0; i < data.samples.size(); ++i)
        if (data.samples[i].label == k) members.push_back(i);
      seeded_shuffle(members, rng);
      size_t n = size_t(std::lround(o.holdout * double(members.size())));
      if (!members.empty()) n = std::min(n, members.size() - 1);
      for (size_t j = 0; j < n; ++j) held[members[j]] = true;
    }
    char fraction[32];
    std::snprintf(fraction, sizeof fraction, "%g", o.holdout);
    s.description = std::string("stratified, fraction ") + fraction +
                    " of each class held out, seed " + std::to_string(o.seed);
  }
  for (size_t i = 0; i < data.samples.size(); ++i) (held[i] ? s.heldout : s.train).push_back(i);
  std::vector<size_t> per_class(data.classes.size(), 0);
  for (size_t i : s.train) ++per_class[data.samples[i].label];
  for (size_t k = 0; k < per_class.size(); ++k)
    if (per_class[k] == 0)
      throw Error("class '" + data.classes[k] + "' has no training samples" +
                  (data.images ? "" : " in " + std::string("the feature file")) +
                  (o.group_delimiter.empty() ? "" : " after the split by group"));
  seeded_shuffle(s.train, rng);  // online learners see the classes mixed
  return s;
}

// ---------------------------------------------------------------------------------------------
// The node and the chain in front of it
// ---------------------------------------------------------------------------------------------

struct Stage {
  std::string name;
  std::shared_ptr<const host::NodeInfo> info;
  host::ParamValues params;
  uint32_t input = 0;   // input port index that receives the previous stage's packet
  uint32_t output = 0;  // output port index passed on (unused for the trainable node)
  std::unique_ptr<host::NodeInstance> instance;
};

std::vector<const saccade_port_desc_t*> ports_of(const saccade_node_descriptor_t& d, int32_t dir) {
  std::vector<const saccade_port_desc_t*> out;
  for (uint32_t i = 0; i < d.port_count; ++i)
    if (d.ports[i]->direction == dir) out.push_back(d.ports[i]);
  return out;
}

uint32_t port_index(const saccade_node_descriptor_t& d, int32_t dir, const std::string& name) {
  const auto ports = ports_of(d, dir);
  for (size_t i = 0; i < ports.size(); ++i)
    if (name == ports[i]->name) return uint32_t(i);
  throw Error(std::string(d.id) + " has no port '" + name + "'");
}

// The one input of `d` of `type` the data enters by, when nothing in a config says which.
uint32_t entry_input(const saccade_node_descriptor_t& d, const std::string& who,
                     const char* type) {
  const auto inputs = ports_of(d, SACCADE_PORT_INPUT);
  std::vector<uint32_t> match;
  for (size_t i = 0; i < inputs.size(); ++i)
    if (std::strcmp(inputs[i]->type, type) == 0) match.push_back(uint32_t(i));
  if (match.size() != 1)
    throw Error(who + " has " + std::to_string(match.size()) + " inputs of type " +
                type + "; training needs exactly one to feed the samples into" +
                (std::strcmp(type, SACCADE_TYPE_IMAGE) == 0
                     ? " (or a --config whose chain turns images into what the node takes)"
                     : ""));
  for (size_t i = 0; i < inputs.size(); ++i)
    if (i != match[0] && !(inputs[i]->flags & SACCADE_PORT_OPTIONAL))
      throw Error(who + ": input '" + inputs[i]->name +
                  "' is required too; training feeds one input only");
  return match[0];
}

// Stages from the first node after the source to the trainable node (last). Supported: a chain
// where each node has at most one input connected without delay, fed by the previous node; the
// first stage is fed by a source (whose output the samples replace) or has nothing connected.
std::vector<Stage> chain_from_config(const host::GraphSpec& g, const std::string& config,
                                     const std::string& target) {
  const host::NodeSpec* node = g.node(target);
  if (!node) {
    std::string names;
    for (const auto& n : g.nodes) names += (names.empty() ? "" : ", ") + n.name;
    throw Error("--node " + target + ": " + config +
                " has no node of that name; its nodes: " + names);
  }
  std::vector<Stage> chain;  // trainable node first; reversed at the end
  std::set<std::string> seen;
  uint32_t output_to_next = 0;
  while (true) {
    seen.insert(node->name);
    Stage st;
    st.name = node->name;
    st.info = node->info;
    st.params = node->params;
    st.output = output_to_next;
    std::vector<const host::EdgeSpec*> in;
    for (const auto& e : g.edges)
      if (e.to_node == node->name && e.delay == 0) in.push_back(&e);
    if (in.size() > 1) {
      std::string list;
      for (const auto* e : in) list += (list.empty() ? "" : ", ") + e->to_port;
      throw Error("node '" + node->name + "' has " + std::to_string(in.size()) +
                  " connected inputs (" + list +
                  "); saccade train follows a chain of single-input nodes from the source");
    }
    if (in.empty()) {
      st.input = UINT32_MAX;  // chosen by the data's type
      chain.push_back(std::move(st));
      break;
    }
    st.input = port_index(*node->info->descriptor, SACCADE_PORT_INPUT, in[0]->to_port);
    chain.push_back(std::move(st));
    const host::NodeSpec* producer = g.node(in[0]->from_node);
    if (!producer || producer->info->descriptor->kind == SACCADE_KIND_SOURCE) break;
    if (seen.count(producer->name))
      throw Error("node '" + producer->name + "' feeds itself; saccade train needs a chain");
    output_to_next =
        port_index(*producer->info->descriptor, SACCADE_PORT_OUTPUT, in[0]->from_port);
    node = producer;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// ---------------------------------------------------------------------------------------------
// Training and evaluation
// ---------------------------------------------------------------------------------------------

// Input pools live far above the ones NodeInstance gives its outputs.
constexpr uint64_t kSamplePool = uint64_t(1) << 62;

// Prints progress lines on stderr at every tenth of the way (and at the end).
class ProgressLine {
 public:
  ProgressLine(std::string what, bool quiet) : what_(std::move(what)), quiet_(quiet) {}
  void update(double fraction, const std::string& detail) {
    if (quiet_ || fraction < 0) return;
    if (fraction < next_ && fraction < 1.0) return;
    if (fraction >= 1.0 && done_) return;
    done_ = fraction >= 1.0;
    next_ = std::floor(fraction * 10 + 1e-9) / 10 + 0.1;
    std::fprintf(stderr, "train: %s %3d%%%s%s\n", what_.c_str(), int(std::lround(fraction * 100)),
                 detail.empty() ? "" : " ", detail.c_str());
    std::fflush(stderr);
  }

 private:
  std::string what_;
  bool quiet_;
  double next_ = 0.1;
  bool done_ = false;
};

constexpr int kNoPrediction = -1;

// A first output that is a vector whose element names are none of the classes predicts no
// class: the node is unsupervised (e.g. a projection) and is trained for its model only.
bool names_no_class(const host::PacketRef& p, const std::vector<std::string>& classes) {
  const saccade_vector_t* v = p ? p.vector() : nullptr;
  if (!v || !v->names || v->count == 0) return false;
  for (uint32_t k = 0; k < v->count; ++k) {
    const char* name = v->names + size_t(k) * SACCADE_NAME_SIZE;
    if (std::find(classes.begin(), classes.end(),
                  std::string(name, strnlen(name, SACCADE_NAME_SIZE))) != classes.end())
      return false;
  }
  return true;
}

// Reads the class predicted by the node's first output (the convention of saccade.ext.train/1).
int predicted_class(const host::PacketRef& p, const std::vector<std::string>& classes,
                    const std::string& who, const std::string& port) {
  if (!p) return kNoPrediction;
  auto by_name = [&](const std::string& name) {
    for (size_t k = 0; k < classes.size(); ++k)
      if (classes[k] == name) return int(k);
    return kNoPrediction;
  };
  if (const saccade_vector_t* v = p.vector()) {
    if (v->count == 0) return kNoPrediction;
    const uint32_t best = uint32_t(std::max_element(v->data, v->data + v->count) - v->data);
    if (v->names) {
      const char* name = v->names + size_t(best) * SACCADE_NAME_SIZE;
      return by_name(std::string(name, strnlen(name, SACCADE_NAME_SIZE)));
    }
    if (v->count != classes.size())
      throw Error(who + ": output '" + port + "' has " + std::to_string(v->count) +
                  " scores without names for " + std::to_string(classes.size()) +
                  " classes; cannot tell which class it predicts");
    return int(best);
  }
  if (const saccade_text_t* t = p.text()) return by_name(std::string(t->data, t->length));
  if (const saccade_objects_t* o = p.objects()) {
    const saccade_object_t* best = nullptr;
    for (uint32_t i = 0; i < o->count; ++i) {
      const auto* item = reinterpret_cast<const saccade_object_t*>(
          reinterpret_cast<const uint8_t*>(o->items) + size_t(i) * o->item_size);
      if (!best || item->score > best->score) best = item;
    }
    return best ? by_name(std::string(best->label, strnlen(best->label, SACCADE_NAME_SIZE)))
                : kNoPrediction;
  }
  return kNoPrediction;
}

std::string confusion_text(const std::vector<std::string>& classes,
                           const std::vector<std::vector<uint64_t>>& m, bool with_none) {
  size_t w = 4;
  for (const auto& c : classes) w = std::max(w, c.size());
  for (const auto& row : m)
    for (uint64_t v : row) w = std::max(w, std::to_string(v).size());
  const size_t label_w = std::max<size_t>(w, 6);
  std::ostringstream out;
  out << std::string(label_w, ' ');
  for (const auto& c : classes) out << "  " << std::setw(int(w)) << c;
  if (with_none) out << "  " << std::setw(int(w)) << "(none)";
  out << "\n";
  for (size_t k = 0; k < classes.size(); ++k) {
    out << std::setw(int(label_w)) << classes[k];
    for (size_t j = 0; j < classes.size() + (with_none ? 1 : 0); ++j)
      out << "  " << std::setw(int(w)) << m[k][j];
    out << "\n";
  }
  return out.str();
}

void run_train(const TrainOptions& o) {
  // Options that do not need the node.
  if (o.features.empty() == o.images.empty())
    throw Error("give the samples with exactly one of --features FILE or --images DIR");
  if (!(o.holdout >= 0 && o.holdout < 1))
    throw Error("--holdout " + std::to_string(o.holdout) + ": must be in [0, 1)");
  if (!o.group_delimiter.empty() && o.images.empty())
    throw Error("--group-delimiter applies to --images (groups come from image file names)");
  if (!o.format.empty() && o.format != "csv" && o.format != "libsvm")
    throw Error("--format " + o.format + ": expected csv or libsvm");
  if (o.passes < 1) throw Error("--passes " + std::to_string(o.passes) + ": must be at least 1");
  if (o.config.empty() && o.node.empty())
    throw Error("name the node to train: an ID or LIB.so, or --config CONFIG --node NAME");
  if (!o.config.empty() && !o.node.empty())
    throw Error("give either a node ID/LIB.so or --config CONFIG --node NAME, not both");
  if (!o.config.empty() && o.node_name.empty())
    throw Error("--config " + o.config + ": name the node to train with --node NAME");
  if (o.config.empty() && !o.sets.empty()) throw Error("--set needs --config; use --param k=v");
  if (!o.config.empty() && !o.params.empty())
    throw Error("--param is for a node given by ID; with --config use --set NAME.PARAM=VALUE");
  {
    std::error_code ec;
    if (!o.features.empty() && !fs::is_regular_file(o.features, ec))
      throw Error("--features " + o.features + ": no such file");
    if (!o.images.empty() && !fs::is_directory(o.images, ec))
      throw Error("--images " + o.images + ": no such directory");
  }
  {
    const fs::path parent = fs::path(o.model).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec))
      throw Error("--model " + o.model + ": directory " + parent.string() + " does not exist");
  }
  {
    std::set<std::string> unique(o.classes.begin(), o.classes.end());
    if (unique.size() != o.classes.size()) throw Error("--classes: a class is given twice");
  }

  // The node, and the chain in front of it.
  std::vector<Stage> stages;
  fs::path base_dir = fs::current_path();
  host::LoadedConfig loaded;
  if (!o.config.empty()) {
    loaded = load_graph(o.config, o.sets);
    stages = chain_from_config(loaded.graph, o.config, o.node_name);
    base_dir = loaded.graph.base_dir;
  } else {
    const Resolved r = resolve_nodes(o.node);
    std::shared_ptr<const host::NodeInfo> info;
    std::string ids;
    for (const auto& n : r.nodes) {
      if (o.node_name.empty() ? r.nodes.size() == 1 : o.node_name == n->descriptor->id) info = n;
      ids += (ids.empty() ? "" : ", ") + std::string(n->descriptor->id);
    }
    if (!info)
      throw Error(o.node_name.empty()
                      ? o.node + " provides " + std::to_string(r.nodes.size()) + " nodes (" + ids +
                            "); choose one with --node ID"
                      : "--node " + o.node_name + ": " + o.node + " has no such node; it has " + ids);
    const saccade_node_descriptor_t& d = *info->descriptor;
    host::ParamValues values(d);
    for (const std::string& arg : o.params) {
      const size_t eq = arg.find('=');
      if (eq == std::string::npos || eq == 0)
        throw Error("--param '" + arg + "': expected NAME=VALUE");
      const std::string problem = values.set(arg.substr(0, eq), arg.substr(eq + 1));
      if (!problem.empty()) throw Error(std::string(d.id) + ": " + problem);
    }
    const auto missing = values.missing_required();
    if (!missing.empty())
      throw Error(std::string(d.id) + ": missing required param '" + missing.front() +
                  "' (give it with --param " + missing.front() + "=VALUE)");
    values.resolve_paths(fs::current_path());
    Stage st;
    st.name = d.id;
    st.info = info;
    st.params = values;
    st.input = UINT32_MAX;
    stages.push_back(std::move(st));
  }
  Stage& target = stages.back();
  const saccade_node_descriptor_t& td = *target.info->descriptor;
  const std::string who =
      o.config.empty() ? std::string(td.id) : "node '" + target.name + "' (" + td.id + ")";

  auto packets = std::make_shared<host::PacketFactory>();
  ProgressLine fit_progress("fit", o.quiet);
  auto make = [&](const Stage& st, const host::ParamValues& values) {
    host::InstanceOptions options;
    options.name = st.name;
    options.base_dir = base_dir.string();
    options.progress = [&fit_progress](double f, const std::string& m) { fit_progress.update(f, m); };
    try {
      return std::make_unique<host::NodeInstance>(st.info, values.c_values(), packets, options);
    } catch (const host::NodeError& e) {
      throw Error(e.what());
    }
  };

  // The model param names the model being trained, which need not exist yet: it is cleared.
  // Its name comes from an instance with default params (required ones as configured).
  std::string model_param;
  {
    host::ParamValues probe(td);
    for (uint32_t i = 0; i < td.param_count; ++i)
      if (td.params[i]->flags & SACCADE_PARAM_REQUIRED)
        if (const saccade_value_t* v = target.params.get(td.params[i]->name))
          probe.set_value(td.params[i]->name, *v);
    std::unique_ptr<host::NodeInstance> instance;
    try {
      instance = make(target, probe);
    } catch (const Error&) {
    }
    if (instance) {
      if (const saccade_ext_state_t* st = instance->state_extension())
        if (st->model_param && target.params.get(st->model_param)) model_param = st->model_param;
    }
  }
  if (!model_param.empty()) {
    const std::string problem = target.params.set(model_param, "");
    if (!problem.empty()) throw Error(who + ": " + problem);
  }

  std::unique_ptr<host::NodeInstance> trainee = make(target, target.params);
  const saccade_ext_train_t* train = trainee->train_extension();
  if (!train)
    throw Error(who + " is not trainable: it does not offer the " + SACCADE_EXT_TRAIN +
                " extension");
  if (!trainee->state_extension())
    throw Error(who + " does not offer the " + std::string(SACCADE_EXT_STATE) +
                " extension, so its model cannot be saved");
  const bool incremental = (train->flags & SACCADE_TRAIN_INCREMENTAL) != 0;
  if (o.passes > 1 && !incremental)
    throw Error("--passes " + std::to_string(o.passes) + ": " + who +
                " learns in fit from all samples at once; only incremental nodes take passes");
  const auto target_outputs = ports_of(td, SACCADE_PORT_OUTPUT);
  if (target_outputs.empty())
    throw Error(who + " has no output to read its predictions from");
  {
    const std::string t = target_outputs[0]->type;
    if (t != SACCADE_TYPE_VECTOR && t != SACCADE_TYPE_TEXT && t != SACCADE_TYPE_OBJECTS)
      throw Error(who + ": its first output '" + target_outputs[0]->name + "' is of type " + t +
                  "; a prediction is read from a vector of class scores, a text or objects");
  }

  // Where the samples enter.
  const char* data_type = o.images.empty() ? SACCADE_TYPE_VECTOR : SACCADE_TYPE_IMAGE;
  Stage& first = stages.front();
  const std::string first_who =
      stages.size() == 1 ? who
                         : "node '" + first.name + "' (" + first.info->descriptor->id + ")";
  if (first.input == UINT32_MAX) first.input = entry_input(*first.info->descriptor, first_who, data_type);
  const auto first_inputs = ports_of(*first.info->descriptor, SACCADE_PORT_INPUT);
  const saccade_port_desc_t& entry = *first_inputs[first.input];
  if (std::strcmp(entry.type, data_type) != 0)
    throw Error("the samples enter " + first_who + " at input '" + entry.name + "' of type " +
                entry.type + ", but " + (o.images.empty() ? "--features gives vectors"
                                                           : "--images gives images"));

  // The samples.
  const Dataset data = o.images.empty() ? load_features(o) : load_images(o);
  if (data.classes.size() < 2)
    throw Error(std::string(o.images.empty() ? "--features " + o.features : "--images " + o.images) +
                ": " + std::to_string(data.classes.size()) +
                " class; training needs at least 2 (a folder per class, or 2 labels)");
  for (size_t k = 0; k < data.classes.size(); ++k) {
    bool any = false;
    for (const auto& s : data.samples) any = any || s.label == k;
    if (!any) throw Error("class '" + data.classes[k] + "' (from --classes) has no samples");
  }
  const Split split = split_samples(data, o);

  for (size_t k = 0; k + 1 < stages.size(); ++k) {
    stages[k].instance = make(stages[k], stages[k].params);
    stages[k].instance->start();
  }

  // A sample as the inputs of the trainable node: read, then through the chain.
  auto inputs_of = [&](const Sample& s, int64_t t) {
    host::PacketRef p;
    if (!s.image.empty()) {
      try {
        p = host::read_packet(*packets, kSamplePool, entry, s.image);
      } catch (const std::exception& e) {
        throw Error("class '" + data.classes[s.label] + "': " + e.what());
      }
    } else {
      const bool names = !data.feature_names.empty();
      p = packets->vector(kSamplePool, uint32_t(s.features.size()), names);
      saccade_vector_t* v = p.vector();
      std::copy(s.features.begin(), s.features.end(), v->data);
      if (names)
        for (size_t j = 0; j < data.feature_names.size() && j < s.features.size(); ++j)
          std::snprintf(v->names + j * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                        data.feature_names[j].c_str());
    }
    p->timestamp_ns = t;
    for (size_t k = 0; k + 1 < stages.size(); ++k) {
      Stage& st = stages[k];
      std::vector<std::vector<host::PacketRef>> in(ports_of(*st.info->descriptor, SACCADE_PORT_INPUT).size());
      in[st.input].push_back(std::move(p));
      host::NodeInstance::Result r;
      try {
        st.instance->reset();  // samples are independent
        r = st.instance->process(in, t);
      } catch (const host::NodeError& e) {
        throw Error(s.origin + ": " + e.what());
      }
      if (st.output >= r.outputs.size() || !r.outputs[st.output])
        throw Error(s.origin + ": node '" + st.name + "' produced nothing on output '" +
                    ports_of(*st.info->descriptor, SACCADE_PORT_OUTPUT)[st.output]->name + "'");
      p = std::move(r.outputs[st.output]);
    }
    std::vector<std::vector<host::PacketRef>> in(ports_of(td, SACCADE_PORT_INPUT).size());
    in[stages.size() == 1 ? first.input : target.input].push_back(std::move(p));
    return in;
  };

  // Train.
  try {
    trainee->train_begin(data.classes, uint32_t(split.train.size()));
  } catch (const host::NodeError& e) {
    throw Error(e.what());
  }
  {
    // Progress lines only where a run takes long enough to want them.
    ProgressLine line("samples", o.quiet || split.train.size() * size_t(o.passes) < 200);
    std::mt19937_64 rng(o.seed + 1);
    std::vector<size_t> order = split.train;
    // A node that learns in fit gets the samples in file order, as a reference tool reading the
    // same file does (libsvm's solver depends on the order).
    if (!incremental) std::sort(order.begin(), order.end());
    const size_t total = order.size() * size_t(o.passes);
    size_t done = 0;
    for (int pass = 0; pass < o.passes; ++pass) {
      if (pass > 0) seeded_shuffle(order, rng);
      for (size_t i : order) {
        const Sample& s = data.samples[i];
        auto in = inputs_of(s, int64_t(done) * 1000000);
        try {
          trainee->train_add(in, s.label);
        } catch (const host::NodeError& e) {
          throw Error(s.origin + ": " + e.what());
        }
        ++done;
        line.update(double(done) / double(total),
                    "(" + std::to_string(done) + "/" + std::to_string(total) + ")");
      }
    }
  }
  try {
    trainee->train_fit();
    trainee->save_model(o.model);
  } catch (const host::NodeError& e) {
    throw Error(e.what());
  }
  trainee.reset();

  // Evaluate the model as saved, in a fresh instance.
  std::unique_ptr<host::NodeInstance> evaluated = make(target, target.params);
  try {
    evaluated->load_model(o.model);
    evaluated->start();
  } catch (const host::NodeError& e) {
    throw Error(e.what());
  }
  const bool on_heldout = !split.heldout.empty();
  const std::vector<size_t>& measured = on_heldout ? split.heldout : split.train;
  const size_t k_count = data.classes.size();
  std::vector<std::vector<uint64_t>> confusion(k_count, std::vector<uint64_t>(k_count + 1, 0));
  uint64_t correct = 0, unpredicted = 0;
  std::vector<int> predictions;  // per measured sample
  bool unsupervised = false;
  {
    ProgressLine line(on_heldout ? "held-out" : "evaluation", o.quiet || measured.size() < 200);
    size_t done = 0;
    for (size_t i : measured) {
      const Sample& s = data.samples[i];
      auto in = inputs_of(s, int64_t(done) * 1000000);
      host::NodeInstance::Result r;
      try {
        evaluated->reset();
        r = evaluated->process(in, int64_t(done) * 1000000);
      } catch (const host::NodeError& e) {
        throw Error(s.origin + ": " + e.what());
      }
      if (done == 0 && !r.outputs.empty() && names_no_class(r.outputs[0], data.classes)) {
        unsupervised = true;
        break;
      }
      const int pred = predicted_class(r.outputs.empty() ? host::PacketRef() : r.outputs[0],
                                       data.classes, who, target_outputs[0]->name);
      predictions.push_back(pred);
      if (pred == kNoPrediction) {
        ++confusion[s.label][k_count];
        ++unpredicted;
      } else {
        ++confusion[s.label][size_t(pred)];
        correct += uint32_t(pred) == s.label;
      }
      ++done;
      line.update(double(done) / double(measured.size()), "");
    }
  }
  evaluated->stop();
  for (auto& st : stages)
    if (st.instance) st.instance->stop();

  const double accuracy = measured.empty() ? 0.0 : double(correct) / double(measured.size());
  std::vector<size_t> train_counts(k_count, 0), held_counts(k_count, 0);
  for (size_t i : split.train) ++train_counts[data.samples[i].label];
  for (size_t i : split.heldout) ++held_counts[data.samples[i].label];

  std::ostringstream out;
  out << "node: " << who << "\n";
  out << "classes:";
  for (size_t k = 0; k < k_count; ++k)
    out << (k ? ", " : " ") << data.classes[k] << " (" << train_counts[k] << " + "
        << held_counts[k] << ")";
  out << "  [training + held out]\n";
  out << "samples: " << data.samples.size() << " (" << split.train.size() << " training, "
      << split.heldout.size() << " held out; " << split.description << ")\n";
  out << "model: " << o.model;
  if (!model_param.empty())
    out << "  (use it with " << (o.config.empty() ? "--param " : "--set " + target.name + ".")
        << model_param << "=" << o.model << ")";
  out << "\n";
  if (unsupervised) {
    out << "no accuracy: the first output '" << target_outputs[0]->name
        << "' names no class, so the node is unsupervised (labels unused); its model is the "
           "result\n";
  } else {
    out << (on_heldout ? "held-out accuracy: " : "training-set accuracy (nothing held out): ")
        << std::fixed << std::setprecision(4) << accuracy << " (" << correct << " of "
        << measured.size() << ")\n";
    out << "confusion matrix (rows: true class, columns: predicted class):\n"
        << confusion_text(data.classes, confusion, unpredicted > 0);
  }
  std::cout << out.str();
  std::cout.flush();

  if (!o.report.empty()) {
    nlohmann::json j;
    j["format"] = "saccade.train/1";
    j["node"] = target.name;
    j["plugin"] = td.id;
    j["classes"] = data.classes;
    j["train_samples"] = split.train.size();
    j["heldout_samples"] = split.heldout.size();
    j["split"] = split.description;
    j["evaluated_on"] = unsupervised ? "none" : on_heldout ? "heldout" : "training";
    j["accuracy"] = unsupervised ? nlohmann::json(nullptr) : nlohmann::json(accuracy);
    j["correct"] = correct;
    j["evaluated"] = predictions.size();
    nlohmann::json rows = nlohmann::json::array();
    for (size_t k = 0; k < k_count; ++k)
      rows.push_back(std::vector<uint64_t>(confusion[k].begin(), confusion[k].begin() + long(k_count)));
    j["confusion"] = rows;
    std::vector<uint64_t> none(k_count);
    for (size_t k = 0; k < k_count; ++k) none[k] = confusion[k][k_count];
    j["unpredicted"] = none;
    j["model"] = o.model;
    nlohmann::json results = nlohmann::json::array();
    for (size_t n = 0; n < predictions.size(); ++n) {
      const Sample& x = data.samples[measured[n]];
      results.push_back({{"sample", x.origin},
                         {"true", data.classes[x.label]},
                         {"predicted", predictions[n] == kNoPrediction
                                           ? nlohmann::json(nullptr)
                                           : nlohmann::json(data.classes[size_t(predictions[n])])}});
    }
    j["results"] = results;
    std::ofstream f(o.report);
    f << j.dump(2) << "\n";
    if (!f.flush()) throw Error("--report " + o.report + ": cannot write the file");
  }
}

}  // namespace
}  // namespace saccade::cli

namespace saccade::cli {

void add_train_verb(CLI::App& app) {
  auto opts = std::make_shared<TrainOptions>();
  CLI::App* cmd = app.add_subcommand(
      "train", "Fit a trainable node on labeled samples, save its model, report held-out accuracy");
  cmd->add_option("node", opts->node, "Node id or plugin library (LIB.so), without --config");
  cmd->add_option("-c,--config", opts->config, "Graph config holding the node (see --node)");
  cmd->add_option("--node", opts->node_name,
                  "With --config: the node's name in the graph; else which node of LIB.so");
  cmd->add_option("-p,--param", opts->params, "Param value NAME=VALUE for a node given by ID")
      ->allow_extra_args(false);
  cmd->add_option("--set", opts->sets, "With --config: override NODE.PARAM=VALUE")
      ->allow_extra_args(false);
  cmd->add_option("--features", opts->features,
                  "Feature file: CSV (label column + features) or libsvm");
  cmd->add_option("--format", opts->format, "csv or libsvm (default: by extension)");
  cmd->add_option("--images", opts->images, "Folder with one sub-folder of images per class");
  cmd->add_option("--classes", opts->classes,
                  "Class order (and, with --images, which sub-folders), comma-separated")
      ->delimiter(',');
  cmd->add_option("--model", opts->model, "Where to write the trained model")->required();
  cmd->add_option("--report", opts->report, "Also write the figures as JSON here");
  cmd->add_option("--holdout", opts->holdout, "Fraction of samples (or groups) held out, [0, 1)")
      ->capture_default_str();
  cmd->add_option("--seed", opts->seed, "Seed of the split and of the training order")
      ->capture_default_str();
  cmd->add_option("--group-delimiter", opts->group_delimiter,
                  "With --images: hold out whole groups; an image's group is its file name up "
                  "to this string (e.g. '_' for person07_a.png -> person07)");
  cmd->add_option("--passes", opts->passes,
                  "Times the training set is presented to an incremental node")
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", opts->quiet, "No progress lines");
  cmd->callback([opts] { run_train(*opts); });
}

}  // namespace saccade::cli
