// Tests of the plugin loader (Library::open on the test libraries of tests/plugins), the
// registry (scan, duplicates, lookup, suggestions, search path) and check_descriptor on
// hand-built descriptors.
#include <saccade/host/library.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using saccade::host::check_descriptor;
using saccade::host::edit_distance;
using saccade::host::Library;
using saccade::host::LoadError;
using saccade::host::Registry;

namespace {

fs::path test_plugin(const std::string& name) {
  return fs::path(SACCADE_TEST_PLUGIN_DIR) / ("libtest_" + name + ".so");
}

// The message of the LoadError thrown by opening `path`, or "" if it loads.
std::string load_error(const fs::path& path) {
  try {
    Library::open(path);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_contains(const std::vector<std::string>& texts, const std::string& part) {
  return std::any_of(texts.begin(), texts.end(), [&](const auto& t) { return contains(t, part); });
}

std::string joined(const std::vector<std::string>& texts) {
  std::string out;
  for (const auto& t : texts) out += t + "\n";
  return out;
}

// A valid filter descriptor (one input, one output, one float param in [0, 1]) whose parts a
// test can break one at a time.
struct DescriptorBuilder {
  saccade_port_desc_t in{sizeof(saccade_port_desc_t), "image", SACCADE_PORT_INPUT,
                         SACCADE_TYPE_IMAGE, nullptr, 0, 0, "in"};
  saccade_port_desc_t out{sizeof(saccade_port_desc_t), "map", SACCADE_PORT_OUTPUT,
                          SACCADE_TYPE_IMAGE, nullptr, 0, 0, "out"};
  saccade_param_desc_t alpha{};
  std::vector<const saccade_port_desc_t*> ports{&in, &out};
  std::vector<const saccade_param_desc_t*> params{&alpha};
  saccade_node_descriptor_t d{};

  DescriptorBuilder() {
    alpha.struct_size = sizeof alpha;
    alpha.name = "alpha";
    alpha.type = SACCADE_PARAM_FLOAT;
    alpha.flags = SACCADE_PARAM_HAS_MIN | SACCADE_PARAM_HAS_MAX;
    alpha.default_value.type = SACCADE_PARAM_FLOAT;
    alpha.default_value.f = 0.5;
    alpha.min = 0;
    alpha.max = 1;
    d.struct_size = sizeof d;
    d.id = "org.example.node";
    d.name = "Node";
    d.version = "1.0.0";
    d.summary = "Does things.";
    d.vendor = "Example";
    d.license = "MIT";
    d.kind = SACCADE_KIND_FILTER;
  }
  std::vector<std::string> problems() {
    d.ports = ports.data();
    d.port_count = static_cast<uint32_t>(ports.size());
    d.params = params.data();
    d.param_count = static_cast<uint32_t>(params.size());
    return check_descriptor(d);
  }
};

// Sets an environment variable for the lifetime of the object.
struct ScopedEnv {
  std::string name;
  ScopedEnv(const std::string& n, const std::string& value) : name(n) {
    setenv(name.c_str(), value.c_str(), 1);
  }
  ~ScopedEnv() { unsetenv(name.c_str()); }
};

std::string read_file(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace

TEST_CASE("edit_distance matches hand-computed Levenshtein distances") {
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("flaw", "lawn") == 2);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("same", "same") == 0);
  CHECK(edit_distance("alpah", "alpha") == 2);
}

TEST_CASE("a valid library loads with both descriptors and its entry data") {
  auto lib = Library::open(test_plugin("valid"));
  REQUIRE(lib->descriptors().size() == 2);
  CHECK(std::string(lib->descriptors()[0]->id) == "test.valid.source");
  CHECK(std::string(lib->descriptors()[1]->id) == "test.valid.filter");
  CHECK(std::string(lib->entry().library_name) == "saccade-test-valid");
  CHECK(std::string(lib->entry().library_version) == "2.0.1");
  CHECK(lib->entry().abi_version.major == 1u);
  CHECK(lib->path() == test_plugin("valid"));
  CHECK(lib->factory().count(&lib->factory()) == 2u);
}

TEST_CASE("a bare file name is loaded from the current directory, not the system path") {
  const fs::path previous = fs::current_path();
  fs::current_path(SACCADE_TEST_PLUGIN_DIR);
  std::string error;
  size_t nodes = 0;
  try {
    nodes = Library::open("libtest_valid.so")->descriptors().size();
  } catch (const LoadError& e) {
    error = e.what();
  }
  fs::current_path(previous);
  CHECK(error == "");
  CHECK(nodes == 2);
}

TEST_CASE("init and deinit are paired, also for two loads of one library") {
  const fs::path log = fs::temp_directory_path() / ("saccade_init_log_" + std::to_string(getpid()));
  fs::remove(log);
  {
    ScopedEnv env("SACCADE_TEST_INIT_LOG", log.string());
    auto a = Library::open(test_plugin("valid"));
    auto b = Library::open(test_plugin("valid"));
    CHECK(read_file(log) == "init\ninit\n");
    a.reset();
    CHECK(read_file(log) == "init\ninit\ndeinit\n");
  }
  CHECK(read_file(log) == "init\ninit\ndeinit\ndeinit\n");
  fs::remove(log);
}

TEST_CASE("every refusal names the file and the reason") {
  SUBCASE("another ABI major") {
    const auto path = test_plugin("abi2");
    CHECK(load_error(path) ==
          path.string() + ": built for Saccade ABI 2.0; this host supports 1.x");
  }
  SUBCASE("a newer minor than the host's") {
    const auto message = load_error(test_plugin("abi_newer_minor"));
    CHECK(contains(message, test_plugin("abi_newer_minor").string() + ": built for Saccade ABI 1." +
                                std::to_string(SACCADE_ABI_MINOR + 1) + ".0"));
    CHECK(contains(message, "newer than this host's 1." + std::to_string(SACCADE_ABI_MINOR)));
  }
  SUBCASE("init fails") {
    CHECK(load_error(test_plugin("init_fails")) ==
          test_plugin("init_fails").string() + ": the library's init() failed");
  }
  SUBCASE("no node factory") {
    CHECK(contains(load_error(test_plugin("no_factory")), "get_factory(\"saccade.factory.node/1\") returned NULL"));
  }
  SUBCASE("no entry symbol") {
    const auto message = load_error(test_plugin("no_entry"));
    CHECK(contains(message, test_plugin("no_entry").string() + ": not a Saccade plugin"));
  }
  SUBCASE("two nodes with one id in one library") {
    const auto message = load_error(test_plugin("dup_inside"));
    CHECK(contains(message, test_plugin("dup_inside").string()));
    CHECK(contains(message, "node 'test.dup_inside.node': id is used by two nodes"));
  }
  SUBCASE("a descriptor with several problems lists them all") {
    const auto message = load_error(test_plugin("bad_descriptor"));
    CHECK(contains(message, test_plugin("bad_descriptor").string() + ": invalid node descriptor"));
    CHECK(contains(message, "node 'test.bad_descriptor.node': version '1.0' is not SemVer"));
    CHECK(contains(message, "port 'Image': name must match [a-z][a-z0-9_]*"));
    CHECK(contains(message, "param 'alpha': default 1.5 is outside [0, 1]"));
    CHECK(contains(message, "param 'mode': default index 2 is outside [0, 1]"));
  }
  SUBCASE("missing file") {
    CHECK(load_error("/nonexistent/libnothing.so") == "/nonexistent/libnothing.so: no such file");
  }
  SUBCASE("a file that is not a shared object") {
    const fs::path fake = fs::temp_directory_path() / ("libfake_" + std::to_string(getpid()) + ".so");
    std::ofstream(fake) << "not an ELF file\n";
    const auto message = load_error(fake);
    CHECK(contains(message, fake.string() + ": cannot be loaded: "));
    fs::remove(fake);
  }
}

TEST_CASE("scanning the test plugin directory") {
  Registry registry;
  registry.scan({SACCADE_TEST_PLUGIN_DIR});
  std::vector<std::string> ids;
  for (const auto& n : registry.nodes()) ids.push_back(n->descriptor->id);
  // Sorted; only the valid libraries and the first of the duplicates contribute.
  CHECK(ids == std::vector<std::string>{"test.dup.node", "test.dup.only_b", "test.valid.filter",
                                        "test.valid.source"});
  const auto& problems = registry.problems();
  INFO(joined(problems));
  CHECK(problems.size() == 8);
  CHECK(any_contains(problems, "libtest_abi2.so: built for Saccade ABI 2.0; this host supports 1.x"));
  CHECK(any_contains(problems, "libtest_init_fails.so: the library's init() failed"));
  CHECK(any_contains(problems, "libtest_no_entry.so: not a Saccade plugin"));
  CHECK(any_contains(problems, test_plugin("dup_b").string() + ": node 'test.dup.node' is already provided by " +
                                   test_plugin("dup_a").string()));
  // The first library wins.
  CHECK(registry.find("test.dup.node")->library->path() == test_plugin("dup_a"));
  CHECK(registry.find("test.dup.only_b")->library->path() == test_plugin("dup_b"));
  CHECK(registry.find("test.nothing") == nullptr);

  SUBCASE("suggestions") {
    auto s = registry.suggest("test.valid.filtr");
    REQUIRE(!s.empty());
    CHECK(s[0] == "test.valid.filter");
    s = registry.suggest("filter");  // the last segment of an id
    REQUIRE(!s.empty());
    CHECK(s[0] == "test.valid.filter");
    CHECK(registry.suggest("completely.different.thing").empty());
  }
  SUBCASE("scanning again adds nothing and loads no library twice") {
    registry.scan({SACCADE_TEST_PLUGIN_DIR});
    CHECK(registry.nodes().size() == 4);
  }
  SUBCASE("add_library of a loaded file returns the same library") {
    auto lib = registry.add_library(test_plugin("valid"));
    CHECK(lib == registry.find("test.valid.source")->library);
    CHECK(registry.nodes().size() == 4);
  }
}

TEST_CASE("add_library refuses a duplicate id naming both files") {
  Registry registry;
  registry.add_library(test_plugin("dup_a"));
  try {
    registry.add_library(test_plugin("dup_b"));
    FAIL("expected a LoadError");
  } catch (const LoadError& e) {
    CHECK(std::string(e.what()) == test_plugin("dup_b").string() +
                                       ": node 'test.dup.node' is already provided by " +
                                       test_plugin("dup_a").string());
  }
  // Nothing of the refused library was registered.
  CHECK(registry.find("test.dup.only_b") == nullptr);
  CHECK_THROWS_AS(registry.add_library(test_plugin("abi2")), LoadError);
}

TEST_CASE("default search path order: extra, SACCADE_PLUGIN_PATH, build tree") {
  ScopedEnv env("SACCADE_PLUGIN_PATH", "/env/one::/env/two:/extra/a");
  auto dirs = Registry::default_search_path({"/extra/a", "/extra/b"});
  REQUIRE(dirs.size() >= 5);
  CHECK(dirs[0] == "/extra/a");
  CHECK(dirs[1] == "/extra/b");
  CHECK(dirs[2] == "/env/one");
  CHECK(dirs[3] == "/env/two");
  // This test runs from the build tree, so the build tree's plugin directory comes next; the
  // repeated /extra/a is dropped.
  CHECK(dirs[4] == fs::path(SACCADE_BUILD_PLUGIN_DIR));
}

TEST_CASE("check_descriptor accepts a valid descriptor") {
  DescriptorBuilder b;
  CHECK(b.problems().empty());
}

TEST_CASE("check_descriptor: ids") {
  for (const char* good : {"org.example.node", "saccade.image.temporal_blend", "a.b-c_2"}) {
    DescriptorBuilder b;
    b.d.id = good;
    CHECK_MESSAGE(b.problems().empty(), good);
  }
  for (const char* bad : {"", "nodot", ".org.node", "org.node.", "org..node", "Org.node", "org.nö",
                          "org.no de"}) {
    DescriptorBuilder b;
    b.d.id = bad;
    auto problems = b.problems();
    REQUIRE_MESSAGE(problems.size() == 1, bad);
    CHECK(contains(problems[0], "id "));
  }
  DescriptorBuilder b;
  b.d.id = nullptr;
  CHECK(b.problems() == std::vector<std::string>{"id is empty"});
}

TEST_CASE("check_descriptor: SemVer 2.0 versions") {
  for (const char* good : {"0.0.0", "1.2.3", "10.20.30", "1.0.0-alpha", "1.0.0-alpha.1",
                           "1.0.0-0.3.7", "1.0.0-x.7.z.92", "1.0.0+20130313144700",
                           "1.0.0-beta+exp.sha.5114f85", "1.0.0-rc.1+build.1"}) {
    DescriptorBuilder b;
    b.d.version = good;
    CHECK_MESSAGE(b.problems().empty(), good);
  }
  for (const char* bad : {"1", "1.0", "1.0.0.0", "01.0.0", "1.02.0", "v1.0.0", "1.0.0-",
                          "1.0.0-01", "1.0.0+", "1.0.0-a..b", "1.0.0-al_pha", " 1.0.0"}) {
    DescriptorBuilder b;
    b.d.version = bad;
    auto problems = b.problems();
    REQUIRE_MESSAGE(problems.size() == 1, bad);
    CHECK(problems[0] == "version '" + std::string(bad) +
                             "' is not SemVer 2.0 (MAJOR.MINOR.PATCH, e.g. '1.0.0')");
  }
}

TEST_CASE("check_descriptor: SPDX license expressions") {
  for (const char* good : {"MIT", "Apache-2.0", "Apache-2.0 OR MIT", "GPL-2.0-or-later",
                           "(MIT AND BSD-3-Clause) OR GPL-2.0+",
                           "GPL-2.0-only WITH Classpath-exception-2.0", "LicenseRef-Proprietary"}) {
    DescriptorBuilder b;
    b.d.license = good;
    CHECK_MESSAGE(b.problems().empty(), good);
  }
  for (const char* bad : {"MIT or Apache-2.0", "MIT AND", "(MIT", "MIT)", "Apache 2.0",
                          "MIT/GPL", "AND", "MIT WITH"}) {
    DescriptorBuilder b;
    b.d.license = bad;
    auto problems = b.problems();
    REQUIRE_MESSAGE(problems.size() == 1, bad);
    CHECK(contains(problems[0], "is not an SPDX expression"));
  }
}

TEST_CASE("check_descriptor: mandatory fields, kind and flags") {
  DescriptorBuilder b;
  b.d.name = "";
  b.d.summary = nullptr;
  b.d.vendor = "";
  b.d.license = nullptr;
  b.d.kind = 7;
  b.d.flags = 1u << 20;
  auto problems = b.problems();
  INFO(joined(problems));
  CHECK(any_contains(problems, "name is empty"));
  CHECK(any_contains(problems, "summary is empty"));
  CHECK(any_contains(problems, "vendor is empty"));
  CHECK(any_contains(problems, "license is empty"));
  CHECK(any_contains(problems, "kind 7 is not source (1), filter (2) or sink (3)"));
  CHECK(any_contains(problems, "flags: unknown bits 0x100000"));

  DescriptorBuilder small;
  small.d.struct_size = 8;
  CHECK(small.problems().size() == 1);
}

TEST_CASE("check_descriptor: ports") {
  SUBCASE("a source with an input") {
    DescriptorBuilder b;
    b.d.kind = SACCADE_KIND_SOURCE;
    CHECK(b.problems() == std::vector<std::string>{"kind is source but the node declares 1 input(s)"});
  }
  SUBCASE("a sink with an output") {
    DescriptorBuilder b;
    b.d.kind = SACCADE_KIND_SINK;
    CHECK(b.problems() == std::vector<std::string>{"kind is sink but the node declares 1 output(s)"});
  }
  SUBCASE("duplicate names, bad names, direction, type, formats") {
    DescriptorBuilder b;
    b.out.name = "image";
    CHECK(b.problems() == std::vector<std::string>{"port 'image' is declared twice"});
    b.out.name = "2map";
    CHECK(b.problems() == std::vector<std::string>{"port '2map': name must match [a-z][a-z0-9_]*"});
    b.out.name = "map";
    b.out.direction = 0;
    CHECK(any_contains(b.problems(), "port 'map': direction 0 is neither input (1) nor output (2)"));
    b.out.direction = SACCADE_PORT_OUTPUT;
    b.out.type = "";
    CHECK(b.problems() == std::vector<std::string>{"port 'map': type id is empty"});
    b.out.type = SACCADE_TYPE_IMAGE;
    const int32_t formats[] = {SACCADE_PIXEL_GRAY8, 42};
    b.out.formats = formats;
    b.out.format_count = 2;
    CHECK(b.problems() == std::vector<std::string>{"port 'map': formats[1] = 42 is not a pixel format"});
    b.out.formats = nullptr;
    CHECK(b.problems() == std::vector<std::string>{"port 'map': format_count is 2 but formats is NULL"});
  }
  SUBCASE("a NULL port") {
    DescriptorBuilder b;
    b.ports.push_back(nullptr);
    CHECK(b.problems() == std::vector<std::string>{"port #2 is NULL"});
  }
}

TEST_CASE("check_descriptor: params") {
  DescriptorBuilder b;
  SUBCASE("default outside the range") {
    b.alpha.default_value.f = 1.5;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': default 1.5 is outside [0, 1]"});
  }
  SUBCASE("one-sided range") {
    b.alpha.flags = SACCADE_PARAM_HAS_MIN;
    b.alpha.min = 2;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': default 0.5 is outside [2, inf)"});
  }
  SUBCASE("min greater than max") {
    b.alpha.min = 2;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': min 2 is greater than max 1"});
  }
  SUBCASE("non-finite bound and default") {
    b.alpha.max = NAN;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': max nan is not finite"});
    b.alpha.max = 1;
    b.alpha.default_value.f = INFINITY;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': default inf is not finite"});
  }
  SUBCASE("default of the wrong type") {
    b.alpha.default_value.type = SACCADE_PARAM_INT;
    CHECK(b.problems() ==
          std::vector<std::string>{"param 'alpha': default value has type int, expected float"});
  }
  SUBCASE("required params need no default") {
    b.alpha.flags |= SACCADE_PARAM_REQUIRED;
    b.alpha.default_value.type = 0;
    CHECK(b.problems().empty());
  }
  SUBCASE("invalid type and name, duplicate name") {
    b.alpha.type = 99;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': type 99 is not a param type"});
    b.alpha.type = SACCADE_PARAM_FLOAT;
    b.alpha.name = "Alpha";
    CHECK(b.problems() == std::vector<std::string>{"param 'Alpha': name must match [a-z][a-z0-9_]*"});
    b.alpha.name = "alpha";
    b.params.push_back(&b.alpha);
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha' is declared twice"});
  }
  SUBCASE("int default") {
    b.alpha.type = SACCADE_PARAM_INT;
    b.alpha.default_value = {SACCADE_PARAM_INT, false, 5, 0, nullptr, nullptr, 0};
    b.alpha.max = 4;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': default 5 is outside [0, 4]"});
  }
  SUBCASE("enums") {
    const char* labels[] = {"gray", "color", "gray"};
    b.alpha.type = SACCADE_PARAM_ENUM;
    b.alpha.flags = 0;
    b.alpha.default_value = {SACCADE_PARAM_ENUM, false, 0, 0, nullptr, nullptr, 0};
    b.alpha.enum_labels = labels;
    b.alpha.enum_count = 2;
    CHECK(b.problems().empty());
    b.alpha.default_value.i = 2;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': default index 2 is outside [0, 1]"});
    b.alpha.default_value.i = 0;
    b.alpha.enum_count = 3;
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': enum label 'gray' appears twice"});
    labels[1] = "";
    CHECK(any_contains(b.problems(), "param 'alpha': enum label #1 is empty"));
    b.alpha.enum_count = 0;
    CHECK(any_contains(b.problems(), "param 'alpha': an enum needs at least one label"));
  }
  SUBCASE("float lists") {
    const double values[] = {0.25, 0.5, 2.0};
    b.alpha.type = SACCADE_PARAM_FLOAT_LIST;
    b.alpha.default_value = {SACCADE_PARAM_FLOAT_LIST, false, 0, 0, nullptr, values, 2};
    b.alpha.list_min_count = 2;
    b.alpha.list_max_count = 3;
    CHECK(b.problems().empty());
    b.alpha.default_value.count = 3;
    CHECK(b.problems() ==
          std::vector<std::string>{"param 'alpha': default element 2 (2) is outside [0, 1]"});
    b.alpha.default_value.count = 1;
    CHECK(b.problems() ==
          std::vector<std::string>{"param 'alpha': default has 1 elements; allowed are 2 to 3"});
    b.alpha.default_value.count = 2;
    b.alpha.list_min_count = 4;
    CHECK(any_contains(b.problems(), "list_min_count 4 is greater than list_max_count 3"));
  }
  SUBCASE("strings need a non-NULL default") {
    b.alpha.type = SACCADE_PARAM_STRING;
    b.alpha.flags = 0;
    b.alpha.default_value = {SACCADE_PARAM_STRING, false, 0, 0, nullptr, nullptr, 0};
    CHECK(b.problems() == std::vector<std::string>{"param 'alpha': default string is NULL (use \"\")"});
  }
}
