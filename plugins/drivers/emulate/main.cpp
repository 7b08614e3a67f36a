// saccade-emulate: the protocol emulators the device backends are tested against, one
// subcommand each (`saccade emulate sick|ptu …` runs this program), plus `echo`, a trivial
// emulator that shows the serving framework and its faults on their own.
#include "emulators.hpp"
#include "serve.hpp"

#include <iostream>
#include <memory>

namespace saccade::emulate {

namespace {

void add_echo_command(CLI::App& app) {
  auto options = std::make_shared<ServeOptions>();
  CLI::App* command = app.add_subcommand(
      "echo", "Reply every chunk received as is (through the faults): tries the serving flags");
  add_serve_options(*command, *options);
  command->callback([options] {
    Faults faults(options->faults);
    Service echo{options->listen, "", [](Connection& connection) {
                   uint8_t buffer[4096];
                   for (;;) {
                     size_t got =
                         connection.read_some(buffer, sizeof buffer, std::chrono::seconds(1));
                     if (got) connection.reply(buffer, got);
                   }
                 }};
    serve({echo}, faults, *options);
  });
}

}  // namespace
}  // namespace saccade::emulate

int main(int argc, char** argv) {
  using namespace saccade::emulate;
  CLI::App app{"Protocol emulators for Saccade's device backends: each serves its device's wire "
               "protocol on a loopback TCP port or a pseudo-terminal, backed by the simulator, "
               "with faults injected on request. Prints 'listening on ADDRESS' when ready; "
               "stops on SIGINT/SIGTERM or the end of stdin and prints what it injected.",
               "saccade-emulate"};
  app.require_subcommand(1);
  add_sick_command(app);
  add_ptu_command(app);
  add_echo_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cout.flush();
    std::cerr << "saccade-emulate: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
