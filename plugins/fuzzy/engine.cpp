// saccade.fuzzy.engine — a Mamdani or Takagi-Sugeno fuzzy inference system run by fuzzylite
// 6.0, its rule base read from an FLL file or given inline, so that a user edits the rules
// without recompiling. Aguirre et al., "A fuzzy system for interest visual detection based on
// support vector machine", §3.2 (Distance, Angle, Attention → Interest:
// configs/rules/interest.fll).
//
// Ports: in  `objects` (objects, optional): each object's engine inputs are read from its
//            attributes; out `rated`: the same objects with every output variable written as
//            an attribute (overwritten if present, appended otherwise).
//        in  `values` (vector, optional): element i is the engine's input variable i (in FLL
//            order); out `result`: one element per output variable (FLL order), named after it.
//        Each output is produced when its input has a packet; both may be used at once.
// Params:
//   rules         path    FLL file of the engine (default ""); exactly one of rules, fll
//   fll           string  the FLL text itself, e.g. a YAML block scalar (default "")
//   inputs        string  "Variable=attribute, ..." engine input variable → object attribute;
//                         an input variable not listed reads the attribute of its own name
//                         (default "")
//   outputs       string  "Variable=attribute, ..." engine output variable → attribute written;
//                         an output variable not listed is written under its own name
//                         (default "")
//   out_of_range  enum    clamp|nan (default clamp). An input value outside its variable's
//                         range is clamped to the range (clamp, like fuzzylite's lock-range),
//                         or makes every output of that object or vector NaN (nan). A NaN
//                         input gives NaN outputs in both modes.
// The FLL must write out every operator (conjunction, disjunction, activation, and for
// Mamdani outputs implication, aggregation) and the defuzzifier with its resolution
// (fll.hpp): fuzzylite 6.0 has no defaults for some and silent ones for others, and a rule base
// whose results depend on hidden defaults is not reproducible. An output for which no rule
// fires takes the variable's `default:` (fuzzylite's default is NaN).
// An object that lacks a mapped attribute is an error naming the object and the attribute.
//
//   interest:
//     plugin: saccade.fuzzy.engine
//     inputs: { objects: attention.smoothed }
//     params:
//       rules: rules/interest.fll
//       inputs: "Distance=distance, Angle=angle, Attention=attention"
//       outputs: "Interest=interest"
#include <saccade/plugin.hpp>

#include "fll.hpp"

