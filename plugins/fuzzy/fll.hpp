// Loading a fuzzylite engine from FLL text, with the checks saccade.fuzzy.engine adds to
// fuzzylite's own: every operator and the defuzzifier's resolution written out in the text
// (fuzzylite 6.0 fills some of them in silently, leaves others unset), every rule parsed.
#pragma once

#include <fl/Engine.h>

#include <memory>
#include <string>

namespace saccade::fuzzy {

// Parses `text` (FLL) and checks it. `origin` names the text in messages: a file path, or
// "param 'fll'". Throws std::invalid_argument with "<origin>:<line>: <what is wrong>" (the line
// of the section at fault) for a syntax error, an unknown term or operator, a rule that does
// not parse, or a missing operator:
//   RuleBlock:       conjunction, disjunction, activation, and implication when any output
//                    variable is Mamdani (has an integral defuzzifier);
//   OutputVariable:  defuzzifier; for an integral defuzzifier (Centroid, Bisector, ...) its
//                    resolution and the aggregation operator.
// Takagi-Sugeno outputs (WeightedAverage, WeightedSum) need no aggregation or implication.
std::unique_ptr<fl::Engine> load_engine(const std::string& text, const std::string& origin);

}  // namespace saccade::fuzzy
