// Tests of saccade.fuzzy.engine through the plugin ABI: the interest rule base of
// configs/rules/interest.fll on a grid of inputs against an independent Python Mamdani
// implementation (mamdani_reference.py) and against the fuzzylite command-line tool; hand-
// computed cases; the paper's qualitative behaviour (§3.2, §4); a Takagi-Sugeno engine; the
// object attribute mapping; out-of-range inputs; and every refusal with its message.
#include <saccade/test/harness.hpp>

#include <sstream>
#include <thread>

using namespace saccade::test;

namespace {
const char* kId = "saccade.fuzzy.engine";
const float kNaN = std::numeric_limits<float>::quiet_NaN();

const saccade_object_t& item(const PacketRef& p, uint32_t k) {
  REQUIRE(p.objects());
  REQUIRE(k < p.objects()->count);
  return *reinterpret_cast<const saccade_object_t*>(
      reinterpret_cast<const uint8_t*>(p.objects()->items) + size_t(k) * p.objects()->item_size);
}

std::map<std::string, std::string> interest_params(const std::string& mode = "clamp") {
  return {{"rules", SACCADE_INTEREST_FLL}, {"out_of_range", mode}};
}

// Interest of one (distance, angle, attention) point through the vector ports.
float interest(Harness& h, NodeInstance& node, float distance, float angle, float attention) {
  auto out = h.run(node, {PacketRef(), h.vector({distance, angle, attention})});
  REQUIRE(out.size() == 2);
  const std::vector<float> v = values_of(out[1]);
  REQUIRE(v.size() == 1);
  return v[0];
}

// The grid of the reference tests: the corners of every set, points between them, and values
// outside each range (distance in m, angle in degrees, attention in [0, 1]).
std::vector<std::array<float, 3>> grid() {
  const float distances[] = {-0.5f, 0, 0.6f, 1.2f, 1.5f, 1.8f, 2.4f, 3, 3.6f, 4.5f, 6, 7.5f};
  const float angles[] = {-100, -45, -30, -20, -10, -5, 0, 7, 10, 20, 30, 60, 95};
  const float attentions[] = {-0.2f, 0, 0.15f, 0.3f, 0.5f, 0.65f, 0.8f, 1, 1.3f};
  std::vector<std::array<float, 3>> points;
  for (float d : distances)
    for (float a : angles)
      for (float t : attentions) points.push_back({d, a, t});
  return points;
}

bool in_range(const std::array<float, 3>& p) {
  return p[0] >= 0 && p[0] <= 6 && p[1] >= -90 && p[1] <= 90 && p[2] >= 0 && p[2] <= 1;
}

std::string points_text(const std::vector<std::array<float, 3>>& points) {
  std::ostringstream text;
  text.precision(9);
  for (const auto& p : points) text << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  return text.str();
}

std::vector<double> parse_numbers(const std::string& text) {
  std::vector<double> out;
  std::istringstream in(text);
  for (std::string word; in >> word;) out.push_back(word == "nan" ? NAN : std::stod(word));
  return out;
}

std::vector<double> python_reference(const fs::path& dir, const std::string& fll,
                                     const std::vector<std::array<float, 3>>& points,
                                     const std::string& mode) {
  write_text(dir / "points.txt", points_text(points));
  const std::string script =
      "import runpy, sys\n"
      "sys.argv = ['mamdani_reference.py', r'" + fll + "', 'points.txt', '" + mode + "']\n"
      "runpy.run_path(r'" SACCADE_FUZZY_SOURCE_DIR "/mamdani_reference.py', "
      "run_name='__main__')\n";
  return parse_numbers(run_python(dir, script));
}

std::string run_command(const std::string& command) {
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  REQUIRE(pipe);
  std::string output;
  char chunk[4096];
  size_t got;
  while ((got = std::fread(chunk, 1, sizeof chunk, pipe)) > 0) output.append(chunk, got);
  REQUIRE_MESSAGE(pclose(pipe) == 0, command << " failed:\n" << output);
  return output;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE_MESSAGE(in.good(), "cannot read " << file);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A small Mamdani engine for the refusal tests; `drop` removes the line with that text.
std::string mamdani_fll(const std::string& drop = "", const std::string& replace = "",
                        const std::string& with = "") {
  std::string text =
      "Engine: small\n"
      "InputVariable: x\n"
      "  range: 0 1\n"
      "  term: low Ramp 1 0\n"
      "  term: high Ramp 0 1\n"
      "OutputVariable: y\n"
      "  range: 0 1\n"
      "  aggregation: Maximum\n"
      "  defuzzifier: Centroid 100\n"
      "  default: nan\n"
      "  term: small Triangle 0 0.25 0.5\n"
      "  term: big Triangle 0.5 0.75 1\n"
      "RuleBlock: rules\n"
      "  conjunction: Minimum\n"
      "  disjunction: Maximum\n"
      "  implication: Minimum\n"
      "  activation: General\n"
      "  rule: if x is low then y is small\n"
      "  rule: if x is high then y is big\n";
  if (!drop.empty()) {
    const size_t at = text.find(drop);
    REQUIRE(at != std::string::npos);
    text.erase(text.rfind('\n', at) + 1, text.find('\n', at) - text.rfind('\n', at));
  }
  if (!replace.empty()) {
    const size_t at = text.find(replace);
    REQUIRE(at != std::string::npos);
    text.replace(at, replace.size(), with);
  }
  return text;
}
}  // namespace

TEST_CASE("fuzzy engine: interest.fll equals the Python Mamdani reference on a grid") {
  Harness h;
  const fs::path dir = scratch_dir("python_reference");
  const auto points = grid();
  for (const std::string mode : {"clamp", "nan"}) {
    CAPTURE(mode);
    auto node = h.make(kId, interest_params(mode));
    const std::vector<double> expected = python_reference(dir, SACCADE_INTEREST_FLL, points, mode);
    REQUIRE(expected.size() == points.size());
    int compared = 0;
    for (size_t k = 0; k < points.size(); ++k) {
      CAPTURE(points[k][0]);
      CAPTURE(points[k][1]);
      CAPTURE(points[k][2]);
      const float got = interest(h, *node, points[k][0], points[k][1], points[k][2]);
      if (mode == "nan" && !in_range(points[k])) {
        CHECK(std::isnan(got));
        CHECK(std::isnan(expected[k]));
        continue;
      }
      REQUIRE(std::isfinite(expected[k]));
      CHECK(std::abs(double(got) - expected[k]) <= 1e-6);
      ++compared;
    }
    CHECK(compared >= (mode == "clamp" ? 1404 : 700));
  }
}

TEST_CASE("fuzzy engine: interest.fll equals the fuzzylite command-line tool on a grid") {
  const std::string cli = SACCADE_FUZZYLITE_CLI;
  if (cli.empty()) {
    MESSAGE("the fuzzylite command (Debian package fuzzylite) is not installed: skipped");
    return;
  }
  Harness h;
  const fs::path dir = scratch_dir("fuzzylite_cli");
  const auto points = grid();
  write_text(dir / "points.fld", points_text(points));
  // interest.fll locks its inputs to their ranges, so the tool clamps like out_of_range=clamp.
  run_command("'" + cli + "' -i '" SACCADE_INTEREST_FLL "' -o '" + (dir / "out.fld").string() +
              "' -of fld -d '" + (dir / "points.fld").string() + "' -decimals 9");
  std::istringstream lines(read_text(dir / "out.fld"));
  std::string header;
  std::getline(lines, header);
  CHECK(header == "Distance Angle Attention Interest");
  auto node = h.make(kId, interest_params());
  size_t k = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    const std::vector<double> row = parse_numbers(line);
    REQUIRE(row.size() == 4);
    REQUIRE(k < points.size());
    CAPTURE(line);
    CHECK(std::abs(row[0] - points[k][0]) < 1e-6);
    const float got = interest(h, *node, points[k][0], points[k][1], points[k][2]);
    // The tool prints 9 decimals.
    CHECK(std::abs(double(got) - row[3]) <= 1e-6);
    ++k;
  }
  CHECK(k == points.size());
}

