// Tests of ParamValues: defaults, parsing of every param type from text, range/label/length
// checks and their messages, unknown params, typed values, path resolution and the value
// array for create. The descriptor is test.valid.filter from tests/plugins/valid.c.
#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <string>
#include <vector>

using saccade::host::Library;
using saccade::host::ParamValues;

namespace {

// test.valid.filter params, in order: alpha float [0, 1] = 0.8; grayscale bool = true;
// count int [1, 10] = 3; mode enum {minmax, max} = max; label string = "hello";
// model path, required; weights float list [0, 1], 2 to 4 elements = [0.25, 0.75].
struct Fixture {
  std::shared_ptr<Library> lib =
      Library::open(std::filesystem::path(SACCADE_TEST_PLUGIN_DIR) / "libtest_valid.so");
  const saccade_node_descriptor_t& d = *lib->descriptors().at(1);
  ParamValues values{d};
};

}  // namespace

TEST_CASE_FIXTURE(Fixture, "defaults come from the descriptor") {
  CHECK(values.get("alpha")->f == doctest::Approx(0.8));
  CHECK(values.get("grayscale")->b == true);
  CHECK(values.get("count")->i == 3);
  CHECK(values.get("mode")->i == 1);
  CHECK(std::string(values.get("mode")->s) == "max");
  CHECK(std::string(values.get("label")->s) == "hello");
  REQUIRE(values.get("weights")->count == 2);
  CHECK(values.get("weights")->list[1] == 0.75);
  CHECK(values.get("nothing") == nullptr);
  CHECK(values.missing_required() == std::vector<std::string>{"model"});
  CHECK(values.set("model", "m.yml") == "");
  CHECK(values.missing_required().empty());
  CHECK(values.is_set("model"));
  CHECK_FALSE(values.is_set("alpha"));
}

TEST_CASE_FIXTURE(Fixture, "bool") {
  for (const char* t : {"true", "1", "yes", "on", "TRUE", " On "}) {
    REQUIRE(values.set("grayscale", "false") == "");
    CHECK_MESSAGE(values.set("grayscale", t) == "", t);
    CHECK(values.get("grayscale")->b == true);
  }
  for (const char* f : {"false", "0", "no", "off"}) {
    REQUIRE(values.set("grayscale", "true") == "");
    CHECK_MESSAGE(values.set("grayscale", f) == "", f);
    CHECK(values.get("grayscale")->b == false);
  }
  CHECK(values.set("grayscale", "maybe") ==
        "param 'grayscale': 'maybe' is not a bool (use true/false, yes/no, on/off or 1/0)");
}

TEST_CASE_FIXTURE(Fixture, "int") {
  CHECK(values.set("count", "7") == "");
  CHECK(values.get("count")->i == 7);
  CHECK(values.set("count", " +10 ") == "");
  CHECK(values.get("count")->i == 10);
  CHECK(values.set("count", "3.5") == "param 'count': '3.5' is not an integer");
  CHECK(values.set("count", "7x") == "param 'count': '7x' is not an integer");
  CHECK(values.set("count", "") == "param 'count': '' is empty, expected an integer");
  CHECK(values.set("count", "11") == "param 'count' = 11 is out of range [1, 10]");
  CHECK(values.set("count", "0") == "param 'count' = 0 is out of range [1, 10]");
  CHECK(values.set("count", "99999999999999999999") ==
        "param 'count': '99999999999999999999' does not fit in a 64-bit integer");
  // A refused value leaves the previous one.
  CHECK(values.get("count")->i == 10);
}

TEST_CASE_FIXTURE(Fixture, "float") {
  CHECK(values.set("alpha", "0.25") == "");
  CHECK(values.get("alpha")->f == 0.25);
  CHECK(values.set("alpha", "1") == "");
  CHECK(values.get("alpha")->f == 1.0);
  CHECK(values.set("alpha", "1e-3") == "");
  CHECK(values.get("alpha")->f == 0.001);
  CHECK(values.set("alpha", "1.5") == "param 'alpha' = 1.5 is out of range [0, 1]");
  CHECK(values.set("alpha", "-0.1") == "param 'alpha' = -0.1 is out of range [0, 1]");
  CHECK(values.set("alpha", "nan") == "param 'alpha': 'nan' is not a finite number");
  CHECK(values.set("alpha", "inf") == "param 'alpha': 'inf' is not a finite number");
  CHECK(values.set("alpha", "1e999") == "param 'alpha': '1e999' is too large for a double");
  CHECK(values.set("alpha", "0.5x") == "param 'alpha': '0.5x' is not a number");
  CHECK(values.get("alpha")->f == 0.001);
}

