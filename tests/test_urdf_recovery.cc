// Zero-noise recoveries with robots from URDF (docs/kinematics.md "Robots
// from URDF", "Parameter selection"): a 7-axis arm through the simulator and
// the camera pipeline, and the SCARA, whose parameter selection comes from
// the identifiability check, in a cell built here (the simulator's viewpoints
// are 6-DOF poses a 4-axis arm cannot reach).
#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "robocal/calibration.h"
#include "robocal/camera_calibration.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_selection.h"
#include "robocal/plugin_context.h"
#include "robocal/robot_io.h"
#include "robocal/simulator.h"
#include "support/parameter_errors.h"
#include "support/synthetic_scene.h"

namespace robocal {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The paper's camera cell (default scenario) with the arm replaced by a URDF
// robot; noise-free, the fixed offsets at truth: every estimated parameter
// comes back to 1e-9. (The simulator's numeric IK of a 7-axis arm takes most
// of the time; the Panda gave 4.3e-12 the same way.)
TEST(UrdfRecovery, SevenAxisArmFromUrdfRecoversTheTruthWithoutNoise) {
  for (const char* name : {"kuka_iiwa14"}) {
    Scenario scenario = LoadDefaultScenario().value();
    scenario.robot = LoadRobotModelByName(name).value();
    scenario.robot_file.clear();
    scenario.joint_offsets.clear();  // drawn within the Table 1 amplitudes
    SimulationOptions options;
    options.seed = 3;
    options.noise_px = 0.0;
    options.poses = 12;
    const StatusOr<Simulation> simulation = Simulate(scenario, options);
    ASSERT_TRUE(simulation.ok()) << name << ": " << simulation.message();
    Dataset dataset = simulation->dataset;
    StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&dataset, CameraCalibrationJob());
    ASSERT_TRUE(run.ok()) << name << ": " << run.message();
    SystemState truth = simulation->truth;
    double worst = 0.0;
    std::string worst_name;
    int offsets = 0;
    for (const ParameterEstimate& estimate : run->result.parameters) {
      if (!estimate.estimated) continue;
      if (estimate.name.rfind("joint", 0) == 0) ++offsets;
      const double error = std::abs(estimate.value - *FindNamedValue(estimate.name, &truth));
      if (error > worst) worst = error, worst_name = estimate.name;
    }
    std::printf("%s (seed %llu): %d offsets estimated, rms %.2e px, largest |estimate - truth| %.2e (%s)\n",
                name, static_cast<unsigned long long>(options.seed), offsets, run->result.rms_px, worst,
                worst_name.c_str());
    EXPECT_EQ(offsets, 22) << name;
    EXPECT_LT(worst, 1e-9) << name << " " << worst_name;
  }
}

// A SCARA cell: the camera on the quill looking down (tilted 20 deg against
// the flange), two tilted plate placements below, random readings within the
// limits that see >= 60 % of a 9 x 7 grid.
struct ScaraCell {
  SystemState truth;
  testing::TestDivisionCamera camera;
  std::vector<ControlPoint> control_points;
  std::vector<CaptureObservations> captures;
};

ScaraCell MakeScaraCell(std::uint64_t seed) {
  ScaraCell cell;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  SystemState& truth = cell.truth;
  truth.robot = LoadRobotModelByName("scara_rrpr").value();
  const double amplitude[5] = {0.05 * kDeg, 0.2e-3, 0.2e-3, 0.05 * kDeg, 0.05 * kDeg};  // Table 1
  for (int i = 0; i < truth.robot.NumJoints(); ++i) {
    for (int k = 0; k < 5; ++k) truth.offsets.push_back(amplitude[k] * unit(rng));
  }
  // T_t_s: 0.1 m below the flange (its z points down), tilted.
  const Rigid3d T_t_s(RotationX(20 * kDeg).rotation * RotationY(10 * kDeg).rotation,
                      Eigen::Vector3d(0.05, 0.03, 0.1));
  truth.hand_eye = PoseFromRigid(T_t_s.Inverse());
  truth.sensor_plugin = cell.camera.Name();
  truth.distortion = cell.camera.DistortionModel();
  for (const ParameterInfo& info : cell.camera.Parameters()) {
    truth.intrinsic_names.push_back(info.name);
    truth.intrinsic_units.push_back(info.unit);
  }
  truth.intrinsics = {8.43e-3, 2000.0, 5.21e-6, 5.2e-6, 645.0, 502.0};
  int id = 0;
  for (int row = 0; row < 7; ++row) {
    for (int col = 0; col < 9; ++col) {
      cell.control_points.push_back({id++, Eigen::Vector3d(0.03 * col, 0.03 * row, 0.0), 0.0});
    }
  }
  // Plates 0.45 m below the base frame, tilted 25 deg about x or y.
  truth.world_base.push_back(PoseFromRigid(
      Rigid3d(RotationX(25 * kDeg).rotation, Eigen::Vector3d(0.30, 0.05, -0.45))));
  truth.world_base.push_back(PoseFromRigid(
      Rigid3d(RotationY(-25 * kDeg).rotation * RotationZ(40 * kDeg).rotation, Eigen::Vector3d(0.25, 0.25, -0.45))));
  for (int station = 0; station < 2; ++station) {
    const Rigid3d T_b_w = truth.T_b_w(station);
    int accepted = 0;
    for (int attempt = 0; attempt < 200000 && accepted < 15; ++attempt) {
      std::vector<double> q;
      for (const NominalJoint& joint : truth.robot.joints) {
        const auto [lo, hi] = JointLimits(joint);
        q.push_back(std::uniform_real_distribution<double>(lo, hi)(rng));
      }
      const Rigid3d T_b_t = ForwardKinematics<double>(truth.robot, q.data(), truth.offsets.data());
      const Rigid3d T_s_w = SensorFromWorld(truth.T_s_t(), T_b_t, T_b_w);
      CaptureObservations capture;
      capture.station = station;
      capture.label = "stations[" + std::to_string(station) + "].captures[" + std::to_string(accepted) + "]";
      capture.joints = q;
      for (const ControlPoint& point : cell.control_points) {
        Eigen::Vector2d pixel;
        const Eigen::Vector3d p_s = T_s_w * point.p_w;
        if (p_s.z() <= 0.0) continue;
        if (!cell.camera.Project(truth.intrinsics.data(), p_s, &pixel, nullptr, nullptr)) continue;
        if (pixel.x() < 0 || pixel.y() < 0 || pixel.x() > cell.camera.ImageWidth() - 1 ||
            pixel.y() > cell.camera.ImageHeight() - 1) {
          continue;
        }
        capture.points.push_back({point.id, pixel});
      }
      if (capture.points.size() < 0.6 * cell.control_points.size()) continue;
      cell.captures.push_back(std::move(capture));
      ++accepted;
    }
    EXPECT_EQ(accepted, 15) << "station " << station;
  }
  return cell;
}