TEST_CASE("fuzzy engine: hand-computed interest where every input sits in a core") {
  // One rule fires fully; its consequent is a symmetric triangle, so the centroid is its
  // centre: High attention, Low distance, Center → Very High (0.9); Medium/Medium/Center →
  // Medium (0.5); Low attention, High distance, Left → Very Low (0.1); High/High/Right → Low.
  Harness h;
  auto node = h.make(kId, interest_params());
  CHECK(interest(h, *node, 1.0f, 0, 1) == doctest::Approx(0.9).epsilon(1e-6));
  CHECK(interest(h, *node, 2.4f, 5, 0.5f) == doctest::Approx(0.5).epsilon(1e-6));
  CHECK(interest(h, *node, 5.0f, 60, 0) == doctest::Approx(0.1).epsilon(1e-6));
  CHECK(interest(h, *node, 4.0f, -45, 1) == doctest::Approx(0.3).epsilon(1e-6));
  // Two rules at 0.5 each (distance 1.8 m is half Low, half Medium; High attention, Center):
  // Very High and High clipped at 0.5, equal areas: centroid halfway, 0.8.
  CHECK(interest(h, *node, 1.8f, 0, 1) == doctest::Approx(0.8).epsilon(1e-6));
}

TEST_CASE("fuzzy engine: the paper's qualitative behaviour (§3.2, Fig. 4)") {
  Harness h;
  auto node = h.make(kId, interest_params());
  const auto points = grid();
  float highest = -1, lowest = 2;
  for (const auto& p : points) {
    const float v = interest(h, *node, p[0], p[1], p[2]);
    highest = std::max(highest, v);
    lowest = std::min(lowest, v);
  }
  // Near, frontal and attentive is the highest; far and looking away the lowest.
  CHECK(interest(h, *node, 0.6f, 0, 1) == doctest::Approx(highest).epsilon(1e-6));
  CHECK(interest(h, *node, 4.8f, 60, 0) == doctest::Approx(lowest).epsilon(1e-6));
  CHECK(highest > 0.85f);
  CHECK(lowest < 0.15f);

  // Fig. 4: the person at the core of each attention level (steady C, B, A) and of each angle
  // set, walking away through every distance: the interest never rises; it falls from near to
  // far whenever the person is centred or attentive.
  for (float attention : {0.0f, 0.5f, 1.0f}) {
    for (float angle : {-60.0f, -30.0f, 0.0f, 10.0f, 30.0f, 75.0f}) {
      CAPTURE(attention);
      CAPTURE(angle);
      float previous = 2;
      for (float d = 0; d <= 6.0001f; d += 0.05f) {
        const float v = interest(h, *node, d, angle, attention);
        CHECK(v <= previous + 1e-6f);
        previous = v;
      }
      const float near = interest(h, *node, 0.6f, angle, attention);
      const float far = interest(h, *node, 4.8f, angle, attention);
      if (attention > 0 || std::abs(angle) <= 10) CHECK(near > far + 0.1f);
    }
  }
  // Between the cores too, at the cores of Distance: nearer is never less interesting, more
  // attention never less, centred never less than to the side.
  for (float angle = -90; angle <= 90; angle += 7.5f)
    for (float attention = 0; attention <= 1.0001f; attention += 0.05f) {
      CAPTURE(angle);
      CAPTURE(attention);
      const float low = interest(h, *node, 0.6f, angle, attention);
      const float medium = interest(h, *node, 2.4f, angle, attention);
      const float high = interest(h, *node, 4.8f, angle, attention);
      CHECK(low >= medium - 1e-6f);
      CHECK(medium >= high - 1e-6f);
    }
  for (float d : {0.6f, 2.4f, 4.8f})
    for (float angle : {-60.0f, 0.0f, 20.0f}) {
      float previous = -1;
      for (float attention = 0; attention <= 1.0001f; attention += 0.05f) {
        const float v = interest(h, *node, d, angle, attention);
        CHECK(v >= previous - 1e-6f);
        previous = v;
      }
    }
  for (float d : {0.6f, 1.8f, 2.4f, 4.8f})
    for (float attention : {0.0f, 0.5f, 0.8f, 1.0f}) {
      const float centre = interest(h, *node, d, 0, attention);
      CHECK(centre >= interest(h, *node, d, 45, attention) - 1e-6f);
      CHECK(centre >= interest(h, *node, d, -45, attention) - 1e-6f);
    }
}

