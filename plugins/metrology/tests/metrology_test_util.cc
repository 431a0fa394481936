#include "metrology_test_util.h"

#include <gtest/gtest.h>

namespace robocal::metrology::testing {

MetrologyScenario ShippedScenario(const std::string& name) {
  StatusOr<MetrologyScenario> scenario = FindMetrologyScenario(name);
  EXPECT_TRUE(scenario.ok()) << scenario.status().message();
  return scenario.ok() ? *scenario : MetrologyScenario{};
}

std::string ParameterGroup(const std::string& name) {
  const size_t dot = name.rfind('.');
  const std::string component = name.substr(dot + 1);
  if (name.rfind("joint", 0) == 0 && name.find('.') == dot) return "joint." + component;
  const bool translation = component == "tx" || component == "ty" || component == "tz";
  if (name.rfind("world_base", 0) == 0) return std::string("world_base.") + (translation ? "t" : "r");
  if (name.rfind("hand_eye", 0) == 0) return std::string("hand_eye.") + (translation ? "t" : "r");
  if (name.rfind("camera.", 0) == 0) return "reflector";
  return name.substr(0, name.find('.'));
}

MetrologyCalibration CalibrateSimulation(const MetrologySimulation& simulation) {
  StatusOr<MetrologyProblemInput> input = MetrologyProblemOf(simulation.dataset, {}, {});
  EXPECT_TRUE(input.ok()) << input.status().message();
  if (!input.ok()) return MetrologyCalibration{};
  StatusOr<MetrologyCalibration> calibration = CalibrateMetrology(*input, AdjustmentOptions{});
  EXPECT_TRUE(calibration.ok()) << calibration.status().message();
  return calibration.ok() ? *calibration : MetrologyCalibration{};
}

}  // namespace robocal::metrology::testing
