// robocal discover: not implemented yet. The discovery workflow arrives with
// a later issue; until then the command says so and exits with code 3.
#include "cli_common.h"

namespace robocal::cli {

void AddDiscoverCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "discover",
      "Not implemented yet (exit code 3): will look for effects the calibration model lacks");
  command->footer(
      "Example (future): robocal discover cell/dataset.json cell/result.json\n"
      "When a calibrated system still shows residuals far above its point noise (the paper's real "
      "camera robot: 3.54 px against 0.27 px), some effect is not in the model. `discover` will "
      "take a dataset and its result.json, analyse the residuals (against joint angles, image "
      "position, time) and test candidate model extensions for significance. It arrives with a "
      "later issue; today it only reports that it is not implemented.");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented,
                       "discover: not implemented yet (the discovery workflow arrives with a "
                       "later issue)");
  });
}

}  // namespace robocal::cli
