// The simulator: pose constraints, the truth it reports, the files it writes.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "robocal/kinematics.h"
#include "robocal/model_inverse_kinematics.h"
#include "robocal/nominal_model.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/robot_model.h"
#include "robocal/scenario_io.h"
#include "robocal/simulator.h"
#include "robocal/truth_io.h"
#include "test_paths.h"

namespace robocal {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string TempDir(const std::string& name) {
  const std::string dir = std::string(robocal::test_paths::BinaryDir()) + "/test_tmp/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

Simulation SimulateDefault(std::uint64_t seed, FixedAt fixed_at, double noise_px = 1.0) {
  const Scenario scenario = LoadDefaultScenario().value();
  SimulationOptions options;
  options.seed = seed;
  options.fixed_at = fixed_at;
  options.noise_px = noise_px;
  StatusOr<Simulation> simulation = Simulate(scenario, options);
  EXPECT_TRUE(simulation.ok()) << simulation.message();
  return std::move(simulation).value();
}

TEST(Simulator, DefaultScenarioIsThePapersCameraCell) {
  const Scenario scenario = LoadDefaultScenario().value();
  EXPECT_EQ(scenario.name, "paper_camera");
  EXPECT_EQ(scenario.robot.NumJoints(), 6);
  EXPECT_NEAR(scenario.robot.joints[1].a, -0.425, 1e-12);
  EXPECT_DOUBLE_EQ(scenario.camera_truth.at("c"), 0.00843);
  EXPECT_DOUBLE_EQ(scenario.camera_start.at("cy"), 512.0);
  EXPECT_NEAR(scenario.hand_eye(kPoseGamma), 40.0 * kDeg, 1e-15);
  ASSERT_EQ(scenario.stations.size(), 1u);
  EXPECT_NEAR(scenario.stations[0].world_base(kPoseTz), 0.4, 1e-15);
  EXPECT_EQ(scenario.poses.per_station, 15);
  EXPECT_NEAR(scenario.joint_errors.d, 0.2e-3, 1e-18);
  EXPECT_GT(scenario.control_points.size(), 300u);
}

TEST(Simulator, PosesSatisfyTiltVisibilityAndKinematics) {
  const Scenario scenario = LoadDefaultScenario().value();
  const Simulation simulation = SimulateDefault(7, FixedAt::kTruth, 0.0);
  ASSERT_EQ(simulation.captures.size(), 15u);
  const std::unique_ptr<ProjectiveSensor> sensor = CreateScenarioSensor(scenario).value();
  const size_t num_points = scenario.control_points.size();
  const Station& station = simulation.dataset.stations.at(0);
  for (size_t k = 0; k < simulation.captures.size(); ++k) {
    const SimulatedCapture& capture = simulation.captures[k];
    EXPECT_LE(capture.tilt, 50.0 * kDeg + 1e-12) << k;
    EXPECT_GE(station.captures[k].points.size(), std::ceil(0.6 * num_points)) << k;
    // The stored joints reproduce the camera pose through the TRUE model.
    const Rigid3d T_s_w = SensorFromWorld(simulation.truth.T_s_t(), simulation.truth.T_b_t(capture.joints),
                                            simulation.truth.T_b_w(0));
    EXPECT_LT((T_s_w.translation - capture.T_s_w.translation).norm(), 1e-12);
    // Noise-free points are the true projections, all inside the image.
    for (const ImagePoint& point : station.captures[k].points) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(sensor->Project(simulation.truth.intrinsics.data(),
                                  capture.T_s_w * scenario.control_points[point.id].p_w, &pixel,
                                  nullptr, nullptr));
      EXPECT_LT((pixel - point.p_i).norm(), 1e-9);
      EXPECT_GE(point.p_i.x(), -0.5);
      EXPECT_LE(point.p_i.y(), 1024 - 0.5);
    }
  }
}

TEST(Simulator, JointErrorsAreWithinTheTable1AmplitudesTimesFactor) {
  const Scenario scenario = LoadDefaultScenario().value();
  SimulationOptions options;
  options.seed = 3;
  options.error_factor = 2.5;
  options.fixed_at = FixedAt::kNominal;
  options.poses = 2;
  const Simulation simulation = Simulate(scenario, options).value();
  ASSERT_EQ(simulation.truth.offsets.size(), 30u);
  int nonzero = 0;
  for (size_t k = 0; k < 30; ++k) {
    const double amplitude = 2.5 * scenario.joint_errors.Of(static_cast<int>(k % 5));
    EXPECT_LE(std::abs(simulation.truth.offsets[k]), amplitude) << k;
    nonzero += std::abs(simulation.truth.offsets[k]) > 0.01 * amplitude;
  }
  EXPECT_GE(nonzero, 25);  // every joint, d and beta alike
  EXPECT_TRUE(simulation.folded_parameters.empty());
}

TEST(Simulator, FixedAtTruthFoldsTheFixedOffsetsIntoTheDatasetRobot) {
  const Simulation at_truth = SimulateDefault(11, FixedAt::kTruth);
  const Simulation at_nominal = SimulateDefault(11, FixedAt::kNominal);
  EXPECT_EQ(at_truth.fixed_parameters, at_nominal.fixed_parameters);
  // UR5e: theta1, d1, d2, d3 (parallel axes), beta1, beta4, beta5 and joint 6.
  EXPECT_EQ(at_truth.fixed_parameters.size(), 12u);
  EXPECT_EQ(at_truth.folded_parameters, at_truth.fixed_parameters);
  SystemState truth_state = at_truth.truth;
  for (const std::string& name : at_truth.fixed_parameters) {
    EXPECT_EQ(*FindNamedValue(name, &truth_state), 0.0) << name;
  }
  // Same seed, same true robot: the two expressions move identically.
  ASSERT_EQ(at_truth.captures.size(), at_nominal.captures.size());
  for (size_t k = 0; k < at_truth.captures.size(); ++k) {
    // Equal up to the inverse-kinematics tolerance (1e-12).
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(at_truth.captures[k].joints[j], at_nominal.captures[k].joints[j], 1e-10);
    }
    const Rigid3d a = at_truth.truth.T_b_t(at_truth.captures[k].joints);
    const Rigid3d b = at_nominal.truth.T_b_t(at_truth.captures[k].joints);
    EXPECT_LT((a.translation - b.translation).norm(), 1e-14);
    EXPECT_LT((a.rotation - b.rotation).norm(), 1e-14);
  }
  EXPECT_NE(at_truth.dataset.robot.joints[0].theta, at_nominal.dataset.robot.joints[0].theta);
  EXPECT_EQ(at_nominal.dataset.robot.joints[0].theta, 0.0);
}

