// robocal bench (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddBenchCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("bench", "bench (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "bench: not implemented yet");
  });
}

}  // namespace robocal::cli
