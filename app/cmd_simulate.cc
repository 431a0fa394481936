// robocal simulate (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddSimulateCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("simulate", "simulate (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "simulate: not implemented yet");
  });
}

}  // namespace robocal::cli
