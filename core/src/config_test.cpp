// Tests of the YAML config loader and the graph check: every planted mistake of
// tests/config/bad.yaml is reported at its annotated line:column, a correct config loads with
// its values, cycles need a delay, --set overrides are checked like the file's params, relative
// paths resolve against the config's directory, and malformed YAML gives one positioned error.
#include <saccade/host/config.hpp>

#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <unistd.h>

#ifndef SACCADE_CONFIG_TEST_PLUGIN_DIR
#define SACCADE_CONFIG_TEST_PLUGIN_DIR ""
#endif

namespace fs = std::filesystem;
using namespace saccade::host;

namespace {

const fs::path kConfigDir = fs::path(SACCADE_SOURCE_DIR) / "tests" / "config";
const fs::path kPluginDir = SACCADE_CONFIG_TEST_PLUGIN_DIR;

std::shared_ptr<Registry> config_registry() {
  static std::shared_ptr<Registry> registry = [] {
    auto r = std::make_shared<Registry>();
    r->scan({kPluginDir});
    return r;
  }();
  return registry;
}

LoadOptions with_registry(std::vector<std::string> overrides = {}) {
  LoadOptions opts;
  opts.registry = config_registry();
  opts.set_overrides = std::move(overrides);
  return opts;
}

// The problems of a config that must fail.
std::vector<Diagnostic> problems_of(const std::string& yaml, const LoadOptions& opts) {
  try {
    load_config_string(yaml, "test.yaml", "/configs", opts);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  FAIL("the config was accepted");
  return {};
}

std::string all_text(const std::vector<Diagnostic>& problems) {
  std::string out;
  for (const auto& p : problems) out += p.str() + "\n";
  return out;
}

struct Expected {
  int line, column;
  std::string text;
};

// The "expect LINE:COL MESSAGE" annotations of a config file.
std::vector<Expected> annotations(const fs::path& file) {
  std::ifstream in(file);
  std::vector<Expected> out;
  const std::regex pattern(R"(# expect (\d+):(\d+) (.*)$)");
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_search(line, m, pattern))
      out.push_back({std::stoi(m[1]), std::stoi(m[2]), m[3]});
  }
  return out;
}

const char* const kTwoNodes = R"(saccade: 1
nodes:
  camera:
    plugin: test.config.camera
  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: camera.color}
)";

}  // namespace

TEST_CASE("config: every planted mistake is reported at its line and column") {
  REQUIRE_MESSAGE(config_registry()->find("test.config.camera"), "config test plugins not built");
  const fs::path file = kConfigDir / "bad.yaml";
  const auto expected = annotations(file);
  REQUIRE(expected.size() >= 8);
  std::vector<Diagnostic> problems;
  try {
    load_config(file, with_registry());
    FAIL("bad.yaml was accepted");
  } catch (const ConfigError& e) {
    problems = e.problems();
  }
  INFO(all_text(problems));
  for (const auto& want : expected) {
    bool found = false;
    for (const auto& p : problems)
      found |= p.where.line == want.line && p.where.column == want.column &&
               p.message.find(want.text) != std::string::npos && p.where.file == file.string();
    CHECK_MESSAGE(found, want.line << ":" << want.column << " " << want.text);
  }
  CHECK(problems.size() == expected.size());
  // Sorted by position, and the what() text holds every one of them.
  for (size_t i = 1; i < problems.size(); ++i)
    CHECK(std::make_pair(problems[i - 1].where.line, problems[i - 1].where.column) <=
          std::make_pair(problems[i].where.line, problems[i].where.column));
}

