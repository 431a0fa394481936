#include "hand_eye_cell_test_util.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>

#include "robocal/file_io.h"
#include "robocal/image_renderer.h"
#include "robocal/plugin_context.h"
#include "robocal/plugin_registry.h"
#include "test_paths.h"

namespace robocal::hand_eye_test {

namespace fs = std::filesystem;

std::string CellDir() { return std::string(robocal::test_paths::DataDir()) + "/industrial_calibration"; }

void RenderCell(std::uint64_t seed, const std::string& dir, RenderedCell* cell) {
  StatusOr<Scenario> scenario = LoadScenario(CellDir() + "/cell.json");
  ASSERT_TRUE(scenario.ok()) << scenario.message();
  ASSERT_TRUE(scenario->target_from_plugin) << "halcon_circles plugin not found";
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = CreateScenarioSensor(*scenario);
  ASSERT_TRUE(sensor.ok()) << sensor.message();
  cell->target_definition = scenario->target_definition_file;
  StatusOr<std::string> definition = ReadTextFile(scenario->target_definition_file);
  ASSERT_TRUE(definition.ok()) << definition.message();
  StatusOr<std::unique_ptr<PointTarget>> target = GlobalPluginRegistry().CreatePointTarget(
      scenario->target_plugin, *definition, CellDir());
  ASSERT_TRUE(target.ok()) << target.message();
  ASSERT_EQ((*target)->PrintedSide(), 1) << "the grid is printed on +z (industrial_calibration)";

  SimulationOptions options;
  options.seed = seed;
  options.error_factor = 0.0;  // hand-eye only: the flange poses are exact
  options.noise_px = 0.0;      // the points come from the rendered images
  StatusOr<Simulation> simulated = Simulate(*scenario, options);
  ASSERT_TRUE(simulated.ok()) << simulated.message();
  cell->simulation = std::move(simulated).value();
  const Simulation& simulation = cell->simulation;

  RenderOptions render;
  render.supersampling = 2;
  render.noise_sigma_grey = 2.0;
  render.num_threads = 2;
  PixelRayCache cache;
  fs::create_directories(dir + "/images");
  const Rigid3d T_s_t = simulation.truth.T_s_t();
  const Rigid3d T_b_w = simulation.truth.T_b_w(0);
  for (std::size_t k = 0; k < simulation.captures.size(); ++k) {
    const Rigid3d& T_s_w = simulation.captures[k].T_s_w;
    render.noise_seed = seed * 1000 + k;
    StatusOr<GrayImage> image = RenderTargetImage(**target, **sensor, simulation.truth.intrinsics,
                                                  T_s_w, render, &cache);
    ASSERT_TRUE(image.ok()) << image.message();
    const std::string path = dir + "/images/" + std::to_string(k) + ".png";
    ASSERT_TRUE(WritePng(*image, path).ok());
    cell->images.push_back(fs::absolute(path).string());
    // The flange in the base frame: T_b_t = T_b_w T_w_s T_s_t.
    cell->T_b_t.push_back(T_b_w * T_s_w.Inverse() * T_s_t);
  }
}

double TruthPixelPitch(const SystemState& truth) {
  for (std::size_t k = 0; k < truth.intrinsic_names.size(); ++k) {
    if (truth.intrinsic_names[k] == "sy") return truth.intrinsics.at(k);
  }
  ADD_FAILURE() << "the truth has no sy";
  return 0.0;
}

int ExpectWithinThreeSigma(const CalibrationResult& result, const SystemState& truth_state,
                           const std::string& label) {
  std::map<std::string, double> truth;
  for (const NamedValue& value : FlattenState(truth_state)) truth[value.name] = value.value;
  int compared = 0;
  for (const ParameterEstimate& estimate : result.parameters) {
    if (!estimate.estimated) continue;
    if (!truth.count(estimate.name)) {
      ADD_FAILURE() << label << ": " << estimate.name << " is not in the truth";
      continue;
    }
    double error = estimate.value - truth[estimate.name];
    if (estimate.name.find("alpha") != std::string::npos ||
        estimate.name.find("beta") != std::string::npos ||
        estimate.name.find("gamma") != std::string::npos) {
      error = WrapAngle(error);
    }
    std::printf("%s %-22s error %+.3e  sigma %.3e  (%+.2f sigma)\n", label.c_str(),
                estimate.name.c_str(), error, estimate.std, error / estimate.std);
    EXPECT_GT(estimate.std, 0.0) << estimate.name;
    EXPECT_LE(std::abs(error), 3.0 * estimate.std)
        << label << ": " << estimate.name << " is " << error / estimate.std << " sigma from the truth";
    ++compared;
  }
  return compared;
}

}  // namespace robocal::hand_eye_test
