// robocal calibrate (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddCalibrateCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("calibrate", "calibrate (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "calibrate: not implemented yet");
  });
}

}  // namespace robocal::cli