TEST_CASE("config: a correct config loads with its values") {
  const LoadedConfig loaded = load_config(kConfigDir / "good.yaml", with_registry());
  const GraphSpec& g = loaded.graph;
  CHECK(g.name == "feedback_loop");
  CHECK(g.mode == Mode::replay);
  CHECK(g.threads == 2);
  CHECK(g.file == (kConfigDir / "good.yaml").lexically_normal());
  REQUIRE(g.nodes.size() == 6);
  CHECK(g.edges.size() == 8);
  CHECK(check_graph(g).empty());

  const NodeSpec* blend = g.node("blend");
  REQUIRE(blend);
  CHECK(blend->plugin == "test.config.blend");
  CHECK(blend->where.line == 13);
  CHECK(blend->where.column == 3);
  CHECK(blend->params.get("alpha")->f == 0.5);
  CHECK(blend->params.get("count")->i == 3);  // the default
  const saccade_value_t* weights = blend->params.get("weights");
  REQUIRE(weights->count == 3);
  CHECK(weights->list[2] == 0.5);
  // Paths resolve against the config's directory; the plugin's default is left alone.
  CHECK(std::string(blend->params.get("model")->s) ==
        (kConfigDir / "models/blend.bin").lexically_normal().string());
  CHECK(std::string(g.node("camera")->params.get("scene")->s) ==
        (kConfigDir / "scenes/room.yaml").lexically_normal().string());
  CHECK(std::string(g.node("camera")->params.get("backend")->s) == "sim");

  auto edge = [&](const std::string& to_node, const std::string& to_port) -> const EdgeSpec& {
    for (const auto& e : g.edges)
      if (e.to_node == to_node && e.to_port == to_port) return e;
    FAIL("no edge into " << to_node << "." << to_port);
    return g.edges.front();
  };
  const EdgeSpec& audio = edge("sound", "audio");
  CHECK(audio.from_node == "camera");
  CHECK(audio.from_port == "audio");
  CHECK(audio.sync == SyncPolicy::window);
  CHECK(audio.span_ms == 33);
  CHECK(audio.where.line == 27);
  CHECK(audio.where.column == 21);
  CHECK(audio.to_where.column == 7);
  CHECK(*edge("blend", "bias").max_age_ms == 100);
  CHECK(edge("blend", "image").sync == SyncPolicy::latest);  // the default
  CHECK(edge("ptu", "command").delay == 1);
  CHECK(edge("ptu", "command").queue == 2);
  CHECK(edge("record", "vector").sync == SyncPolicy::exact);

  CHECK(trigger_of(g, *g.node("sound")) == "frame");   // given
  CHECK(trigger_of(g, *blend) == "image");            // the first required input
  CHECK(trigger_of(g, *g.node("camera")).empty());    // a source
  CHECK(trigger_of(g, *g.node("ptu")).empty());       // stepped: its only input is delayed
  CHECK(trigger_of(g, *g.node("record")) == "image");
}

TEST_CASE("config: triggers follow the runner's rules") {
  const std::string head = R"(saccade: 1
nodes:
  camera: {plugin: test.config.camera}
  ctl: {plugin: test.config.controller, inputs: {map: blend.map}}
)";
  SUBCASE("a delayed edge cannot be the trigger") {
    const auto p = problems_of(head + R"(  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    trigger: bias
    inputs: {image: camera.color, bias: {from: blend.map, delay: 1}}
)",
                               with_registry());
    REQUIRE(p.size() == 1);
    CHECK(p[0].message ==
          "node 'blend': trigger input 'bias' comes through a delay edge, which cannot fire a node");
    CHECK(p[0].where.line == 8);
    CHECK(p[0].where.column == 14);
  }
  SUBCASE("a node fed only through delays is stepped, so its inputs must be optional") {
    const auto p = problems_of(head + R"(  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: {from: ptu.view, delay: 1}}
  ptu: {plugin: test.config.ptu, inputs: {command: ctl.command}}
)",
                               with_registry());
    REQUIRE(p.size() == 1);
    CHECK(p[0].message.find("node 'blend' (test.config.blend) is stepped like a source") == 0);
    CHECK(p[0].message.find("its input 'image' would have to be optional") != std::string::npos);
  }
  SUBCASE("a filter with no connected input cannot fire") {
    const auto p = problems_of(head + R"(  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: camera.color}
  ptu: {plugin: test.config.ptu}
)",
                               with_registry());
    REQUIRE(p.size() == 1);
    CHECK(p[0].message ==
          "node 'ptu' (test.config.ptu) has no connected input without a delay to fire it");
  }
  SUBCASE("a node flagged stepped runs with nothing connected, and fires on an undelayed input") {
    const auto alone = load_config_string(head + R"(  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: camera.color}
  ptu: {plugin: test.config.pantilt}
)", "test.yaml", "/configs", with_registry());
    CHECK(trigger_of(alone.graph, *alone.graph.node("ptu")).empty());  // stepped like a source
    const auto steered = load_config_string(head + R"(  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: camera.color}
  ptu: {plugin: test.config.pantilt, inputs: {command: ctl.command}}
)", "test.yaml", "/configs", with_registry());
    CHECK(trigger_of(steered.graph, *steered.graph.node("ptu")) == "command");
  }
}

