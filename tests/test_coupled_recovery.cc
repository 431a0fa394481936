// Zero-noise recovery with coupled joints (docs/kinematics.md "Coupled
// joints"): the paper's camera cell with the UR5e's controller reporting J3
// relative to J2 (q3 = r3 - r2, the parallelogram convention). The simulator
// writes readings, the dataset is saved and loaded (readings -> angles) and
// calibrated: every estimated parameter comes back to 1e-9.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "dataset_test_util.h"
#include "robocal/calibration.h"
#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/joint_coupling.h"
#include "robocal/plugin_context.h"
#include "robocal/robot_io.h"
#include "robocal/simulator.h"
#include "support/parameter_errors.h"

namespace robocal {
namespace {

// q = C r with C = I but C_32 = -1: q3 = r3 - r2.
JointCoupling ParallelogramCoupling(int n) {
  JointCoupling coupling;
  coupling.matrix.assign(static_cast<size_t>(n * n), 0.0);
  for (int j = 0; j < n; ++j) coupling.matrix[static_cast<size_t>(j * n + j)] = 1.0;
  coupling.matrix[static_cast<size_t>(2 * n + 1)] = -1.0;
  coupling.offset.assign(static_cast<size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) coupling.reading_joints.push_back(k);
  return coupling;
}

// How many of the estimated parameters are joint parameters.
int EstimatedJointParameters(const CalibrationResult& result) {
  int count = 0;
  for (const ParameterEstimate& estimate : result.parameters) {
    count += estimate.estimated && estimate.name.rfind("joint", 0) == 0 ? 1 : 0;
  }
  return count;
}

TEST(CoupledRobotRecovery, ParallelogramCoupledArmRecoversTheTruthWithoutNoise) {
  Scenario scenario = LoadDefaultScenario().value();
  scenario.robot.coupling = ParallelogramCoupling(scenario.robot.NumJoints());
  ASSERT_EQ(JointCouplingProblem(scenario.robot), "");
  scenario.robot_file.clear();
  SimulationOptions options;
  options.seed = 5;
  options.noise_px = 0.0;
  options.poses = 12;
  const StatusOr<Simulation> simulation = Simulate(scenario, options);
  ASSERT_TRUE(simulation.ok()) << simulation.message();

  // Through the file: the captures carry readings r3 = q3 + q2.
  const std::string path = (dataset_test::ScratchFolder() / "dataset.json").string();
  ASSERT_TRUE(SaveDataset(simulation->dataset, path).ok());
  const nlohmann::json document = dataset_test::ReadJsonFile(path);
  const std::vector<double>& q = *simulation->dataset.stations[0].captures[0].joints;
  const nlohmann::json& r = document["stations"][0]["captures"][0]["joints"];
  EXPECT_NEAR(r[2].get<double>(), q[2] + q[1], 1e-15);
  StatusOr<Dataset> dataset = LoadDataset(path);
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  ASSERT_TRUE(dataset->robot.Coupled());

  StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&*dataset, CameraCalibrationJob());
  ASSERT_TRUE(run.ok()) << run.message();
  std::string worst_name;
  const double worst = testing::MaxParameterError(run->result, simulation->truth, &worst_name);
  const int offsets = EstimatedJointParameters(run->result);
  std::printf("UR5e with q3 = r3 - r2 (seed %llu): %d offsets estimated, rms %.2e px, largest |estimate - truth| "
              "%.2e (%s)\n",
              static_cast<unsigned long long>(options.seed), offsets, run->result.rms_px, worst, worst_name.c_str());
  EXPECT_EQ(offsets, 18);
  EXPECT_LT(worst, 1e-9) << worst_name;
}

// Fewer readings than joints (a mimic joint): the UR5e's joint 5 follows
// joint 4, q5 = 0.5 q4 + 0.2 (5 readings). The simulator takes the angles of
// the nearest readings and observes the pose they reach; the selection comes
// from random readings; noise-free, every estimated parameter comes back.
TEST(CoupledRobotRecovery, MimicCoupledArmRecoversTheTruthWithoutNoise) {
  Scenario scenario = LoadDefaultScenario().value();
  const int n = scenario.robot.NumJoints();
  JointCoupling coupling;
  coupling.reading_joints = {0, 1, 2, 3, 5};
  coupling.matrix.assign(static_cast<size_t>(n * 5), 0.0);
  for (int k = 0; k < 5; ++k) coupling.matrix[static_cast<size_t>(coupling.reading_joints[k] * 5 + k)] = 1.0;
  coupling.matrix[static_cast<size_t>(4 * 5 + 3)] = 0.5;
  coupling.offset.assign(static_cast<size_t>(n), 0.0);
  coupling.offset[4] = 0.2;
  scenario.robot.coupling = coupling;
  ASSERT_EQ(JointCouplingProblem(scenario.robot), "");
  scenario.robot_file.clear();
  SimulationOptions options;
  options.seed = 5;
  options.noise_px = 0.0;
  options.poses = 12;
  const StatusOr<Simulation> simulation = Simulate(scenario, options);
  ASSERT_TRUE(simulation.ok()) << simulation.message();
  const std::string path = (dataset_test::ScratchFolder() / "dataset.json").string();
  ASSERT_TRUE(SaveDataset(simulation->dataset, path).ok());
  StatusOr<Dataset> dataset = LoadDataset(path);
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  EXPECT_EQ(dataset->robot.NumReadings(), 5);
  StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&*dataset, CameraCalibrationJob());
  ASSERT_TRUE(run.ok()) << run.message();
  std::string worst_name;
  const double worst = testing::MaxParameterError(run->result, simulation->truth, &worst_name);
  const int offsets = EstimatedJointParameters(run->result);
  std::printf("UR5e with q5 = 0.5 q4 + 0.2 (seed %llu): %d offsets estimated, rms %.2e px, largest |estimate - truth| "
              "%.2e (%s)\n",
              static_cast<unsigned long long>(options.seed), offsets, run->result.rms_px, worst, worst_name.c_str());
  EXPECT_LT(worst, 1e-9) << worst_name;
}

}  // namespace
}  // namespace robocal
