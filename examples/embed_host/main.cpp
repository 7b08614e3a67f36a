// A small application embedding the Saccade host: it builds a graph in code (or loads a YAML
// config), runs it, and receives the output packets through a callback.
//
//   embed_host [--plugin-path DIR]...                  build: counter -> threshold, count masks
//   embed_host [--plugin-path DIR]... CONFIG NODE.PORT  load CONFIG, print NODE.PORT's packets
//
// The in-code graph uses the counting source of the runner's test nodes (libtest_graph.so,
// GRAY8 frames filled with the frame index) and the first-party saccade.image.threshold; it
// prints how many of the 200 masks are white (frames 101..199 are above the threshold 100).
#include <saccade/host/config.hpp>
#include <saccade/host/runner.hpp>

#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace host = saccade::host;

namespace {

int run_built_in_code(const std::vector<std::filesystem::path>& plugin_dirs) {
  host::Registry registry;
  registry.scan(host::Registry::default_search_path(plugin_dirs));

  host::GraphSpec graph;
  graph.name = "embedded";
  host::add_node(graph, registry, "camera", "test.graph.counter",
                 {{"count", "200"}, {"width", "32"}, {"height", "24"}});
  host::add_node(graph, registry, "mask", "saccade.image.threshold",
                 {{"mode", "fixed"}, {"value", "100"}});
  host::add_edge(graph, "camera.image", "mask.image");

  host::Runner runner(std::move(graph));
  int frames = 0, white = 0;
  runner.on_output("mask.thresholded", [&](const host::PacketRef& packet) {
    const saccade_image_t* image = packet.image();
    ++frames;
    if (image->data[0] == 255) ++white;
  });
  runner.run();
  std::printf("frames: %d, white masks: %d\n", frames, white);
  return 0;
}

int run_config(const std::string& config, const std::string& output,
               const std::vector<std::filesystem::path>& plugin_dirs) {
  host::LoadOptions options;
  options.extra_plugin_dirs = plugin_dirs;
  host::LoadedConfig loaded = host::load_config(config, options);
  host::Runner runner(std::move(loaded.graph));
  runner.on_output(output, [](const host::PacketRef& packet) {
    std::printf("%s at %lld ns", packet->type, static_cast<long long>(packet->timestamp_ns));
    if (const saccade_vector_t* v = packet.vector())
      for (uint32_t i = 0; i < v->count; ++i) std::printf("%s%g", i ? " " : ": ", double(v->data[i]));
    if (const saccade_image_t* image = packet.image()) std::printf(": %ux%u", image->width, image->height);
    std::printf("\n");
  });
  runner.run();
  const host::RunProfile profile = runner.profile();
  for (const auto& node : profile.nodes)
    std::printf("%s: %llu calls, mean %.3f ms\n", node.name.c_str(),
                static_cast<unsigned long long>(node.calls), node.mean_ns * 1e-6);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> plugin_dirs;
  std::vector<std::string> args;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--plugin-path") == 0 && i + 1 < argc) plugin_dirs.emplace_back(argv[++i]);
    else args.emplace_back(argv[i]);
  }
  try {
    if (args.empty()) return run_built_in_code(plugin_dirs);
    if (args.size() == 2) return run_config(args[0], args[1], plugin_dirs);
    std::fprintf(stderr, "usage: embed_host [--plugin-path DIR]... [CONFIG NODE.PORT]\n");
    return 2;
  } catch (const host::ConfigError& e) {
    for (const auto& problem : e.problems()) std::fprintf(stderr, "%s\n", problem.str().c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "embed_host: %s\n", e.what());
    return 1;
  }
}