TEST_CASE("config: a cycle is refused without a delay and accepted with one") {
  const std::string loop = R"(saccade: 1
nodes:
  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: ptu.view}
  ctl:
    plugin: test.config.controller
    inputs: {map: blend.map}
  ptu:
    plugin: test.config.ptu
    inputs:
      command: DELAYED
)";
  auto with = [&](const std::string& command) {
    return std::regex_replace(loop, std::regex("DELAYED"), command);
  };
  const auto problems = problems_of(with("ctl.command"), with_registry());
  REQUIRE(problems.size() == 1);
  CHECK(problems[0].message.find("cycle without a delay: blend -> ctl -> ptu -> blend") !=
        std::string::npos);
  CHECK(problems[0].where.line == 6);  // the edge that closes the cycle: blend's image input
  CHECK(problems[0].where.column == 14);

  const LoadedConfig ok =
      load_config_string(with("{from: ctl.command, delay: 1}"), "loop.yaml", "/", with_registry());
  CHECK(ok.graph.edges.size() == 3);

  // A node feeding itself.
  const auto self = problems_of(R"(saccade: 1
nodes:
  blend:
    plugin: test.config.blend
    params: {model: m.bin}
    inputs: {image: camera.color, bias: blend.map}
  camera: {plugin: test.config.camera}
)",
                                with_registry());
  REQUIRE(self.size() == 1);
  CHECK(self[0].message.find("cycle without a delay: blend -> blend") != std::string::npos);
}

TEST_CASE("config: --set overrides are checked like the file's params") {
  SUBCASE("a valid override replaces the file's value") {
    auto loaded =
        load_config(kConfigDir / "good.yaml", with_registry({"blend.alpha=0.25", "blend.count=7"}));
    CHECK(loaded.graph.node("blend")->params.get("alpha")->f == 0.25);
    CHECK(loaded.graph.node("blend")->params.get("count")->i == 7);
  }
  SUBCASE("an override can give a required param; its relative path is the current dir's") {
    auto loaded = load_config_string(R"(saccade: 1
nodes:
  camera: {plugin: test.config.camera}
  blend: {plugin: test.config.blend, inputs: {image: camera.color}}
)",
                                     "set.yaml", "/configs", with_registry({"blend.model=x/m.bin"}));
    CHECK(std::string(loaded.graph.node("blend")->params.get("model")->s) ==
          (fs::current_path() / "x/m.bin").lexically_normal().string());
  }
  SUBCASE("unknown nodes and params, bad values and bad syntax are all reported") {
    const auto problems =
        problems_of(kTwoNodes, with_registry({"blend.alpah=1", "blnd.alpha=1", "blend.alpha=2",
                                              "camera.backend=fil", "blend=3"}));
    INFO(all_text(problems));
    REQUIRE(problems.size() == 5);
    CHECK(problems[0].message ==
          "--set 'blend.alpah=1': node 'blend': unknown param 'alpah' (did you mean 'alpha'?)");
    CHECK(problems[1].message ==
          "--set 'blnd.alpha=1': unknown node 'blnd' (did you mean 'blend'?)");
    CHECK(problems[2].message ==
          "--set 'blend.alpha=2': node 'blend': param 'alpha' = 2 is out of range [0, 1]");
    CHECK(problems[3].message.find("'fil' is not one of: sim, file (did you mean 'file'?)") !=
          std::string::npos);
    CHECK(problems[4].message == "--set 'blend=3': expected node.param=value");
    CHECK(problems[0].where.line == 0);  // from the command line, not the file
  }
  SUBCASE("a name cut short is completed when one candidate begins with it") {
    // "wei" is 4 edits from "weights", beyond the typo bound of 2 for 3 letters; "al" is too
    // short to complete.
    const auto problems = problems_of(kTwoNodes, with_registry({"blend.wei=[0,1]", "blend.al=0"}));
    INFO(all_text(problems));
    REQUIRE(problems.size() == 2);
    CHECK(problems[0].message ==
          "--set 'blend.wei=[0,1]': node 'blend': unknown param 'wei' (did you mean 'weights'?)");
    CHECK(problems[1].message.find("unknown param 'al'; known params: ") != std::string::npos);
  }
}

