// The `saccade emulate` verb: runs `saccade-emulate` (the protocol emulators of the device
// drivers, built beside `saccade`) with the remaining arguments, replacing this process so that
// stdio, signals and the exit code are the emulator's own.
#include "common.hpp"
#include "verbs.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace saccade::cli {

namespace {

std::filesystem::path emulator_path() {
  std::error_code error;
  std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error)
    throw Error("emulate: cannot tell where saccade is installed (/proc/self/exe: " +
                error.message() + ")");
  return self.parent_path() / "saccade-emulate";
}

[[noreturn]] void run_emulator(const std::vector<std::string>& arguments) {
  const std::filesystem::path program = emulator_path();
  if (::access(program.c_str(), X_OK) != 0)
    throw Error("emulate: " + program.string() + " is missing (" + std::strerror(errno) +
                "); it is built with the drivers (target saccade-emulate) and installed beside "
                "saccade");
  std::vector<char*> argv;
  std::string name = "saccade-emulate";
  argv.push_back(name.data());
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  ::execv(program.c_str(), argv.data());
  throw Error("emulate: cannot run " + program.string() + ": " + std::strerror(errno));
}

}  // namespace

void add_emulate_verb(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "emulate",
      "Serve a device's wire protocol on a loopback port or a pseudo-terminal, backed by the "
      "simulator, with injected faults (runs saccade-emulate; 'saccade emulate --help' lists the "
      "emulators)");
  // Every argument, --help included, belongs to saccade-emulate.
  cmd->set_help_flag();
  cmd->fallthrough(false);
  cmd->prefix_command();
  cmd->allow_extras();
  cmd->callback([cmd] {
    run_emulator(cmd->remaining());
  });
}

}  // namespace saccade::cli
