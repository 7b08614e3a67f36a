// The protocol emulators of `saccade-emulate`: each adds its subcommand to the app (its flags,
// the generic serving flags of serve.hpp, and a callback that serves until stopped).
#pragma once

#include <CLI/CLI.hpp>

namespace saccade::emulate {

void add_sick_command(CLI::App& app);  // sick_emulator.cpp: SICK LMS 2xx on a tilt axis
void add_ptu_command(CLI::App& app);   // ptu_emulator.cpp: FLIR/DP pan-tilt unit and its camera

}  // namespace saccade::emulate