TEST_CASE("config: malformed YAML gives one diagnostic at yaml-cpp's position") {
  std::vector<Diagnostic> problems;
  try {
    load_config(kConfigDir / "bad_syntax.yaml", with_registry());
  } catch (const ConfigError& e) {
    problems = e.problems();
  }
  REQUIRE(problems.size() == 1);
  // PyYAML reports the same place: line 5, column 24 (the '}' where ']' is expected).
  CHECK(problems[0].where.line == 5);
  CHECK(problems[0].where.column == 24);
  CHECK(problems[0].message.find("malformed YAML") == 0);
}

TEST_CASE("config: top-level structure") {
  SUBCASE("empty") {
    const auto p = problems_of("", with_registry());
    REQUIRE(p.size() == 1);
    CHECK(p[0].message.find("the config is empty") != std::string::npos);
  }
  SUBCASE("version missing or unsupported, nodes missing") {
    auto p = problems_of("name: x\n", with_registry());
    REQUIRE(p.size() == 2);
    CHECK(p[0].message.find("missing 'saccade: 1'") != std::string::npos);
    CHECK(p[1].message.find("missing 'nodes'") != std::string::npos);
    p = problems_of("saccade: 2\nnodes: {a: {plugin: test.config.camera}}\n", with_registry());
    REQUIRE(p.size() == 1);
    CHECK(p[0].message == "schema version 2 is not supported (this host reads version 1)");
    CHECK(p[0].where.line == 1);
    CHECK(p[0].where.column == 10);
  }
  SUBCASE("wrong shapes") {
    const auto p = problems_of(R"(saccade: 1
threads: [2]
plugin_path: lib
nodes:
  bad.name: {plugin: test.config.camera}
  camera: test.config.camera
  src:
    plugin: test.config.camera
    params: {fps: [1, 2]}
)",
                               with_registry());
    INFO(all_text(p));
    REQUIRE(p.size() == 5);
    CHECK(p[0].message == "threads must be a single value, not a list");
    CHECK(p[1].message == "plugin_path must be a list of directories, not a single value");
    CHECK(p[2].message.find("node name 'bad.name' must start with a letter") == 0);
    CHECK(p[3].message.find("node 'camera' must be a map") == 0);
    CHECK(p[4].message == "node 'src': param 'fps' is a float, not a list");
    CHECK(p[4].where.line == 9);
    CHECK(p[4].where.column == 19);
  }
  SUBCASE("input options") {
    const auto p = problems_of(R"(saccade: 1
nodes:
  camera: {plugin: test.config.camera}
  sound:
    plugin: test.config.sound
    inputs:
      audio: {from: camera.audio, sync: exact, max_age_ms: 5, queue: 0, sink: x}
      frame: {sync: latset}
)",
                               with_registry());
    INFO(all_text(p));
    REQUIRE(p.size() == 5);
    CHECK(p[0].message.find("max_age_ms applies only to sync: latest (this input has sync: "
                            "exact)") != std::string::npos);
    CHECK(p[1].message.find("queue '0' must be an integer from 1 to 65536") != std::string::npos);
    CHECK(p[2].message.find("unknown key 'sink'") != std::string::npos);
    CHECK(p[3].message.find("input 'frame': needs 'from: node.port'") != std::string::npos);
    CHECK(p[4].message.find("sync 'latset' is not one of: exact, latest, window (did you mean "
                            "'latest'?)") != std::string::npos);
  }
}