TEST_CASE("fuzzy engine: object attributes in, attributes out, through the mapping") {
  Harness h;
  auto params = interest_params();
  params["inputs"] = "Distance=distance; Angle=bearing";  // Attention reads 'Attention'
  params["outputs"] = "Interest=interest";
  auto node = h.make(kId, params);
  auto reference = h.make(kId, interest_params());
  const PacketRef in = h.objects({
      {"person", 1, 2, 3, 4, {{"distance", 1.0f}, {"bearing", 0}, {"Attention", 1}}},
      {"person", 5, 6, 7, 8,
       {{"interest", -3}, {"Attention", 0.3f}, {"distance", 2.9f}, {"bearing", -17}}},
  });
  auto out = h.run(*node, {in});
  REQUIRE(out[0]);
  CHECK_FALSE(out[1]);  // no vector this call, no vector out
  REQUIRE(out[0].objects()->count == 2);
  const saccade_object_t& a = item(out[0], 0);
  CHECK(a.attribute_count == 4);
  CHECK(attribute(a, "interest") == doctest::Approx(0.9).epsilon(1e-6));
  CHECK(attribute(a, "distance") == 1.0f);
  CHECK(a.box[2] == 3);
  CHECK(std::string(a.label) == "person");
  const saccade_object_t& b = item(out[0], 1);
  CHECK(b.attribute_count == 4);  // 'interest' overwritten in place
  CHECK(std::string(b.attributes[0].name) == "interest");
  CHECK(attribute(b, "interest") == interest(h, *reference, 2.9f, -17, 0.3f));
  CHECK(attribute(b, "interest") != -3);
  // The input packet is untouched.
  CHECK(attribute(item(in, 1), "interest") == -3);

  // Both ports in one call; no packet at all: no output.
  auto both = h.run(*node, {in, h.vector({1.0f, 0, 1})});
  CHECK(both[0].objects()->count == 2);
  CHECK(values_of(both[1])[0] == doctest::Approx(0.9).epsilon(1e-6));
  CHECK(names_of(both[1]) == std::vector<std::string>{"Interest"});
  auto none = node->process({{}, {}}, 0);
  CHECK(none.status == SACCADE_NO_OUTPUT);
}

