// robocal: calibrates vision-guided robots end to end (docs/cli.md).
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.h"

int main(int argc, char** argv) {
  using namespace robocal::cli;
  CLI::App app{
      "robocal: calibrates a vision-guided robot (kinematics, hand-eye pose, object poses, "
      "camera) in one adjustment, with standard deviations and significance tests.\n"
      "Start with `robocal simulate --out DIR` then `robocal calibrate DIR/dataset.json`.",
      "robocal"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "robocal 0.1.0");
  AddSimulateCommand(app);
  AddDetectCommand(app);
  AddCalibrateCommand(app);
  AddEvaluateCommand(app);
  AddReportCommand(app);
  AddDiscoverCommand(app);
  AddBenchCommand(app);
  AddPluginsCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "robocal: " << e.what() << " (see robocal --help)\n";
    return kExitBadInput;
  } catch (const CommandError& e) {
    std::cerr << "robocal: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "robocal: internal error: " << e.what() << "\n";
    return kExitFailure;
  }
  return kExitOk;
}
