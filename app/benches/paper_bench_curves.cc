#include "paper_bench_curves.h"

#include <cmath>
#include <cstdio>
#include <map>

#include "curve_charts.h"
#include "offscreen_display.h"
#include "figure_window.h"

namespace robocal::cli {
namespace {

constexpr double kDeg = M_PI / 180.0;

enum class Variable { kNoise, kErrorFactor, kPoses };

// Experiments 1, 3 vary the noise, 2, 4 the error factor, 5 the poses.
Variable VariableOf(int experiment) {
  if (experiment == 1 || experiment == 3) return Variable::kNoise;
  if (experiment == 2 || experiment == 4) return Variable::kErrorFactor;
  return Variable::kPoses;
}

double XOf(Variable variable, const BenchLevel& level) {
  switch (variable) {
    case Variable::kNoise: return level.noise;
    case Variable::kErrorFactor: return level.error_factor;
    case Variable::kPoses: return level.poses;
  }
  return 0.0;
}

std::string XTitle(Variable variable, const BenchUnits& units) {
  switch (variable) {
    case Variable::kNoise: return "noise [" + units.observation + "]";
    case Variable::kErrorFactor: return "error factor";
    case Variable::kPoses: return "number of poses";
  }
  return "";
}

std::vector<report::CurvePanel> ExperimentPanels(const std::vector<const BenchLevelResult*>& levels,
                                                 const BenchUnits& units) {
  const Variable variable = VariableOf(levels.front()->level.experiment);
  report::CurveSeries length_error{"mean |error|", {}, {}, {214, 39, 40}};
  report::CurveSeries length_sigma{"mean sigma", {}, {}, {31, 119, 180}};
  report::CurveSeries angle_error{"mean |error|", {}, {}, {214, 39, 40}};
  report::CurveSeries angle_sigma{"mean sigma", {}, {}, {31, 119, 180}};
  report::CurveSeries nominal{"nominal", {}, {}, {127, 127, 127}};
  report::CurveSeries calibrated{"calibrated", {}, {}, {44, 160, 44}};
  for (const BenchLevelResult* r : levels) {
    if (r->runs == 0) continue;
    const double x = XOf(variable, r->level);
    for (report::CurveSeries* series :
         {&length_error, &length_sigma, &angle_error, &angle_sigma, &nominal, &calibrated}) {
      series->xs.push_back(x);
    }
    length_error.ys.push_back(r->joint_length_error * 1e3);
    length_sigma.ys.push_back(r->joint_length_sigma * 1e3);
    angle_error.ys.push_back(r->joint_angle_error / kDeg);
    angle_sigma.ys.push_back(r->joint_angle_sigma / kDeg);
    nominal.ys.push_back(r->nominal_E_RMS);
    calibrated.ys.push_back(r->calibrated_E_RMS);
  }
  const std::string x_title = XTitle(variable, units);
  return {{"joint lengths (estimated)", x_title, "mean over parameters [mm]",
           {length_error, length_sigma}},
          {"joint angles (estimated)", x_title, "mean over parameters [deg]",
           {angle_error, angle_sigma}},
          {"evaluation", x_title, "mean E_RMS [" + units.observation + "]", {nominal, calibrated}}};
}

}  // namespace

void WriteBenchCurves(const std::string& command, const std::vector<BenchLevelResult>& results,
                      const BenchUnits& units, const std::string& out_dir) {
  if (results.empty()) return;
  report::OffscreenDisplay display;
  const Status acquired = display.Acquire();
  if (!acquired.ok()) {
    std::fprintf(stderr, "%s: no curves drawn: %s\n", command.c_str(), acquired.message().c_str());
    return;
  }
  const report::FigureWindowScope shared_window;  // one window for all curves
  std::map<int, std::vector<const BenchLevelResult*>> by_experiment;
  for (const BenchLevelResult& result : results) {
    by_experiment[result.level.experiment].push_back(&result);
  }
  for (const auto& [experiment, levels] : by_experiment) {
    const BenchLevelResult& first = *levels.front();
    const std::string title = "experiment " + std::to_string(experiment) +
                              " (parameters not estimated fixed at " +
                              FixedAtName(first.level.fixed_at) + "), " +
                              std::to_string(first.runs + first.failed) + " repeats per point";
    const std::string path = out_dir + "/experiment" + std::to_string(experiment) + ".png";
    const Status drawn = report::RenderCurvePanels(title, ExperimentPanels(levels, units), path);
    if (drawn.ok()) {
      std::printf("wrote %s\n", path.c_str());
    } else {
      std::fprintf(stderr, "%s: %s\n", command.c_str(), drawn.message().c_str());
    }
  }
}

}  // namespace robocal::cli
