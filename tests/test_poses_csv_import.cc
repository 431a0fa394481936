// Import of flange poses from a CSV (robocal/poses_csv_import.h,
// docs/interop.md "Import: poses-csv"): the rendered hand-eye cell of
// hand_eye_cell_test_util.h written as a CSV in each convention the header
// can state (mm and a rotation vector in degrees; m and a quaternion; the
// inverse pose), imported, and calibrated with the pipeline of `robocal
// calibrate`: every estimated hand-eye, world-base and camera parameter
// within 3 sigma of the simulated truth. Then the bad inputs, each one line
// naming the file, the line and the column.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "hand_eye_cell_test_util.h"
#include "robocal/camera_calibration.h"
#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/poses_csv_import.h"
#include "test_paths.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;

std::string TempDir(const std::string& name) {
  const std::string dir = std::string(test_paths::BinaryDir()) + "/test_tmp/poses_csv/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream file(path);
  file << text;
}

enum class Convention { kMillimetresRotationVectorDeg, kMetresQuaternion, kBaseInFlangeQuaternion };

// The cell's poses as a CSV, images relative to the CSV's folder, with an
// extra column a user's file may have.
std::string CsvOf(const hand_eye_test::RenderedCell& cell, Convention convention) {
  std::string text = "# flange poses of the simulated cell\n";
  const bool quaternion = convention != Convention::kMillimetresRotationVectorDeg;
  text += convention == Convention::kMillimetresRotationVectorDeg ? "# translation: mm\n# angles: deg\n"
                                                                   : "# translation: m\n";
  text += convention == Convention::kBaseInFlangeQuaternion ? "# pose: base_in_flange\n"
                                                            : "# pose: flange_in_base\n";
  text += quaternion ? "stamp,qx,qy,qz,qw,x,y,z,image\n" : "image,x,y,z,rx,ry,rz\n";
  for (size_t k = 0; k < cell.T_b_t.size(); ++k) {
    const Rigid3d pose =
        convention == Convention::kBaseInFlangeQuaternion ? cell.T_b_t[k].Inverse() : cell.T_b_t[k];
    const std::string image = "images/" + std::to_string(k) + ".png";
    char line[512];
    if (quaternion) {
      const Eigen::Quaterniond q(pose.rotation);
      std::snprintf(line, sizeof(line), "%zu,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%s\n", k, q.x(),
                    q.y(), q.z(), q.w(), pose.translation.x(), pose.translation.y(),
                    pose.translation.z(), image.c_str());
    } else {
      const Eigen::AngleAxisd axis_angle(pose.rotation);
      const Eigen::Vector3d r = axis_angle.axis() * axis_angle.angle() * 180.0 / M_PI;
      const Eigen::Vector3d t = pose.translation * 1e3;
      std::snprintf(line, sizeof(line), "%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", image.c_str(), t.x(),
                    t.y(), t.z(), r.x(), r.y(), r.z());
    }
    text += line;
  }
  return text;
}

PosesCsvImportOptions OptionsFor(const std::string& target_definition, double pixel_pitch,
                                 const std::string& out_dir) {
  PosesCsvImportOptions options;
  options.target_plugin = "halcon_circles";
  options.target_definition = target_definition;
  options.pixel_pitch = pixel_pitch;
  options.focal_px = 1540.0;  // the data sheet's, 12 % off
  options.dataset_path = out_dir + "/dataset.json";
  return options;
}

