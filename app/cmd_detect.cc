// robocal detect (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddDetectCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("detect", "detect (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "detect: not implemented yet");
  });
}

}  // namespace robocal::cli