TEST(Simulator, TruthAndDatasetFilesRoundTrip) {
  const Scenario scenario = LoadDefaultScenario().value();
  const Simulation simulation = SimulateDefault(5, FixedAt::kNominal);
  const std::string dir = TempDir("simulator_round_trip");
  ASSERT_TRUE(SaveDataset(simulation.dataset, dir + "/dataset.json").ok());
  ASSERT_TRUE(SaveTruth(simulation, scenario, dir + "/truth.json").ok());

  const Dataset dataset = LoadDataset(dir + "/dataset.json").value();
  const std::unique_ptr<ProjectiveSensor> sensor = DatasetCamera(dataset).value();
  const TruthInfo truth = LoadTruth(dir + "/truth.json").value();
  EXPECT_EQ(truth.fixed_at, "nominal");
  EXPECT_EQ(truth.seed, 5u);
  EXPECT_DOUBLE_EQ(truth.noise_px, 1.0);
  SystemState state = StateLayoutFor(dataset, *sensor);
  ASSERT_TRUE(ApplyNamedValues(truth.parameters, "truth.json", &state).ok());
  const std::vector<NamedValue> expected = FlattenState(simulation.truth);
  const std::vector<NamedValue> loaded = FlattenState(state);
  ASSERT_EQ(loaded.size(), expected.size());
  for (size_t k = 0; k < loaded.size(); ++k) {
    EXPECT_EQ(loaded[k].name, expected[k].name);
    EXPECT_EQ(loaded[k].unit, expected[k].unit);
    EXPECT_NEAR(loaded[k].value, expected[k].value, 1e-15 * (1.0 + std::abs(expected[k].value)))
        << loaded[k].name;
  }
  ASSERT_EQ(dataset.stations.size(), 1u);
  ASSERT_EQ(dataset.stations[0].captures.size(), 15u);
  for (size_t k = 0; k < 15; ++k) {
    const Capture& a = dataset.stations[0].captures[k];
    const Capture& b = simulation.dataset.stations[0].captures[k];
    ASSERT_TRUE(a.joints.has_value());
    for (int j = 0; j < 6; ++j) EXPECT_NEAR((*a.joints)[j], (*b.joints)[j], 1e-14);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (size_t i = 0; i < a.points.size(); ++i) {
      EXPECT_EQ(a.points[i].id, b.points[i].id);
      EXPECT_NEAR((a.points[i].p_i - b.points[i].p_i).norm(), 0.0, 1e-10);
    }
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(dataset.robot.joints[i].a, simulation.dataset.robot.joints[i].a, 1e-15);
    EXPECT_NEAR(dataset.robot.joints[i].alpha, simulation.dataset.robot.joints[i].alpha, 1e-15);
  }
}

