// robocal: calibrates vision-guided robots end to end (docs/cli.md).
//
// Every failure ends here as exactly one line "robocal: <message>" on stderr
// and a non-zero exit code (cli_common.h: 1 computation failed, 2 bad input,
// 3 not implemented); nothing aborts and no stack trace is printed.
#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <memory>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.h"
#include "library_output.h"
#include "robocal/sensor_kind_registry.h"

namespace {

using namespace robocal::cli;

int Fail(const std::string& message, int exit_code) {
  std::cout.flush();
  std::cerr << "robocal: " << robocal::SingleLine(message) << std::endl;
  return exit_code;
}

// Last resort for an exception that escapes on another thread or through a
// noexcept function: still one line and an exit code, not an abort.
[[noreturn]] void TerminateWithOneLine() {
  std::string what = "unknown exception";
  if (const std::exception_ptr current = std::current_exception()) {
    try {
      std::rethrow_exception(current);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
    }
  }
  std::cerr << "robocal: internal error: " << robocal::SingleLine(what) << std::endl;
  std::_Exit(kExitFailure);
}

// The subcommand being parsed when CLI11 reported an error, for the hint.
std::string HelpHint(const CLI::App& app) {
  for (const CLI::App* command : app.get_subcommands()) {
    return "robocal " + command->get_name() + " --help";
  }
  return "robocal --help";
}

// Lists subcommands with a one-line purpose: the first sentence of each
// description, cut to fit a terminal line (the full text is in `<cmd> --help`).
class OneLineListingFormatter : public CLI::Formatter {
 public:
  std::string make_subcommand(const CLI::App* sub) const override {
    constexpr size_t kNameWidth = 13;
    constexpr size_t kPurposeWidth = 78 - kNameWidth;
    std::string purpose = sub->get_description();
    for (const char* end : {". ", "; ", " (", "\n"}) {
      const size_t at = purpose.find(end);
      if (at != std::string::npos) purpose.resize(at);
    }
    const size_t colon = purpose.find(": ");
    if (colon != std::string::npos && colon >= 24) purpose.resize(colon);
    if (purpose.size() > kPurposeWidth) {
      const size_t space = purpose.rfind(' ', kPurposeWidth - 3);
      purpose = purpose.substr(0, space == std::string::npos ? kPurposeWidth - 3 : space) + "...";
    }
    if (!purpose.empty()) purpose[0] = static_cast<char>(std::toupper(purpose[0]));
    std::string name = "  " + sub->get_name();
    name.resize(std::max(name.size() + 1, kNameWidth), ' ');
    return name + purpose + "\n";
  }
};

// One example per subcommand, in workflow order (`robocal <cmd> --help` has the
// details), then those of the sensor kinds with files of their own.
constexpr const char* kExamples =
    "Examples (each subcommand also answers --help):\n"
    "  simulate   robocal simulate --out sim\n"
    "  validate   robocal validate sim/dataset.json\n"
    "  detect     robocal detect cell/dataset.json --out cell/detected\n"
    "  calibrate  robocal calibrate sim/dataset.json -o out/result.json\n"
    "  evaluate   robocal evaluate sim/dataset.json --result out/result.json --truth sim/truth.json\n"
    "  report     robocal report out/result.json -o out/report\n"
    "  export     robocal export urdf out/result.json -o out/robot.urdf\n"
    "             robocal export hand-eye cell/result.json -o - --ros2 --parent-frame tool0\n"
    "  import     robocal import industrial-calibration ic/cal_data.yaml -o cell/dataset.json\n"
    "  discover   robocal discover sim/dataset.json -o sim/discovery\n"
    "  bench      robocal bench paper-camera\n"
    "  plugins    robocal plugins\n";

constexpr const char* kConventions =
    "Standard output: where an output is one file (export -o, calibrate -o result.json, evaluate\n"
    "-o evaluation.json, evaluate plan|retarget|score -o), \"-o -\" writes it to stdout; the\n"
    "command's messages then go to stderr, and stdout may not be an input (docs/cli.md).\n"
    "\n"
    "Exit codes: 0 ok, 1 computation failed, 2 bad input (file, field, option), 3 not implemented.\n"
    "Every failure prints one line \"robocal: <message>\" naming the file, the field and what was\n"
    "expected; what libraries print (Ceres, libpng, OpenCV) is shown only with --verbose, an\n"
    "option accepted anywhere on the command line. Formats: docs/dataset-format.md; commands:\n"
    "docs/cli.md.";

std::string HelpFooter() {
  std::string footer = kExamples;
  for (const robocal::SensorKindEntry& kind : robocal::SensorKinds()) {
    std::string label = "  " + kind.name;
    for (const std::string& example : kind.help_examples) {
      label.resize(std::max<size_t>(label.size() + 1, 13), ' ');
      footer += label + example + "\n";
      label = "  ";
    }
  }
  return footer + "\n" + kConventions;
}

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(TerminateWithOneLine);
  // Library output (glog, libpng, OpenCV, PCL, VTK) off the terminal unless
  // --verbose: every failure is one line (library_output.h).
  if (!TakeVerboseFlag(&argc, argv)) CaptureLibraryOutput();
  try {
    CLI::App app{
        "robocal: calibrates a vision-guided robot (kinematics, hand-eye pose, object poses, "
        "camera) in one adjustment, with standard deviations and significance tests.\n"
        "Start with `robocal simulate --out sim`, then `robocal calibrate sim/dataset.json "
        "-o out/result.json`.",
        "robocal"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "robocal 0.1.0");
    app.set_help_all_flag("--help-all", "Print the help of every subcommand and exit");
    app.formatter(std::make_shared<OneLineListingFormatter>());  // before the subcommands copy it
    AddSimulateCommand(app);
    AddDetectCommand(app);
    AddCalibrateCommand(app);
    AddEvaluateCommand(app);
    AddReportCommand(app);
    AddExportCommand(app);
    AddImportCommand(app);
    AddDiscoverCommand(app);
    AddBenchCommand(app);
    AddPluginsCommand(app);
    AddValidateCommand(app);
    app.footer(HelpFooter());  // after the subcommands, which would inherit it
    if (argc > 1 && argv[1][0] == '-') {
      const std::string option = argv[1];
      if (option != "-h" && option != "--help" && option != "--help-all" &&
          option != "--version") {
        return Fail("unknown option \"" + option + "\" before the subcommand (see robocal --help)",
                    kExitBadInput);
      }
    } else if (argc > 1) {
      bool known = false;
      std::string names;
      for (const CLI::App* command : app.get_subcommands({})) {
        known = known || command->check_name(argv[1]);
        names += (names.empty() ? "" : ", ") + command->get_name();
      }
      if (!known) {
        return Fail("unknown subcommand \"" + std::string(argv[1]) + "\" (expected one of " +
                      names + "; see robocal --help)",
                    kExitBadInput);
      }
    }
    try {
      app.parse(argc, argv);
    } catch (const CLI::Success& e) {  // --help, --help-all, --version
      return app.exit(e);
    } catch (const CLI::RuntimeError& e) {  // a callback asked for a specific exit code
      return Fail(e.what(), e.get_exit_code() == 0 ? kExitFailure : e.get_exit_code());
    } catch (const CLI::ParseError& e) {
      return Fail(std::string(e.what()) + " (see " + HelpHint(app) + ")", kExitBadInput);
    }
  } catch (const CommandError& e) {
    return Fail(e.what(), e.exit_code());
  } catch (const std::bad_alloc&) {
    return Fail("out of memory", kExitFailure);
  } catch (const std::exception& e) {
    return Fail(std::string("internal error: ") + e.what(), kExitFailure);
  } catch (...) {
    return Fail("internal error: unknown exception", kExitFailure);
  }
  return kExitOk;
}
