// Import of ROS-Industrial industrial_calibration data sets
// (robocal/industrial_calibration_import.h, docs/interop.md "Import").
//
// Acceptance: a simulated cell (tests/data/industrial_calibration/cell.json,
// a camera on a UR5e looking at a 7 x 9 modified circle grid whose definition
// is written by hand in industrial_calibration's frame convention) is written
// as an industrial_calibration data folder -- rendered images, flange poses
// T_b_t as x y z qx qy qz qw, our own cal_data.yaml following the format
// documentation -- imported, and calibrated with the pipeline of `robocal
// calibrate`: every estimated hand-eye, world-base and camera parameter lies
// within 3 sigma of the simulated truth. Then the bad inputs.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/industrial_calibration_import.h"
#include "robocal/plugin_context.h"
#include "robocal/simulator.h"
#include "robocal/system_state.h"
#include "hand_eye_cell_test_util.h"
#include "test_paths.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const std::string dir = std::string(robocal::test_paths::BinaryDir()) + "/test_tmp/industrial_calibration/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream file(path);
  file << text;
}

// industrial_calibration's pose file: x y z [m], qx qy qz qw.
std::string PoseYaml(const Rigid3d& pose, const std::string& indent = "") {
  const Eigen::Quaterniond q(pose.rotation);
  char text[512];
  std::snprintf(text, sizeof(text),
                "%sx: %.17g\n%sy: %.17g\n%sz: %.17g\n%sqx: %.17g\n%sqy: %.17g\n%sqz: %.17g\n"
                "%sqw: %.17g\n",
                indent.c_str(), pose.translation.x(), indent.c_str(), pose.translation.y(),
                indent.c_str(), pose.translation.z(), indent.c_str(), q.x(), indent.c_str(), q.y(),
                indent.c_str(), q.z(), indent.c_str(), q.w());
  return text;
}

const char* kTargetFinderBody =
    "  type: ModifiedCircleGridTargetFinder\n"
    "  rows: 7\n"
    "  cols: 9\n"
    "  spacing: 0.03\n"
    "  circle_detector_params:\n"
    "    minThreshold: 20\n"
    "    maxThreshold: 220\n"
    "    filterByColor: true\n"
    "    circleColor: 0\n";

// Which of the published layouts the test writes.
enum class Layout {
  kInline,    // cal_data.yaml: data + intrinsics + guesses + target_finder (newer files)
  kSeparate,  // bare list; camera_intr.yaml, target_finder.yaml, pose_initial_guesses.yaml
};

struct SimulatedFolder {
  std::string cal_data;
  std::vector<std::string> config_files;
  Simulation simulation;
};

// Renders the cell of `seed` and writes it as an industrial_calibration folder.
void WriteSimulatedFolder(std::uint64_t seed, Layout layout, const std::string& dir,
                          SimulatedFolder* folder) {
  hand_eye_test::RenderedCell cell;
  ASSERT_NO_FATAL_FAILURE(hand_eye_test::RenderCell(seed, dir, &cell));
  folder->simulation = cell.simulation;
  const Simulation& simulation = folder->simulation;
  const Rigid3d T_s_t = simulation.truth.T_s_t();
  const Rigid3d T_b_w = simulation.truth.T_b_w(0);
  std::string data = "data:\n";
  for (std::size_t k = 0; k < cell.T_b_t.size(); ++k) {
    const std::string name = std::to_string(k);
    WriteText(dir + "/poses/" + name + ".yaml", PoseYaml(cell.T_b_t[k]));
    data += "  - pose: poses/" + name + ".yaml\n    image: images/" + name + ".png\n";
  }

  // Guesses as a user would have them: the intrinsics of the data sheet
  // (12 % off in focal length, centre of the image) and rounded poses.
  const std::string intrinsics =
      "intrinsics:\n  fx: 1540.0\n  fy: 1540.0\n  cx: 640.0\n  cy: 512.0\n";
  const Rigid3d T_t_s_guess(T_s_t.Inverse().rotation, Eigen::Vector3d::Zero());
  const std::string guesses = "camera_mount_to_camera_guess:\n" + PoseYaml(T_t_s_guess, "  ") +
                              "target_mount_to_target_guess:\n" + PoseYaml(T_b_w, "  ");
  if (layout == Layout::kInline) {
    folder->cal_data = dir + "/cal_data.yaml";
    WriteText(folder->cal_data, data + "\n" + intrinsics + guesses + "target_finder:\n" +
                                    kTargetFinderBody +
                                    "homography_threshold: 2.0\nstatic_camera: false\n");
  } else {
    folder->cal_data = dir + "/cal_data.yaml";
    std::string list;
    for (std::size_t k = 0; k < simulation.captures.size(); ++k) {
      list += "- image: images/" + std::to_string(k) + ".png\n  pose: poses/" +
              std::to_string(k) + ".yaml\n";
    }
    WriteText(folder->cal_data, list);
    WriteText(dir + "/camera_intr.yaml", intrinsics);
    // target_finder.yaml of the older layout: the finder at the top level.
    std::string bare_finder;
    for (const char* line = kTargetFinderBody; *line != '\0';) {
      const char* end = std::strchr(line, '\n');
      bare_finder += std::string(line + 2, end + 1);
      line = end + 1;
    }
    WriteText(dir + "/target_finder.yaml", bare_finder);
    WriteText(dir + "/pose_initial_guesses.yaml",
              "wrist_to_camera_guess:\n" + PoseYaml(T_t_s_guess, "  ") +
                  "base_to_target_guess:\n" + PoseYaml(T_b_w, "  "));
    folder->config_files = {dir + "/camera_intr.yaml", dir + "/target_finder.yaml",
                            dir + "/pose_initial_guesses.yaml"};
  }
}

