// robocal discover (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddDiscoverCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("discover", "discover (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "discover: not implemented yet");
  });
}

}  // namespace robocal::cli
