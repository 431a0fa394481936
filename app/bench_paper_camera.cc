// robocal bench paper-camera (docs/simulation.md "Benchmark"): placeholder
// while the experiments are written.
#include "bench_commands.h"
#include "cli_common.h"

namespace robocal::cli {

void AddBenchPaperCameraCommand(CLI::App& bench) {
  CLI::App* command = bench.add_subcommand("paper-camera", "the paper's camera experiments 1-5");
  command->allow_extras();
  command->callback([] {
    throw CommandError(kExitNotImplemented, "bench paper-camera: not implemented yet");
  });
}

}  // namespace robocal::cli
