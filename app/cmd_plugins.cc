// robocal plugins (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddPluginsCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("plugins", "plugins (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "plugins: not implemented yet");
  });
}

}  // namespace robocal::cli
