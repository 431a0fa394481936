// robocal report (docs/cli.md).
#include "cli_common.h"

namespace robocal::cli {

void AddReportCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand("report", "report (not implemented yet)");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "report: not implemented yet");
  });
}

}  // namespace robocal::cli