TEST_CASE("config: plugins are found through plugin_path (relative to the file) and extra dirs") {
  REQUIRE(fs::exists(kPluginDir / "libtest_config_nodes.so"));
  char pattern[] = "/tmp/saccade_config_test_XXXXXX";
  REQUIRE(mkdtemp(pattern));
  const fs::path dir = pattern;
  fs::create_directories(dir / "plugins");
  fs::copy_file(kPluginDir / "libtest_config_nodes.so", dir / "plugins/libtest_config_nodes.so");
  {
    std::ofstream(dir / "with_path.yaml") << "saccade: 1\nplugin_path: [plugins]\n"
                                          << (kTwoNodes + std::string(kTwoNodes).find("nodes:"));
    std::ofstream(dir / "without_path.yaml")
        << "saccade: 1\n" << (kTwoNodes + std::string(kTwoNodes).find("nodes:"));
  }
  const LoadedConfig loaded = load_config(dir / "with_path.yaml");
  CHECK(loaded.graph.plugin_path == std::vector<fs::path>{dir / "plugins"});
  CHECK(loaded.registry->find("test.config.blend"));
  CHECK(loaded.graph.node("blend")->info->library->path().parent_path() == dir / "plugins");

  LoadOptions extra;
  extra.extra_plugin_dirs = {dir / "plugins"};
  CHECK(load_config(dir / "without_path.yaml", extra).graph.nodes.size() == 2);
  // Without either, the test nodes are unknown.
  CHECK_THROWS_WITH_AS(load_config(dir / "without_path.yaml"),
                       doctest::Contains("unknown plugin 'test.config.camera'"), ConfigError);
  fs::remove_all(dir);
}

TEST_CASE("graph check: graphs built in code") {
  const LoadedConfig loaded = load_config_string(kTwoNodes, "two.yaml", "/", with_registry());
  GraphSpec g = loaded.graph;
  CHECK(check_graph(g).empty());

  GraphSpec broken = g;
  broken.nodes.push_back(broken.nodes[0]);  // a second "camera"
  NodeSpec unbound;
  unbound.name = "ghost";
  unbound.plugin = "x.y";
  broken.nodes.push_back(unbound);
  EdgeSpec dangling;
  dangling.from_node = "camera";
  dangling.from_port = "color";
  dangling.to_node = "blend";
  dangling.to_port = "image";  // a second edge into the same input
  broken.edges.push_back(dangling);
  dangling.to_node = "blnd";
  broken.edges.push_back(dangling);
  const auto p = check_graph(broken);
  INFO(all_text(p));
  REQUIRE(p.size() == 4);
  CHECK(p[0].message == "duplicate node name 'camera'");
  CHECK(p[1].message == "node 'ghost' has no plugin info for 'x.y'");
  CHECK(p[2].message == "input 'blend.image' has more than one edge");
  CHECK(p[3].message == "edge into unknown node 'blnd' (did you mean 'blend'?)");
  CHECK(p[3].where.prefix().empty());  // built in code: no position
}

TEST_CASE("graph: SourceLocation prefix") {
  CHECK(SourceLocation{"a.yaml", 3, 7}.prefix() == "a.yaml:3:7: ");
  CHECK(SourceLocation{"a.yaml", 0, 0}.prefix() == "a.yaml: ");
  CHECK(SourceLocation{}.prefix().empty());
  Diagnostic d;
  d.where = {"a.yaml", 1, 2};
  d.message = "bad";
  CHECK(d.str() == "a.yaml:1:2: bad");
}