TEST_CASE_FIXTURE(Fixture, "enum") {
  CHECK(values.set("mode", "minmax") == "");
  CHECK(values.get("mode")->i == 0);
  CHECK(std::string(values.get("mode")->s) == "minmax");
  CHECK(values.set("mode", "minmx") ==
        "param 'mode': 'minmx' is not one of: minmax, max (did you mean 'minmax'?)");
  CHECK(values.set("mode", "MAX") ==
        "param 'mode': 'MAX' is not one of: minmax, max (did you mean 'max'?)");
  CHECK(values.set("mode", "logarithmic") == "param 'mode': 'logarithmic' is not one of: minmax, max");
  saccade_value_t by_index{};
  by_index.type = SACCADE_PARAM_ENUM;
  by_index.i = 1;
  CHECK(values.set_value("mode", by_index) == "");
  CHECK(std::string(values.get("mode")->s) == "max");
  by_index.i = 2;
  CHECK(values.set_value("mode", by_index) ==
        "param 'mode': index 2 is outside [0, 1] (minmax, max)");
}

TEST_CASE_FIXTURE(Fixture, "string and path are kept as given") {
  CHECK(values.set("label", " two words ") == "");
  CHECK(std::string(values.get("label")->s) == " two words ");
  CHECK(values.set("model", "models/../m.yml") == "");
  CHECK(std::string(values.get("model")->s) == "models/../m.yml");
}

TEST_CASE_FIXTURE(Fixture, "float list") {
  CHECK(values.set("weights", "[0.1, 0.2, 0.3]") == "");
  auto* v = values.get("weights");
  REQUIRE(v->count == 3);
  CHECK(v->list[0] == 0.1);
  CHECK(v->list[2] == 0.3);
  CHECK(values.set("weights", "0.5,1") == "");
  REQUIRE(values.get("weights")->count == 2);
  CHECK(values.get("weights")->list[1] == 1.0);
  CHECK(values.set("weights", "[0.1]") == "param 'weights' has 1 element; allowed are 2 to 4");
  CHECK(values.set("weights", "[]") == "param 'weights' has 0 elements; allowed are 2 to 4");
  CHECK(values.set("weights", "0,0,0,0,0") == "param 'weights' has 5 elements; allowed are 2 to 4");
  CHECK(values.set("weights", "[0.1, 2]") ==
        "param 'weights': element 2 = 2 is out of range [0, 1]");
  CHECK(values.set("weights", "[0.1, x]") ==
        "param 'weights': element 2 'x' of '[0.1, x]' is not a number");
  CHECK(values.set("weights", "[0.1, ]") ==
        "param 'weights': element 2 '' of '[0.1, ]' is empty, expected a number");
  CHECK(values.set("weights", "[0.1, 0.2") ==
        "param 'weights': '[0.1, 0.2' has '[' without a closing ']'");
  CHECK(values.get("weights")->count == 2);
}

TEST_CASE_FIXTURE(Fixture, "unknown params") {
  CHECK(values.set("alpah", "0.5") == "unknown param 'alpah' (did you mean 'alpha'?)");
  CHECK(values.set("Count", "5") == "unknown param 'Count' (did you mean 'count'?)");
  CHECK(values.set("zzzzzzzz", "1") ==
        "unknown param 'zzzzzzzz'; known params: alpha, grayscale, count, mode, label, model, "
        "weights");
  saccade_value_t v{};
  v.type = SACCADE_PARAM_BOOL;
  CHECK(values.set_value("grayscal", v) == "unknown param 'grayscal' (did you mean 'grayscale'?)");
}