TEST_CASE("fuzzy engine: out-of-range inputs are clamped, or give NaN with out_of_range=nan") {
  Harness h;
  auto clamp = h.make(kId, interest_params("clamp"));
  auto nan = h.make(kId, interest_params("nan"));
  CHECK(interest(h, *clamp, 9.0f, 120, 1.5f) == interest(h, *clamp, 6, 90, 1));
  CHECK(interest(h, *clamp, -1.0f, -95, -0.5f) == interest(h, *clamp, 0, -90, 0));
  CHECK(std::isnan(interest(h, *nan, 9.0f, 0, 1)));
  CHECK(std::isnan(interest(h, *nan, 1.0f, 0, 1.01f)));
  CHECK(interest(h, *nan, 6.0f, 90, 1) == interest(h, *clamp, 6, 90, 1));  // the ends are in
  // NaN in: NaN out, in both modes.
  CHECK(std::isnan(interest(h, *clamp, kNaN, 0, 1)));
  CHECK(std::isnan(interest(h, *nan, 1, kNaN, 1)));
  // And through objects.
  auto out = h.run(*nan, {h.objects({{"p", 0, 0, 1, 1,
                                      {{"Distance", 7}, {"Angle", 0}, {"Attention", 1}}}})});
  CHECK(std::isnan(attribute(item(out[0], 0), "Interest")));
}

TEST_CASE("fuzzy engine: a Takagi-Sugeno engine given inline (hand-computed)") {
  // y = (mu_low(x) * 0 + mu_high(x) * 10) / (mu_low + mu_high) = 10 x for ramps on [0, 1].
  const std::string fll =
      "Engine: sugeno\n"
      "InputVariable: x\n  range: 0 1\n  term: low Ramp 1 0\n  term: high Ramp 0 1\n"
      "OutputVariable: y\n  range: 0 10\n  defuzzifier: WeightedAverage TakagiSugeno\n"
      "  default: nan\n  term: zero Constant 0\n  term: ten Constant 10\n"
      "RuleBlock: rules\n  conjunction: Minimum\n  disjunction: Maximum\n"
      "  activation: General\n"
      "  rule: if x is low then y is zero\n  rule: if x is high then y is ten\n";
  Harness h;
  auto node = h.make(kId, {{"fll", fll}});
  for (float x : {0.0f, 0.1f, 0.25f, 0.5f, 0.9f, 1.0f}) {
    auto out = h.run(*node, {PacketRef(), h.vector({x})});
    CHECK(values_of(out[1])[0] == doctest::Approx(10 * x).epsilon(1e-6));
  }
  // A rule base on a file behaves as the same text inline.
  const fs::path dir = scratch_dir("inline");
  write_text(dir / "sugeno.fll", fll);
  auto from_file = h.make(kId, {{"rules", (dir / "sugeno.fll").string()}});
  auto out = h.run(*from_file, {PacketRef(), h.vector({0.37f})});
  CHECK(values_of(out[1])[0] == doctest::Approx(3.7).epsilon(1e-6));
}

