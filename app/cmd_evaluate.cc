// robocal evaluate (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddEvaluateCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("evaluate", "evaluate (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "evaluate: not implemented yet");
  });
}

}  // namespace robocal::cli