TEST_CASE_FIXTURE(Fixture, "typed values convert numbers only without loss") {
  saccade_value_t v{};
  v.type = SACCADE_PARAM_INT;
  v.i = 1;
  CHECK(values.set_value("alpha", v) == "");
  CHECK(values.get("alpha")->f == 1.0);
  v.type = SACCADE_PARAM_FLOAT;
  v.f = 4.0;
  CHECK(values.set_value("count", v) == "");
  CHECK(values.get("count")->i == 4);
  v.f = 4.5;
  CHECK(values.set_value("count", v) == "param 'count': 4.5 is not an integer");
  v.type = SACCADE_PARAM_STRING;
  v.s = "true";
  CHECK(values.set_value("grayscale", v) ==
        "param 'grayscale': expected a value of type bool, got string");
}

TEST_CASE_FIXTURE(Fixture, "format gives text that set reads back") {
  REQUIRE(values.set("model", "m.yml") == "");
  REQUIRE(values.set("alpha", "0.1") == "");
  for (uint32_t k = 0; k < d.param_count; ++k) {
    const saccade_param_desc_t& p = *d.params[k];
    const std::string text = ParamValues::format(p, *values.get(p.name));
    ParamValues other(d);
    CHECK_MESSAGE(other.set(p.name, text) == "", p.name);
    CHECK(ParamValues::format(p, *other.get(p.name)) == text);
  }
  CHECK(ParamValues::format(*d.params[0], *values.get("alpha")) == "0.1");
  CHECK(ParamValues::format(*d.params[6], *values.get("weights")) == "[0.25, 0.75]");
  CHECK(ParamValues::format(*d.params[3], *values.get("mode")) == "max");
  CHECK(ParamValues::format(*d.params[1], *values.get("grayscale")) == "true");
}

TEST_CASE_FIXTURE(Fixture, "c_values is in descriptor order and survives copies") {
  REQUIRE(values.set("label", "a fairly long label that does not fit in a small string") == "");
  REQUIRE(values.set("weights", "[0.1, 0.2, 0.3]") == "");
  ParamValues copy(values);
  REQUIRE(values.set("label", "changed") == "");
  auto c = copy.c_values();
  REQUIRE(c.size() == 7);
  CHECK(c[0].type == SACCADE_PARAM_FLOAT);
  CHECK(c[0].f == doctest::Approx(0.8));
  CHECK(std::string(c[4].s) == "a fairly long label that does not fit in a small string");
  CHECK(c[6].count == 3);
  CHECK(c[6].list[2] == 0.3);
  CHECK(std::string(values.c_values()[4].s) == "changed");
  ParamValues assigned(d);
  assigned = copy;
  CHECK(assigned.c_values()[4].s != copy.c_values()[4].s);  // its own storage
  CHECK(std::string(assigned.c_values()[4].s) == std::string(copy.c_values()[4].s));
  // A required, unset string is "" rather than NULL.
  CHECK(std::string(ParamValues(d).c_values()[5].s) == "");
}

TEST_CASE_FIXTURE(Fixture, "resolve_paths makes relative, explicitly set paths absolute") {
  REQUIRE(values.set("model", "models/face.yml") == "");
  values.resolve_paths("/configs/demo");
  CHECK(std::string(values.get("model")->s) == "/configs/demo/models/face.yml");
  REQUIRE(values.set("model", "/abs/m.yml") == "");
  values.resolve_paths("/configs/demo");
  CHECK(std::string(values.get("model")->s) == "/abs/m.yml");
  // Strings are not paths.
  REQUIRE(values.set("label", "rel/x") == "");
  values.resolve_paths("/configs");
  CHECK(std::string(values.get("label")->s) == "rel/x");
}

TEST_CASE("type names and ranges as text") {
  CHECK(std::string(ParamValues::type_name(SACCADE_PARAM_FLOAT_LIST)) == "float_list");
  CHECK(std::string(ParamValues::type_name(SACCADE_PARAM_ENUM)) == "enum");
  CHECK(std::string(ParamValues::type_name(42)) == "unknown");
  saccade_param_desc_t p{};
  p.flags = SACCADE_PARAM_HAS_MIN;
  p.min = 0.5;
  CHECK(ParamValues::range_text(p) == "[0.5, inf)");
  p.flags = SACCADE_PARAM_HAS_MAX;
  p.max = 3;
  CHECK(ParamValues::range_text(p) == "(-inf, 3]");
  p.flags = 0;
  CHECK(ParamValues::range_text(p) == "(-inf, inf)");
}