CalibrationProblemInput ScaraInput(const ScaraCell& cell, bool free_hand_eye_tz) {
  CalibrationProblemInput input;
  input.start = cell.truth;
  const std::vector<bool> estimated = DefaultEstimatedOffsets(cell.truth.robot);
  for (size_t i = 0; i < estimated.size(); ++i) {
    if (!estimated[i]) continue;
    input.estimated.push_back(OffsetName(static_cast<int>(i)));
    input.start.offsets[i] = 0.0;  // start at the nominal model; the others stay at truth
  }
  for (const NamedValue& value : FlattenState(cell.truth)) {
    const bool pose = value.name.rfind("hand_eye.", 0) == 0 || value.name.rfind("world_base[", 0) == 0;
    if (pose && (free_hand_eye_tz || value.name != "hand_eye.tz")) input.estimated.push_back(value.name);
  }
  for (const ParameterInfo& info : cell.camera.Parameters()) {
    if (!info.fixed_by_default) input.estimated.push_back("camera." + info.name);
  }
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto perturb = [&](Pose6d* pose) {
    for (int k = 0; k < 3; ++k) (*pose)(k) += 0.005 * unit(rng);
    for (int k = 3; k < 6; ++k) (*pose)(k) += 0.02 * unit(rng);
  };
  perturb(&input.start.hand_eye);
  input.start.hand_eye(2) = cell.truth.hand_eye(2);  // fixed at truth when not estimated
  for (Pose6d& pose : input.start.world_base) perturb(&pose);
  input.start.intrinsics = {8e-3, 0.0, 5.2e-6, 5.2e-6, 640.0, 512.0};
  input.captures = cell.captures;
  input.control_points = cell.control_points;
  input.sensor = &cell.camera;
  return input;
}

// The SCARA's selection (QR with column pivoting) and its undetermined pose
// combination: with hand_eye.tz free the adjustment's degeneracy report names
// it with world_base tz; with it fixed every estimated parameter is recovered.
TEST(UrdfRecovery, ScaraSelectionIsCheckedByTheDegeneracyReportAndRecovers) {
  const std::uint64_t seed = 11;
  const ScaraCell cell = MakeScaraCell(seed);
  const ParameterSelection selection = SelectEstimatedOffsets(cell.truth.robot);
  std::printf("%s\n", ParameterSelectionReport(cell.truth.robot, selection).c_str());
  ASSERT_EQ(selection.pose_rank, 11);

  const StatusOr<CalibrationResult> degenerate = Calibrate(ScaraInput(cell, true), CalibrationOptions());
  ASSERT_FALSE(degenerate.ok());
  std::printf("hand_eye.tz free: %s\n", degenerate.message().c_str());
  EXPECT_NE(degenerate.message().find("degenerate pose set"), std::string::npos) << degenerate.message();
  EXPECT_NE(degenerate.message().find("hand_eye.tz"), std::string::npos) << degenerate.message();
  EXPECT_NE(degenerate.message().find("world_base[0].tz"), std::string::npos) << degenerate.message();

  const StatusOr<CalibrationResult> result = Calibrate(ScaraInput(cell, false), CalibrationOptions());
  ASSERT_TRUE(result.ok()) << result.message();
  std::string worst;
  const double error = testing::MaxParameterError(*result, cell.truth, &worst);
  std::printf("SCARA (seed %llu): n_x %d, rms %.2e px, lambda_min/lambda_max %.2e, largest |estimate - truth| "
              "%.2e (%s)\n",
              static_cast<unsigned long long>(seed), result->num_unknowns, result->rms_px,
              result->smallest_relative_eigenvalue, error, worst.c_str());
  EXPECT_TRUE(result->undetermined.empty());
  EXPECT_LT(error, 1e-9) << worst;
}

}  // namespace
}  // namespace robocal
