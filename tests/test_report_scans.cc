// The report of a 3D sensor (docs/report.md "3D sensors"): the signed
// point-to-plane residuals recomputed from the clouds through the
// calibrated chain (scan_scene.h) against residuals put into synthetic
// clouds, and the figures that show them (the cell with the CAD object and
// a scan, the scans coloured by residual): size, not blank, key colours.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "colours.h"
#include "correlation_heatmap.h"
#include "dataset_test_util.h"
#include "figure_test_util.h"
#include "offscreen_display.h"
#include "robocal/dataset.h"
#include "robocal/plugin_context.h"
#include "robocal/point_cloud_io.h"
#include "scan_residual_view.h"
#include "scan_scene.h"
#include "scene_view.h"

namespace robocal::report {
namespace {

namespace fs = std::filesystem;
using robocal::figure_test::CountColour;

std::string TempFolder(const std::string& name) {
  const fs::path folder = fs::path(testing::TempDir()) / name;
  fs::remove_all(folder);
  fs::create_directories(folder / "clouds");
  return folder.string();
}

// A point put on a used face of the object and moved along its normal by
// `distance_m`: the residual AddScanScene must find.
struct PlantedPoint {
  Eigen::Vector3d p_w;
  double distance_m;
};

// The cell: the frustum-on-wedge object (share/targets/frustum_wedge.json)
// at one station, two scans seen from two sensor poses; each scan holds
// points inside the used faces (centroid-near barycentric samples), moved
// along the face normal by d ~ N(0, 0.4 mm) (seed 7), in s.
class ReportScans : public testing::Test {
 protected:
  void SetUp() override {
    // One folder per test: ctest -j runs the tests of this fixture at once.
    folder_ = TempFolder(std::string("report_scans_") +
                         testing::UnitTest::GetInstance()->current_test_info()->name());
    const std::string definition =
        fs::absolute(dataset_test::TestDataFile("../../share/targets/frustum_wedge.json")).string();
    nlohmann::json dataset = {
        {"format", "robocal-dataset"},
        {"version", 1},
        {"robot", "ur3e"},
        {"sensor", {{"plugin", "structured_light"}}},
        {"target", {{"plugin", "cad_frustum"}, {"definition", definition}}},
        {"stations",
         {{{"name", "object"},
           {"captures",
            {{{"joints_deg", {0, -90, 90, -90, -90, 0}}, {"cloud", "clouds/scan_000.ply"}},
             {{"joints_deg", {5, -85, 85, -95, -90, 10}}, {"cloud", "clouds/scan_001.ply"}}}}}}}};
    std::ofstream(folder_ + "/dataset.json") << dataset.dump(1);
    Dataset loaded_for_target;
    loaded_for_target.target.plugin = "cad_frustum";
    loaded_for_target.target.definition_file = definition;
    std::unique_ptr<SurfaceTarget> target = CreateDatasetSurfaceTarget(loaded_for_target).value();

    StationScene station;
    station.T_b_w = RigidFromPose((Pose6d() << 0.16, -0.34, 0.035, -0.2, -0.05, 0.26).finished());
    input_.stations.push_back(station);
    std::mt19937_64 random(7);
    std::normal_distribution<double> noise(0.0, 4e-4);
    for (int k = 0; k < 2; ++k) {
      CaptureScene capture;
      capture.index = k;
      capture.station = 0;
      // Sensor 0.35 m above the object, looking down (z of s along -z of w).
      const Rigid3d T_w_s = RigidFromPose(
          (Pose6d() << 0.02 * k, -0.01, 0.35, M_PI + 0.1 * k, 0.05, 0.3 * k).finished());
      capture.T_b_s = station.T_b_w * T_w_s;
      input_.captures.push_back(capture);
      std::vector<Eigen::Vector3d> cloud_s;
      for (const SurfaceFace& face : target->Faces()) {
        if (!face.used_for_calibration) continue;
        for (const int triangle : face.triangles) {
          const Eigen::Vector3i& t = target->Triangles()[triangle];
          for (int i = 0; i < 40; ++i) {
            // Near the centroid: far from the face's edges, so the nearest face is its own.
            const double a = 0.25 + 0.5 * ((i * 7) % 40) / 40.0 * 0.33;
            const double b = 0.25 + 0.5 * ((i * 13) % 40) / 40.0 * 0.33;
            const Eigen::Vector3d on_face = a * target->Vertices()[t[0]] +
                                            b * target->Vertices()[t[1]] +
                                            (1.0 - a - b) * target->Vertices()[t[2]];
            const double d = noise(random);
            const Eigen::Vector3d p_w = on_face + d * face.normal_w;
            planted_.push_back({p_w, d});
            cloud_s.push_back(T_w_s.Inverse() * p_w);
          }
        }
      }
      const std::string file = folder_ + "/clouds/scan_00" + std::to_string(k) + ".ply";
      ASSERT_TRUE(WritePointCloudPly(file, cloud_s).ok());
    }
    StatusOr<Dataset> loaded = LoadDataset(folder_ + "/dataset.json");
    ASSERT_TRUE(loaded.ok()) << loaded.message();
    dataset_ = *loaded;
  }