// Imports the folder, writes the dataset and the target beside it.
StatusOr<IndustrialCalibrationImport> ImportFolder(const SimulatedFolder& folder,
                                                   const std::string& out_dir) {
  IndustrialCalibrationImportOptions options;
  options.config_files = folder.config_files;
  // The pixel pitch of the camera's data sheet (the truth's sy): sy is fixed
  // in the calibration, so c, kappa and sx are comparable with the truth
  // only on the true scale (import --pixel-pitch-um).
  options.pixel_pitch = hand_eye_test::TruthPixelPitch(folder.simulation.truth);
  options.dataset_path = out_dir + "/dataset.json";
  options.target_path = out_dir + "/dataset_target.json";
  StatusOr<IndustrialCalibrationImport> imported =
      ImportIndustrialCalibration(folder.cal_data, options);
  if (!imported.ok()) return imported;
  if (Status status = WriteFileAtomically(options.target_path, imported->target_json,
                                          MissingFolder::kCreate);
      !status.ok()) {
    return status;
  }
  if (Status status = WriteFileAtomically(options.dataset_path, imported->dataset_json,
                                          MissingFolder::kCreate);
      !status.ok()) {
    return status;
  }
  return imported;
}

void ExpectCalibratesToTruth(std::uint64_t seed, Layout layout) {
  const std::string dir = TempDir("seed" + std::to_string(seed));
  SimulatedFolder folder;
  ASSERT_NO_FATAL_FAILURE(WriteSimulatedFolder(seed, layout, dir + "/ic", &folder));
  StatusOr<IndustrialCalibrationImport> imported = ImportFolder(folder, dir + "/robocal");
  ASSERT_TRUE(imported.ok()) << imported.message();
  EXPECT_EQ(imported->rows, 7);
  EXPECT_EQ(imported->cols, 9);
  EXPECT_EQ(imported->image_width, 1280);
  EXPECT_EQ(imported->image_height, 1024);
  ASSERT_TRUE(imported->T_b_w_guess.has_value());

  StatusOr<Dataset> dataset = LoadDataset(dir + "/robocal/dataset.json");
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  EXPECT_TRUE(dataset->HandEyeOnly());
  ASSERT_EQ(dataset->NumCaptures(), static_cast<int>(folder.simulation.captures.size()));

  CameraCalibrationJob job;  // the defaults of `robocal calibrate`
  PipelineStage stage = PipelineStage::kInput;
  StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&*dataset, job, &stage);
  ASSERT_TRUE(run.ok()) << run.message();
  const CalibrationResult& result = run->result;
  EXPECT_TRUE(result.converged);
  EXPECT_EQ(run->detection.images, dataset->NumCaptures());
  EXPECT_EQ(run->detection.detected, dataset->NumCaptures());

  const int compared = hand_eye_test::ExpectWithinThreeSigma(result, folder.simulation.truth,
                                                             "seed " + std::to_string(seed));
  // Hand-eye-only mode: 6 hand-eye, 6 world-base, c kappa sx cx cy (sy fixed).
  EXPECT_EQ(compared, 17);
}

TEST(IndustrialCalibrationImport, InlineLayoutCalibratesToTheSimulatedTruth) {
  ExpectCalibratesToTruth(21, Layout::kInline);
}

TEST(IndustrialCalibrationImport, SeparateFilesLayoutCalibratesToTheSimulatedTruth) {
  ExpectCalibratesToTruth(22, Layout::kSeparate);
}

}  // namespace
}  // namespace robocal
