// The serving framework every emulator subcommand uses: the generic flags (--listen and the
// faults), and serve(), which opens the emulator's ports, prints the one "listening on" line the
// tests wait for, serves until SIGINT/SIGTERM or end of stdin, and prints what was injected.
#pragma once

#include "../device/loopback_server.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace saccade::emulate {

using device::ClientGone;
using device::Connection;
using device::Fault;
using device::Faults;
using device::FaultSettings;

struct ServeOptions {
  std::string listen = "tcp://127.0.0.1:0";  // or "pty"
  FaultSettings faults;
  bool ignore_stdin = false;  // keep serving after stdin ends (e.g. started with < /dev/null &)
};

// Adds --listen, --garbage, --truncate, --late, --late-ms, --disconnect-after, --down-ms,
// --seed and --ignore-stdin to an emulator's subcommand.
void add_serve_options(CLI::App& command, ServeOptions& options);
// Adds a protocol-specific fault's probability flag: Fault::corrupt_crc -> --corrupt-crc P.
void add_fault_option(CLI::App& command, ServeOptions& options, Fault fault,
                      const std::string& description);

struct Service {
  std::string listen;  // as for --listen
  std::string label;   // "" for the emulator's main port, else e.g. "tilt", "camera"
  device::LoopbackServer::Session session;
  Faults* faults = nullptr;  // nullptr: the faults given to serve()
};

// Opens every service's port (a failure throws, naming it), prints one line on stdout and
// flushes it — "listening on tcp://127.0.0.1:40123" plus " tilt=tcp://127.0.0.1:40124" for each
// labelled service — serves each on its own thread until SIGINT, SIGTERM or end of stdin (when
// stdin is a pipe, socket or terminal and not ignore_stdin), then prints
// "faults injected: ... (replies R, connections C)" and returns 0.
int serve(const std::vector<Service>& services, Faults& faults, const ServeOptions& options);

}  // namespace saccade::emulate
