// FLL loading and the completeness checks of saccade.fuzzy.engine (see fll.hpp).
#include "fll.hpp"

#include <fl/Headers.h>

#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace saccade::fuzzy {
namespace {

std::string trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// fuzzylite's messages end with "{at <function> [line:N]}", the place in its own sources.
std::string clean(const std::string& message) {
  const size_t at = message.find("{at ");
  return trim(at == std::string::npos ? message : message.substr(0, at));
}

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

// One section of the FLL text as written: the keys it sets, with their lines. fuzzylite's
// importer does not say which keys were absent (it defaults some), hence this second reading.
struct Section {
  std::string kind, name;
  int line = 0;
  std::map<std::string, std::pair<std::string, int>> keys;  // first occurrence
  std::vector<std::pair<std::string, int>> rules;           // text after "rule:", line
};

std::vector<Section> sections_of(const std::string& text) {
  std::vector<Section> sections;
  std::istringstream in(text);
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    line = trim(line);
    const size_t colon = line.find(':');
    if (line.empty() || colon == std::string::npos) continue;
    const std::string key = trim(line.substr(0, colon));
    const std::string value = trim(line.substr(colon + 1));
    if (key == "Engine" || key == "InputVariable" || key == "OutputVariable" ||
        key == "RuleBlock") {
      sections.push_back(Section{key, value, number, {}, {}});
    } else if (!sections.empty()) {
      if (key == "rule") sections.back().rules.emplace_back(value, number);
      sections.back().keys.emplace(key, std::make_pair(value, number));
    }
  }
  return sections;
}

bool is_set(const Section& s, const std::string& key) {
  const auto it = s.keys.find(key);
  return it != s.keys.end() && !it->second.first.empty() && it->second.first != "none";
}

}  // namespace

std::unique_ptr<fl::Engine> load_engine(const std::string& text, const std::string& origin) {
  // fuzzylite logs rule syntax errors to stdout, which a plugin must never write to; the
  // checks below report them instead.
  fl::fuzzylite::setLogging(false);
  std::unique_ptr<fl::Engine> engine;
  try {
    engine.reset(fl::FllImporter().fromString(text));
  } catch (const std::exception& e) {
    throw std::invalid_argument(origin + ": " + clean(e.what()));
  }
  if (!engine) throw std::invalid_argument(origin + ": fuzzylite read no engine");
  if (engine->numberOfInputVariables() == 0)
    throw std::invalid_argument(origin + ": the engine has no InputVariable");
  if (engine->numberOfOutputVariables() == 0)
    throw std::invalid_argument(origin + ": the engine has no OutputVariable");
  if (engine->numberOfRuleBlocks() == 0)
    throw std::invalid_argument(origin + ": the engine has no RuleBlock");

  const std::vector<Section> sections = sections_of(text);
  auto where = [&](int line) { return origin + ":" + std::to_string(line) + ": "; };

  bool any_mamdani = false;
  for (const Section& s : sections) {
    if (s.kind != "OutputVariable" || !engine->hasOutputVariable(fl::Op::validName(s.name)))
      continue;
    const fl::OutputVariable* v = engine->getOutputVariable(fl::Op::validName(s.name));
    const std::string what = where(s.line) + "OutputVariable '" + s.name + "' ";
    if (!is_set(s, "defuzzifier") || !v->getDefuzzifier())
      throw std::invalid_argument(what + "sets no defuzzifier (write e.g. 'defuzzifier: "
                                         "Centroid 1000', or 'WeightedAverage' for "
                                         "Takagi-Sugeno)");
    if (dynamic_cast<const fl::IntegralDefuzzifier*>(v->getDefuzzifier())) {
      any_mamdani = true;
      const auto& [value, line] = s.keys.at("defuzzifier");
      if (words(value).size() < 2)
        throw std::invalid_argument(where(line) + "OutputVariable '" + s.name + "': '" + value +
                                    "' gives no resolution (write e.g. 'defuzzifier: " + value +
                                    " 1000'; fuzzylite would silently use " +
                                    std::to_string(fl::IntegralDefuzzifier::defaultResolution()) +
                                    ")");
      if (!is_set(s, "aggregation") || !v->fuzzyOutput()->getAggregation())
        throw std::invalid_argument(what + "sets no aggregation operator (write e.g. "
                                           "'aggregation: Maximum'; fuzzylite has no default)");
    }
  }
  for (const Section& s : sections) {
    if (s.kind != "RuleBlock") continue;
    const std::string what = where(s.line) + "RuleBlock '" + s.name + "' ";
    const auto need = [&](const char* key, const char* example) {
      if (!is_set(s, key))
        throw std::invalid_argument(what + "sets no " + key + " operator (write e.g. '" + key +
                                    ": " + example + "'; fuzzylite has no default)");
    };
    need("conjunction", "Minimum");
    need("disjunction", "Maximum");
    if (any_mamdani) need("implication", "Minimum");
    need("activation", "General");
  }

  // Rules that do not parse are left unloaded by fuzzylite (with a log line we silenced):
  // loading one again gives its message. fuzzylite keeps the rules in file order, so the k-th
  // rule of the engine is the k-th "rule:" line.
  std::vector<std::pair<std::string, int>> rule_lines;
  for (const Section& s : sections)
    rule_lines.insert(rule_lines.end(), s.rules.begin(), s.rules.end());
  std::size_t index = 0;
  for (std::size_t b = 0; b < engine->numberOfRuleBlocks(); ++b) {
    const fl::RuleBlock* block = engine->getRuleBlock(b);
    for (fl::Rule* rule : block->rules()) {
      const std::size_t k = index++;
      if (rule->isLoaded()) continue;
      int line = 0;
      if (k < rule_lines.size() && rule_lines[k].first == rule->getText()) {
        line = rule_lines[k].second;
      } else {
        for (const auto& [rule_text, number] : rule_lines)
          if (!line && rule_text == rule->getText()) line = number;
      }
      std::string message = "does not parse";
      try {
        rule->load(engine.get());
      } catch (const std::exception& e) {
        message = clean(e.what());
      }
      throw std::invalid_argument((line ? where(line) : origin + ": ") + "rule '" +
                                  rule->getText() + "': " + message);
    }
  }

  std::string status;
  if (!engine->isReady(&status))
    throw std::invalid_argument(origin + ": the engine is not ready: " + trim(status));
  return engine;
}

}  // namespace saccade::fuzzy