TEST_CASE("fuzzy engine: the small Mamdani engine equals the Python reference") {
  Harness h;
  const fs::path dir = scratch_dir("small");
  write_text(dir / "small.fll", mamdani_fll());
  auto node = h.make(kId, {{"fll", mamdani_fll()}});
  std::vector<std::array<float, 3>> points;
  for (float x = 0; x <= 1.0001f; x += 0.125f) points.push_back({x, 0, 0});
  std::string text;
  for (const auto& p : points) text += std::to_string(p[0]) + "\n";
  write_text(dir / "points.txt", text);
  const std::string script =
      "import runpy, sys\n"
      "sys.argv = ['mamdani_reference.py', 'small.fll', 'points.txt', 'clamp']\n"
      "runpy.run_path(r'" SACCADE_FUZZY_SOURCE_DIR "/mamdani_reference.py', "
      "run_name='__main__')\n";
  const std::vector<double> expected = parse_numbers(run_python(dir, script));
  REQUIRE(expected.size() == points.size());
  for (size_t k = 0; k < points.size(); ++k) {
    auto out = h.run(*node, {PacketRef(), h.vector({points[k][0]})});
    CHECK(std::abs(values_of(out[1])[0] - expected[k]) <= 1e-6);
  }
  // x = 0 fires only 'small': the centroid of the triangle, 0.25.
  CHECK(expected[0] == doctest::Approx(0.25).epsilon(1e-9));
}

TEST_CASE("fuzzy engine: a rule base that leaves an operator or the resolution unset is refused") {
  Harness h;
  CHECK(h.create_error(kId, {{"fll", mamdani_fll()}}).empty());
  const struct {
    std::string drop, replace, with, message;
  } cases[] = {
      {"conjunction:", "", "",
       "param 'fll':13: RuleBlock 'rules' sets no conjunction operator (write e.g. "
       "'conjunction: Minimum'; fuzzylite has no default)"},
      {"disjunction:", "", "", "param 'fll':13: RuleBlock 'rules' sets no disjunction operator"},
      {"implication:", "", "", "param 'fll':13: RuleBlock 'rules' sets no implication operator"},
      {"activation:", "", "", "param 'fll':13: RuleBlock 'rules' sets no activation operator"},
      {"", "implication: Minimum", "implication: none",
       "RuleBlock 'rules' sets no implication operator"},
      {"aggregation:", "", "",
       "param 'fll':6: OutputVariable 'y' sets no aggregation operator (write e.g. "
       "'aggregation: Maximum'; fuzzylite has no default)"},
      {"defuzzifier:", "", "", "param 'fll':6: OutputVariable 'y' sets no defuzzifier"},
      {"", "Centroid 100", "Centroid",
       "param 'fll':9: OutputVariable 'y': 'Centroid' gives no resolution (write e.g. "
       "'defuzzifier: Centroid 1000'; fuzzylite would silently use 100)"},
      {"", "then y is big", "then y is huge",
       "param 'fll':19: rule 'if x is high then y is huge': "},
      {"", "Ramp 0 1", "Sigmoidal 0 1", "param 'fll': "},
      {"", "Ramp 0 1", "Wobble 0 1", "constructor of Term <Wobble> not registered"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.drop);
    CAPTURE(c.with);
    const std::string error =
        h.create_error(kId, {{"fll", mamdani_fll(c.drop, c.replace, c.with)}});
    CHECK_MESSAGE(contains(error, c.message), error);
    CHECK_FALSE(contains(error, "{at "));  // fuzzylite's own source positions are cut
  }
  // The same rule base on a file names the file.
  const fs::path dir = scratch_dir("refused");
  write_text(dir / "no_and.fll", mamdani_fll("conjunction:"));
  CHECK(contains(h.create_error(kId, {{"rules", (dir / "no_and.fll").string()}}),
                 (dir / "no_and.fll").string() + ":13: RuleBlock 'rules' sets no conjunction"));
}