  std::string folder_;
  ReportInput input_;
  Dataset dataset_;
  std::vector<PlantedPoint> planted_;
};

TEST_F(ReportScans, ResidualsThroughTheCalibratedChainAreThePlantedDistances) {
  AddScanScene(dataset_, &input_);
  ASSERT_TRUE(input_.scans.has_value());
  const ScanScene& scans = *input_.scans;
  EXPECT_EQ(scans.scans_read, 2);
  EXPECT_GT(scans.triangles.size(), 4u);
  ASSERT_EQ(scans.residual_points.size(), planted_.size());
  // 1 um: the clouds go through PLY and the face planes through the
  // surface index; a wrong frame in the chain is off by millimetres.
  int matched = 0;
  double largest_error = 0.0;
  for (size_t k = 0; k < planted_.size(); ++k) {
    const ScanResidualPoint& point = scans.residual_points[k];
    EXPECT_LT((point.p_w - planted_[k].p_w).norm(), 1e-6);
    const double error = std::abs(point.distance_m - planted_[k].distance_m);
    largest_error = std::max(largest_error, error);
    matched += error < 1e-6 ? 1 : 0;
  }
  // Every point lies near its face's centroid: its own face is the nearest.
  std::printf("largest |d - planted d| = %.3g m\n", largest_error);
  EXPECT_EQ(matched, static_cast<int>(planted_.size()));
  EXPECT_EQ(scans.drawn_capture, 0);
  EXPECT_EQ(scans.drawn_scan_b.size(), planted_.size() / 2);
  EXPECT_NEAR(scans.depth_m, 0.35, 0.05);
}

TEST_F(ReportScans, AWrongStationPoseShiftsTheResiduals) {
  // The object 2 mm lower in b than the scans say: the points end up above
  // the top faces, mean d clearly positive on the faces that face up.
  input_.stations[0].T_b_w.translation.z() -= 2e-3;
  AddScanScene(dataset_, &input_);
  double sum = 0.0;
  for (const ScanResidualPoint& point : input_.scans->residual_points) sum += point.distance_m;
  EXPECT_GT(sum / input_.scans->residual_points.size(), 5e-4);
}

TEST_F(ReportScans, FiguresShowTheObjectTheScanAndBothSignsOfResidual) {
  AddScanScene(dataset_, &input_);
  OffscreenDisplay display;
  ASSERT_TRUE(display.Acquire().ok());
  nlohmann::json summary = nlohmann::json::object();
  const std::string residual_png = folder_ + "/scan_residuals.png";
  const Status rendered = RenderScanResiduals(input_, residual_png, &summary);
  ASSERT_TRUE(rendered.ok()) << rendered.message();
  const cv::Mat residuals = cv::imread(residual_png, cv::IMREAD_COLOR);
  ASSERT_FALSE(residuals.empty());
  EXPECT_EQ(residuals.cols, 1280);
  const double range = summary["colour_range_mm"].get<double>() * 1e-3;
  // Points of either sign at about one RMS (a third of the scale), and the colour bar's ends.
  const int red = CountColour(residuals, ResidualColour(0.5 * range, range), 40);
  const int blue = CountColour(residuals, ResidualColour(-0.5 * range, range), 40);
  std::printf("residual figure: %d red, %d blue pixels, range %.3f mm\n", red, blue, range * 1e3);
  EXPECT_GT(red, 200);
  EXPECT_GT(blue, 200);
  EXPECT_EQ(summary["points"], static_cast<int>(planted_.size()));
  EXPECT_EQ(summary["scans"], 2);

  summary = nlohmann::json::object();
  const std::string scene_png = folder_ + "/scene.png";
  ASSERT_TRUE(RenderScene(input_, scene_png, &summary).ok());
  const cv::Mat scene = cv::imread(scene_png, cv::IMREAD_COLOR);
  ASSERT_FALSE(scene.empty());
  const int scan = CountColour(scene, kScanMagenta, 20);
  std::printf("scene: %d scan pixels\n", scan);
  EXPECT_GT(scan, 100);
  EXPECT_EQ(summary["scan_points"], static_cast<int>(planted_.size() / 2));
  EXPECT_GT(summary["mesh_triangles"].get<int>(), 4);
  EXPECT_EQ(summary["camera_poses"], 2);
}

}  // namespace
}  // namespace robocal::report
