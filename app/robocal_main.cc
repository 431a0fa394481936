// robocal: calibrates vision-guided robots end to end (docs/cli.md).
//
// Every failure ends here as exactly one line "robocal: <message>" on stderr
// and a non-zero exit code (cli_common.h: 1 computation failed, 2 bad input,
// 3 not implemented); nothing aborts and no stack trace is printed.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "cli_common.h"

namespace {

using namespace robocal::cli;

// One line per failure: embedded newlines would split the message.
std::string OneLine(const std::string& message) {
  std::string line;
  for (const char c : message) {
    if (c == '\n') {
      line += "; ";
    } else if (c != '\r') {
      line += c;
    }
  }
  return line;
}

int Fail(const std::string& message, int exit_code) {
  std::cout.flush();
  std::cerr << "robocal: " << OneLine(message) << std::endl;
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
  std::cerr << "robocal: internal error: " << OneLine(what) << std::endl;
  std::_Exit(kExitFailure);
}

// The subcommand being parsed when CLI11 reported an error, for the hint.
std::string HelpHint(const CLI::App& app) {
  for (const CLI::App* command : app.get_subcommands()) {
    return "robocal " + command->get_name() + " --help";
  }
  return "robocal --help";
}

constexpr const char* kExamples =
    "Subcommands, each with --help:\n"
    "  simulate   robocal simulate --out sim            simulated cell -> sim/dataset.json + truth.json\n"
    "  detect     robocal detect sim/dataset.json       image points from the images of a dataset\n"
    "  calibrate  robocal calibrate sim/dataset.json -o out/result.json\n"
    "  evaluate   robocal evaluate sim/dataset.json out/result.json   E_RMS, E_T, E_R\n"
    "  report     robocal report out/result.json        rendered report of a calibration\n"
    "  discover   (not implemented yet, exit code 3)\n"
    "  bench      robocal bench paper-camera            the paper's experiments as tables/CSV\n"
    "  plugins    robocal plugins                       sensor and target plugins found\n"
    "  validate   robocal validate sim/dataset.json     check a dataset and summarise it\n"
    "\n"
    "Exit codes: 0 ok, 1 computation failed, 2 bad input (file, field, option), 3 not implemented.\n"
    "Every failure prints one line \"robocal: <message>\" naming the file, the field and what was\n"
    "expected. Formats: docs/dataset-format.md, docs/cli.md.";

}  // namespace

int main(int argc, char** argv) {
  std::set_terminate(TerminateWithOneLine);
  try {
    CLI::App app{
        "robocal: calibrates a vision-guided robot (kinematics, hand-eye pose, object poses, "
        "camera) in one adjustment, with standard deviations and significance tests.\n"
        "Start with `robocal simulate --out sim`, then `robocal calibrate sim/dataset.json "
        "-o out/result.json`.",
        "robocal"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "robocal 0.1.0");
    app.footer(kExamples);
    AddSimulateCommand(app);
    AddDetectCommand(app);
    AddCalibrateCommand(app);
    AddEvaluateCommand(app);
    AddReportCommand(app);
    AddDiscoverCommand(app);
    AddBenchCommand(app);
    AddPluginsCommand(app);
    AddValidateCommand(app);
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