TEST(Simulator, HexagonalGridHasSixEquidistantNeighbours) {
  const std::vector<ControlPoint> grid = HexagonalGrid(0.64, 0.5, 0.025, 0.006);
  const Eigen::Vector3d centre = PlateCentre(grid);
  EXPECT_LT(centre.head<2>().norm(), 0.013);
  int interior_checked = 0;
  for (const ControlPoint& point : grid) {
    if (std::abs(point.p_w.x()) > 0.25 || std::abs(point.p_w.y()) > 0.2) continue;
    int neighbours = 0;
    for (const ControlPoint& other : grid) {
      const double distance = (other.p_w - point.p_w).norm();
      if (std::abs(distance - 0.025) < 1e-12) ++neighbours;
    }
    EXPECT_EQ(neighbours, 6);
    ++interior_checked;
  }
  EXPECT_GT(interior_checked, 100);
  for (const ControlPoint& point : grid) {
    EXPECT_LE(std::abs(point.p_w.x()), 0.32 - 0.006 + 1e-12);
    EXPECT_LE(std::abs(point.p_w.y()), 0.25 - 0.006 + 1e-12);
  }
}

TEST(Simulator, SnappedSkeletonKeepsTheKinematics) {
  const Simulation simulation = SimulateDefault(13, FixedAt::kTruth);
  std::vector<double> offsets = simulation.truth.offsets;
  const RobotModel skeleton = SnapToSkeleton(simulation.truth.robot, &offsets);
  EXPECT_TRUE(IsUrLike(skeleton));
  EXPECT_FALSE(IsUrLike(simulation.truth.robot));
  for (const SimulatedCapture& capture : simulation.captures) {
    const Rigid3d a = simulation.truth.T_b_t(capture.joints);
    const Rigid3d b = ForwardKinematics(skeleton, capture.joints, offsets);
    EXPECT_LT((a.translation - b.translation).norm(), 1e-15);
    EXPECT_LT((a.rotation - b.rotation).norm(), 1e-15);
  }
}

