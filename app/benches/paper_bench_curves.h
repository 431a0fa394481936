// The paper-style curves of the paper benches (Figs. 9-12; `robocal bench
// paper-camera`, `paper-3d`; docs/evaluation.md "Benchmark"): for every
// experiment in `results`, DIR/experiment<N>.png beside experiments.csv with
// three panels against the experiment's variable (noise, error factor or
// number of poses): mean |error| and mean reported sigma of the estimated
// joint lengths [mm] and angles [deg], and mean E_RMS of the nominal and the
// calibrated model (in BenchUnits::observation).
#pragma once

#include <string>
#include <vector>

#include "paper_bench_table.h"

namespace robocal::cli {

// Renders offscreen (an own Xvfb when no X display is reachable); a figure
// that cannot be drawn is reported on stderr, prefixed with `command`, and
// skipped: the CSV is the bench's result, the curves its picture.
void WriteBenchCurves(const std::string& command, const std::vector<BenchLevelResult>& results,
                      const BenchUnits& units, const std::string& out_dir);

}  // namespace robocal::cli
