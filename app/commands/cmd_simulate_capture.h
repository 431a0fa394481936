// `robocal simulate capture` (app/cmd_simulate_capture.cc), registered under
// `robocal simulate`.
#pragma once

#include <CLI/CLI.hpp>

namespace robocal::cli {

void AddSimulateCaptureCommand(CLI::App* simulate);

}  // namespace robocal::cli