// Each test has folders of its own: ctest runs the tests of this file as
// separate processes at the same time.
TEST(PosesCsvImport, EveryConventionCalibratesToTheSimulatedTruth) {
  const std::string dir = TempDir("every_convention");
  hand_eye_test::RenderedCell cell;
  ASSERT_NO_FATAL_FAILURE(hand_eye_test::RenderCell(11, dir + "/cell", &cell));
  const double pixel_pitch = hand_eye_test::TruthPixelPitch(cell.simulation.truth);

  ASSERT_FALSE(cell.images.empty());
  for (const Convention convention : {Convention::kMillimetresRotationVectorDeg, Convention::kMetresQuaternion,
                                      Convention::kBaseInFlangeQuaternion}) {
    const std::string label = "convention " + std::to_string(static_cast<int>(convention));
    const std::string csv = dir + "/cell/poses.csv";
    WriteText(csv, CsvOf(cell, convention));
    const std::string out = dir + "/out" + std::to_string(static_cast<int>(convention));
    fs::create_directories(out);
    StatusOr<PosesCsvImport> imported =
        ImportPosesCsv(csv, OptionsFor(cell.target_definition, pixel_pitch, out));
    ASSERT_TRUE(imported.ok()) << imported.message();
    EXPECT_EQ(imported->observations, static_cast<int>(cell.images.size()));
    EXPECT_EQ(imported->image_width, 1280);
    EXPECT_EQ(imported->image_height, 1024);
    EXPECT_EQ(imported->ignored_columns,
              convention == Convention::kMillimetresRotationVectorDeg ? std::vector<std::string>{}
                                                                       : std::vector<std::string>{"stamp"});
    ASSERT_TRUE(WriteFileAtomically(out + "/dataset.json", imported->dataset_json).ok());
    StatusOr<Dataset> dataset = LoadDataset(out + "/dataset.json");
    ASSERT_TRUE(dataset.ok()) << dataset.message();
    EXPECT_TRUE(dataset->HandEyeOnly());
    StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&*dataset, CameraCalibrationJob());
    ASSERT_TRUE(run.ok()) << run.message();
    EXPECT_TRUE(run->result.converged);
    EXPECT_EQ(run->detection.detected, dataset->NumCaptures());
    // 6 hand-eye, 6 world-base, c kappa sx cx cy (sy fixed).
    EXPECT_EQ(hand_eye_test::ExpectWithinThreeSigma(run->result, cell.simulation.truth, label), 17);
  }
}

// Each bad input: one line naming the file, the line and the column (every
// case fails before an image is looked at, so none is rendered).
TEST(PosesCsvImport, BadInputIsOneLineNamingTheFileLineAndColumn) {
  const std::string dir = TempDir("bad_input");
  const std::string target_definition = hand_eye_test::CellDir() + "/circle_grid_7x9.json";
  struct Case {
    std::string name, text, message;
  };
  const std::string header = "# translation: m\n# pose: flange_in_base\n";
  const std::string columns = "image,x,y,z,qw,qx,qy,qz\n";
  const std::vector<Case> cases = {
      {"no_translation", "# pose: flange_in_base\n" + columns + "images/0.png,0,0,0,1,0,0,0\n",
       "header \"# translation: ...\": missing; expected m | mm"},
      {"bad_pose", "# translation: m\n# pose: tool0\n" + columns + "images/0.png,0,0,0,1,0,0,0\n",
       "header pose: expected flange_in_base | base_in_flange, got \"tool0\""},
      {"no_rotation", header + "image,x,y,z\nimages/0.png,0,0,0\n", "expected one rotation"},
      {"vector_without_angles", header + "image,x,y,z,rx,ry,rz\nimages/0.png,0,0,0,0,0,0\n",
       "header \"# angles: ...\": missing; expected rad | deg"},
      {"not_a_number", header + columns + "images/0.png,0,0,0,n/a,0,0,0\n",
       "poses_not_a_number.csv:4: qw: expected a finite number, got \"n/a\""},
      {"not_unit", header + columns + "images/0.png,0,0,0,2,0,0,0\n",
       "poses_not_unit.csv:4: qw, qx, qy, qz: expected a unit quaternion, got norm 2"},
      {"short_row", header + columns + "images/0.png,0,0,0,1,0,0\n",
       "poses_short_row.csv:4: expected 8 cells as in the column header, got 7"},
      {"missing_image", header + columns + "images/none.png,0,0,0,1,0,0,0\n",
       "poses_missing_image.csv:4: image: expected an existing image file, got \"images/none.png\""},
      {"no_rows", header + columns, "expected at least one capture row"},
  };
  for (const Case& c : cases) {
    const std::string csv = dir + "/poses_" + c.name + ".csv";
    WriteText(csv, c.text);
    const StatusOr<PosesCsvImport> imported = ImportPosesCsv(csv, OptionsFor(target_definition, 5e-6, dir));
    ASSERT_FALSE(imported.ok()) << c.name;
    EXPECT_NE(imported.message().find(c.message), std::string::npos) << c.name << ": " << imported.message();
    EXPECT_EQ(imported.message().find('\n'), std::string::npos) << c.name;
  }
}

}  // namespace
}  // namespace robocal