TEST_CASE("fuzzy engine: bad params, bad files and bad inputs are refused with a message") {
  Harness h;
  CHECK(contains(h.create_error(kId, {}),
                 "no rule base: give param 'rules' (an FLL file) or 'fll' (FLL text)"));
  CHECK(contains(h.create_error(kId, {{"rules", SACCADE_INTEREST_FLL}, {"fll", mamdani_fll()}}),
                 "params 'rules' and 'fll' are both given; give only one"));
  CHECK(contains(h.create_error(kId, {{"rules", "/nonexistent/interest.fll"}}),
                 "param 'rules': cannot read the FLL file '/nonexistent/interest.fll'"));
  auto params = interest_params();
  params["inputs"] = "Distance=distance, Heading=angle";
  CHECK(contains(h.create_error(kId, params),
                 "param 'inputs': the engine has no input variable 'Heading' (it has: "
                 "Distance, Angle, Attention)"));
  params["inputs"] = "Distance";
  CHECK(contains(h.create_error(kId, params),
                 "param 'inputs': entry 'Distance' is not 'Variable=attribute'"));
  params["inputs"] = "Distance=a, Distance=b";
  CHECK(contains(h.create_error(kId, params), "param 'inputs': variable 'Distance' is mapped "
                                              "twice"));
  params["inputs"] = "";
  params["outputs"] = "Interest=" + std::string(40, 'x');
  CHECK(contains(h.create_error(kId, params), "param 'outputs': attribute name 'xxxx"));
  params["outputs"] = "Interes=interest";
  CHECK(contains(h.create_error(kId, params),
                 "param 'outputs': the engine has no output variable 'Interes' (it has: "
                 "Interest)"));

  auto node = h.make(kId, interest_params());
  auto expect_error = [&](const std::vector<PacketRef>& in, const std::string& message) {
    try {
      h.run(*node, in);
      FAIL("expected an error: " << message);
    } catch (const saccade::host::NodeError& e) {
      CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
      CHECK_MESSAGE(contains(e.what(), message), e.what());
    }
  };
  expect_error({h.objects({{"p", 0, 0, 1, 1, {{"Distance", 1}, {"Attention", 1}}}})},
               "input 'objects': object 0 (id 0) has no attribute 'Angle' for input variable "
               "'Angle' (map another attribute with param 'inputs')");
  expect_error({PacketRef(), h.vector({1, 2})},
               "input 'values': 2 elements, but the engine has 3 input variables (Distance, "
               "Angle, Attention)");
  std::vector<std::pair<std::string, float>> full = {{"Distance", 1}, {"Angle", 0},
                                                     {"Attention", 1}};
  for (const char* name : {"a3", "a4", "a5", "a6", "a7"}) full.push_back({name, 0});
  expect_error({h.objects({{"p", 0, 0, 1, 1, full}})},
               "input 'objects': object 0 already has 8 attributes, no room for 'Interest'");
  // The node stays usable after an error.
  CHECK(interest(h, *node, 1.0f, 0, 1) == doctest::Approx(0.9).epsilon(1e-6));
}

TEST_CASE("fuzzy engine: instances run concurrently on several threads give the serial results") {
  // The validator cannot create this node without a rule base, so its threading check is here:
  // each instance owns its fuzzylite engine.
  const auto points = grid();
  constexpr int kThreads = 4;
  std::vector<std::unique_ptr<Harness>> harnesses;
  std::vector<std::unique_ptr<NodeInstance>> nodes;
  std::vector<std::vector<PacketRef>> inputs(kThreads);
  for (int t = 0; t < kThreads; ++t) {
    harnesses.push_back(std::make_unique<Harness>());
    nodes.push_back(harnesses.back()->make(kId, interest_params()));
    for (const auto& p : points) inputs[t].push_back(harnesses.back()->vector({p[0], p[1], p[2]}));
  }
  std::vector<std::vector<float>> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      for (const PacketRef& in : inputs[t]) {
        auto r = nodes[t]->process({{}, {in}}, 0);
        const saccade_vector_t* v = r.status == SACCADE_OK && r.outputs.size() == 2 && r.outputs[1]
                                        ? r.outputs[1].vector()
                                        : nullptr;
        results[t].push_back(v && v->count == 1 ? v->data[0] : -1.0f);
      }
    });
  for (auto& thread : threads) thread.join();
  Harness h;
  auto serial = h.make(kId, interest_params());
  for (size_t k = 0; k < points.size(); ++k) {
    const float expected = interest(h, *serial, points[k][0], points[k][1], points[k][2]);
    for (int t = 0; t < kThreads; ++t) REQUIRE(results[t][k] == expected);
  }
}