#include <fl/Headers.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace saccade::fuzzy {
namespace {

constexpr uint32_t kMinCapacity = 64;

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument("param 'rules': cannot read the FLL file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::invalid_argument("param 'rules': error reading '" + path + "'");
  return text.str();
}

// "A=a, B=b" → {{"A", "a"}, {"B", "b"}}; entries separated by commas or semicolons.
std::vector<std::pair<std::string, std::string>> parse_mapping(const std::string& text,
                                                               const char* param) {
  std::vector<std::pair<std::string, std::string>> out;
  std::string entries = text, entry;
  std::replace(entries.begin(), entries.end(), ';', ',');
  std::istringstream in(entries);
  while (std::getline(in, entry, ',')) {
    entry = trim(entry);
    if (entry.empty()) continue;
    const size_t eq = entry.find('=');
    const std::string key = eq == std::string::npos ? "" : trim(entry.substr(0, eq));
    const std::string value = eq == std::string::npos ? "" : trim(entry.substr(eq + 1));
    if (key.empty() || value.empty())
      throw std::invalid_argument(std::string("param '") + param + "': entry '" + entry +
                                  "' is not 'Variable=attribute'");
    if (value.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument(std::string("param '") + param + "': attribute name '" +
                                  value + "' is longer than " +
                                  std::to_string(SACCADE_NAME_SIZE - 1) + " bytes");
    for (const auto& [k, v] : out)
      if (k == key)
        throw std::invalid_argument(std::string("param '") + param + "': variable '" + key +
                                    "' is mapped twice");
    out.emplace_back(key, value);
  }
  return out;
}

template <class Variable>
std::string names_of(const std::vector<Variable*>& variables) {
  std::string names;
  for (const auto* v : variables) names += (names.empty() ? "" : ", ") + v->getName();
  return names;
}

// Attribute name for each variable: the mapping's, else the variable's own name.
template <class Variable>
std::vector<std::string> bind(const std::vector<Variable*>& variables, const std::string& text,
                              const char* param, const char* kind) {
  const auto mapping = parse_mapping(text, param);
  for (const auto& [variable, attribute] : mapping) {
    const bool known = std::any_of(variables.begin(), variables.end(),
                                   [&](const Variable* v) { return v->getName() == variable; });
    if (!known)
      throw std::invalid_argument(std::string("param '") + param + "': the engine has no " +
                                  kind + " variable '" + variable + "' (it has: " +
                                  names_of(variables) + ")");
  }
  std::vector<std::string> attributes;
  for (const Variable* v : variables) {
    std::string attribute = v->getName();
    for (const auto& [variable, mapped] : mapping)
      if (variable == v->getName()) attribute = mapped;
    if (attribute.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument(std::string("param '") + param + "': " + kind + " variable '" +
                                  v->getName() + "' needs an attribute name shorter than " +
                                  std::to_string(SACCADE_NAME_SIZE) + " bytes; map it");
    attributes.push_back(attribute);
  }
  return attributes;
}

const saccade_attribute_t* find_attribute(const saccade_object_t& o, const std::string& name) {
  for (uint32_t a = 0; a < o.attribute_count; ++a)
    if (std::strncmp(o.attributes[a].name, name.c_str(), SACCADE_NAME_SIZE) == 0)
      return &o.attributes[a];
  return nullptr;
}

class FuzzyEngine : public Node {
 public:
  static Description describe() {
    return Description("saccade.fuzzy.engine")
        .name("Fuzzy inference engine")
        .version("1.0.0")
        .summary("Mamdani or Takagi-Sugeno fuzzy system (fuzzylite) from an FLL rule base: "
                 "object attributes in, attributes out; or vector in, vector out")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, Garcia-Silvente, Paul, Munoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §3.2")
        .tags({"fuzzy", "rules", "decision"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("Objects whose attributes feed the engine's input variables."))
        .input(Port::of("values", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("One element per engine input variable, in FLL order."))
        .output(Port::of("rated", SACCADE_TYPE_OBJECTS)
                    .doc("The objects with one attribute per engine output variable."))
        .output(Port::of("result", SACCADE_TYPE_VECTOR)
                    .doc("One element per engine output variable, in FLL order, named."))
        .param(Param::Path("rules", "").doc(
            "FLL file of the engine (relative to the config file). Exactly one of rules and "
            "fll."))
        .param(Param::String("fll", "").doc("The engine as FLL text (instead of rules)."))
        .param(Param::String("inputs", "").doc(
            "'Variable=attribute, ...': the object attribute read for each input variable; "
            "unlisted variables read the attribute of their own name."))
        .param(Param::String("outputs", "").doc(
            "'Variable=attribute, ...': the attribute written for each output variable; "
            "unlisted variables are written under their own name."))
        .param(Param::Enum("out_of_range", {"clamp", "nan"}, "clamp")
                   .doc("An input outside its variable's range: clamp it to the range, or make "
                        "the outputs NaN."));
  }

  explicit FuzzyEngine(const Params& p) : clamp_(p.get_enum_label("out_of_range") == "clamp") {
    const std::string path = p.get_path("rules");
    const std::string inline_text = p.get_string("fll");
    if (path.empty() == trim(inline_text).empty())
      throw std::invalid_argument(
          path.empty() ? "no rule base: give param 'rules' (an FLL file) or 'fll' (FLL text)"
                       : "params 'rules' and 'fll' are both given; give only one");
    engine_ = path.empty() ? load_engine(inline_text, "param 'fll'")
                           : load_engine(read_file(path), path);
    inputs_ = engine_->inputVariables();
    outputs_ = engine_->outputVariables();
    input_attributes_ = bind(inputs_, p.get_string("inputs"), "inputs", "input");
    output_attributes_ = bind(outputs_, p.get_string("outputs"), "outputs", "output");
    results_.resize(outputs_.size());
  }

  saccade_status_t process(Context& ctx) {
    const Input objects = ctx.input("objects");
    const Input values = ctx.input("values");
    if (!objects.present() && !values.present()) return SACCADE_NO_OUTPUT;
    if (objects.present()) process_objects(ctx, objects.latest().objects());
    if (values.present()) process_values(ctx, values.latest().vector());
    return SACCADE_OK;
  }

 private:
  // Runs the engine on one set of input values (in variable order) into results_.
  void evaluate(const float* in) {
    bool valid = true;
    for (size_t k = 0; k < inputs_.size(); ++k) {
      fl::InputVariable* v = inputs_[k];
      double x = in[k];
      if (std::isnan(x)) {
        valid = false;
      } else if (x < v->getMinimum() || x > v->getMaximum()) {
        if (clamp_)
          x = std::clamp(x, v->getMinimum(), v->getMaximum());
        else
          valid = false;
      }
      v->setValue(x);
    }
    if (!valid) {
      std::fill(results_.begin(), results_.end(), std::numeric_limits<float>::quiet_NaN());
      return;
    }
    engine_->process();
    for (size_t k = 0; k < outputs_.size(); ++k)
      results_[k] = static_cast<float>(outputs_[k]->getValue());
  }

  void process_objects(Context& ctx, const saccade_objects_t& in) {
    if (in.count > 0 && (!in.items || in.item_size < sizeof(saccade_object_t) ||
                         in.count > in.capacity))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'objects': malformed objects packet (count " + std::to_string(in.count) +
                      ", capacity " + std::to_string(in.capacity) + ", item size " +
                      std::to_string(in.item_size) + ")");
    // A capacity that only grows keeps the packet pool from reallocating when the number of
    // objects changes.
    capacity_ = std::max({capacity_, in.count, kMinCapacity});
    Output<saccade_objects_t> out = ctx.alloc_objects("rated", capacity_);
    const auto* src = reinterpret_cast<const uint8_t*>(in.items);
    auto* dst = reinterpret_cast<uint8_t*>(out->items);
    const size_t copy = std::min<size_t>(in.item_size, out->item_size);
    scratch_.resize(inputs_.size());
    for (uint32_t k = 0; k < in.count; ++k) {
      auto& o = *reinterpret_cast<saccade_object_t*>(dst + size_t(k) * out->item_size);
      std::memcpy(&o, src + size_t(k) * in.item_size, copy);
      if (o.attribute_count > SACCADE_OBJECT_MAX_ATTRIBUTES)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'objects': object " + std::to_string(k) + " has attribute_count " +
                        std::to_string(o.attribute_count) + " > " +
                        std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES));
      for (size_t v = 0; v < inputs_.size(); ++v) {
        const saccade_attribute_t* a = find_attribute(o, input_attributes_[v]);
        if (!a)
          throw Error(SACCADE_ERROR_BAD_INPUT,
                      "input 'objects': object " + std::to_string(k) + " (id " +
                          std::to_string(o.id) + ") has no attribute '" + input_attributes_[v] +
                          "' for input variable '" + inputs_[v]->getName() +
                          "' (map another attribute with param 'inputs')");
        scratch_[v] = a->value;
      }
      evaluate(scratch_.data());
      for (size_t v = 0; v < outputs_.size(); ++v) set_attribute(o, k, v);
    }
    out->count = in.count;
  }

  void process_values(Context& ctx, const saccade_vector_t& in) {
    if (in.count != inputs_.size())
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'values': " + std::to_string(in.count) + " elements, but the engine "
                  "has " + std::to_string(inputs_.size()) + " input variables (" +
                  names_of(inputs_) + ")");
    if (!in.data) throw Error(SACCADE_ERROR_BAD_INPUT, "input 'values': vector has no data");
    evaluate(in.data);
    Output<saccade_vector_t> out =
        ctx.alloc_vector("result", static_cast<uint32_t>(outputs_.size()), true);
    for (size_t v = 0; v < outputs_.size(); ++v) {
      out->data[v] = results_[v];
      std::strncpy(out->names + v * SACCADE_NAME_SIZE, outputs_[v]->getName().c_str(),
                   SACCADE_NAME_SIZE - 1);
    }
  }

  // Writes results_[v] into the attribute of output variable v, overwriting or appending.
  void set_attribute(saccade_object_t& o, uint32_t index, size_t v) const {
    const std::string& name = output_attributes_[v];
    for (uint32_t a = 0; a < o.attribute_count; ++a)
      if (std::strncmp(o.attributes[a].name, name.c_str(), SACCADE_NAME_SIZE) == 0) {
        o.attributes[a].value = results_[v];
        return;
      }
    if (o.attribute_count >= SACCADE_OBJECT_MAX_ATTRIBUTES)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'objects': object " + std::to_string(index) + " already has " +
                      std::to_string(SACCADE_OBJECT_MAX_ATTRIBUTES) +
                      " attributes, no room for '" + name + "'");
    saccade_attribute_t& a = o.attributes[o.attribute_count++];
    std::memset(a.name, 0, SACCADE_NAME_SIZE);
    std::memcpy(a.name, name.data(), name.size());
    a.value = results_[v];
  }

  bool clamp_;
  std::unique_ptr<fl::Engine> engine_;
  std::vector<fl::InputVariable*> inputs_;
  std::vector<fl::OutputVariable*> outputs_;
  std::vector<std::string> input_attributes_, output_attributes_;
  std::vector<float> scratch_, results_;
  uint32_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(engine_node, FuzzyEngine)

}  // namespace saccade::fuzzy