TEST(Simulator, FallbackGridWhenNoTargetPluginIsNamed) {
  const std::string dir = TempDir("simulator_fallback_grid");
  std::string text;
  {
    std::FILE* in = std::fopen(LoadDefaultScenario().value().path.c_str(), "r");
    ASSERT_NE(in, nullptr);
    char buffer[4096];
    size_t n;
    while ((n = std::fread(buffer, 1, sizeof(buffer), in)) > 0) text.append(buffer, n);
    std::fclose(in);
  }
  const std::string plugin_line = "\"plugin\": \"halcon_circles\",";
  const size_t at = text.find(plugin_line);
  ASSERT_NE(at, std::string::npos);
  text.erase(at, plugin_line.size());  // no plugin: the definition alone is not used
  const std::string path = dir + "/grid.json";
  std::FILE* out = std::fopen(path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  std::fputs(text.c_str(), out);
  std::fclose(out);
  const Scenario scenario = LoadScenario(path).value();
  EXPECT_FALSE(scenario.target_from_plugin);
  EXPECT_EQ(scenario.control_points.size(), HexagonalGrid(0.64, 0.5, 0.025, 0.006).size());
  SimulationOptions options;
  options.poses = 2;
  const Simulation simulation = Simulate(scenario, options).value();
  EXPECT_EQ(simulation.dataset.target.control_points.size(), scenario.control_points.size());
  EXPECT_TRUE(simulation.dataset.target.plugin.empty());
}

TEST(Simulator, BadScenarioFieldsAreNamed) {
  const std::string dir = TempDir("simulator_bad_scenario");
  const std::string path = dir + "/bad.json";
  std::FILE* file = std::fopen(path.c_str(), "w");
  ASSERT_NE(file, nullptr);
  std::fputs("{\"name\": \"bad\", \"robot\": \"ur5e\", \"sensor\": {\"plugin\": \"camera\", "
             "\"image_width\": 10, \"image_height\": 10, \"truth\": {}, \"start\": {}}, "
             "\"hand_eye\": {\"translation_mm\": [1, 2], \"rotation_deg\": [0, 0, 0]}}",
             file);
  std::fclose(file);
  const StatusOr<Scenario> scenario = LoadScenario(path);
  ASSERT_FALSE(scenario.ok());
  EXPECT_NE(scenario.message().find("hand_eye.translation_mm"), std::string::npos)
      << scenario.message();
  EXPECT_NE(scenario.message().find("bad.json"), std::string::npos) << scenario.message();
}

// The replica of the paper's real 3D cell gives its offsets (Table 3): the
// truth is exactly those times the error factor, and the fixed ones folded.
TEST(Simulator, GivenJointOffsetsAreTheTruthTimesTheErrorFactor) {
  const Scenario scenario = LoadScenario("paper_3d_real").value();
  ASSERT_EQ(scenario.joint_offsets.size(), 30u);
  EXPECT_NEAR(scenario.joint_offsets[kParametersPerJoint * 3 + kJointD], -1.025e-3, 1e-15);
  EXPECT_NEAR(scenario.joint_offsets[kParametersPerJoint * 2 + kJointAlpha], -0.492 * kDeg, 1e-15);
  EXPECT_EQ(scenario.joint_offsets[kParametersPerJoint * 0 + kJointTheta], 0.0);
  EXPECT_EQ(scenario.stations.size(), 2u);
  SimulationOptions options;
  options.seed = 4;
  options.poses = 2;
  options.pixel_stride = 16;
  options.error_factor = 2.0;
  options.fixed_at = FixedAt::kNominal;
  const Simulation simulation = Simulate(scenario, options).value();
  ASSERT_EQ(simulation.truth.offsets.size(), 30u);
  for (size_t k = 0; k < 30; ++k) {
    EXPECT_DOUBLE_EQ(simulation.truth.offsets[k], 2.0 * scenario.joint_offsets[k]) << k;
  }
  EXPECT_EQ(simulation.captures.size(), 4u);  // 2 placements x 2 scans
}

// One scenario file per case, derived from paper_3d_real.json.
StatusOr<Scenario> LoadEditedReplica(const std::string& name,
                                     const std::function<void(nlohmann::json*)>& edit) {
  const Scenario replica = LoadScenario("paper_3d_real").value();
  nlohmann::json root = nlohmann::json::parse(ReadTextFile(replica.path).value());
  edit(&root);
  const std::string dir = TempDir("simulator_joint_offsets");
  // Targets are resolved against the scenario's folder or share/.
  const std::string path = dir + "/" + name + ".json";
  EXPECT_TRUE(WriteFileAtomically(path, root.dump(2)).ok());
  return LoadScenario(path);
}

TEST(Simulator, BadJointOffsetsAreNamed) {
  struct Case {
    std::string name;
    std::function<void(nlohmann::json*)> edit;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"unknown_joint", [](nlohmann::json* root) { (*root)["joint_offsets"]["joint7"] = nlohmann::json::object(); },
       "joint_offsets.joint7"},
      {"unknown_key", [](nlohmann::json* root) { (*root)["joint_offsets"]["joint2"]["d_m"] = 0.1; },
       "joint_offsets.joint2.d_m"},
      {"metres_for_mm", [](nlohmann::json* root) { (*root)["joint_offsets"]["joint4"]["d_mm"] = 1025.0; },
       "at most 50 mm"},
      {"not_a_number", [](nlohmann::json* root) { (*root)["joint_offsets"]["joint5"]["theta_deg"] = "0.1"; },
       "joint_offsets.joint5.theta_deg"},
      {"both", [](nlohmann::json* root) {
         (*root)["joint_errors"] = {{"theta_deg", 0.05}, {"d_mm", 0.2}, {"a_mm", 0.2},
                                    {"alpha_deg", 0.05}, {"beta_deg", 0.05}};
       },
       "not both"},
  };
  for (const Case& c : cases) {
    const StatusOr<Scenario> scenario = LoadEditedReplica(c.name, c.edit);
    ASSERT_FALSE(scenario.ok()) << c.name;
    EXPECT_NE(scenario.message().find(c.expected), std::string::npos) << scenario.message();
    EXPECT_NE(scenario.message().find(c.name + ".json"), std::string::npos) << scenario.message();
  }
}

}  // namespace
}  // namespace robocal
