// The report renderer: result.json read defensively, per-image statistics,
// and offscreen PNGs that really contain the drawings (read back with OpenCV).
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "figure_test_util.h"
#include "report_input.h"
#include "report_renderer.h"
#include "residual_statistics.h"

namespace robocal::report {
namespace {

namespace fs = std::filesystem;
using robocal::figure_test::CountColour;

std::string TempFolder(const std::string& name) {
  const fs::path folder = fs::path(testing::TempDir()) / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder.string();
}

std::string WriteJson(const std::string& folder, const nlohmann::json& root) {
  const std::string path = folder + "/result.json";
  std::ofstream(path) << root.dump();
  return path;
}

nlohmann::json PoseParameters(const std::string& prefix, const double pose[6]) {
  const char* names[6] = {"tx", "ty", "tz", "alpha", "beta", "gamma"};
  nlohmann::json rows = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) {
    rows.push_back({{"name", prefix + "." + names[k]}, {"value", pose[k]}, {"estimated", true}});
  }
  return rows;
}

TEST(ReportResidualStatisticsTest, PerImageRmsAndMaximum) {
  std::vector<ResidualRow> rows(3);
  rows[0].capture = 2;
  rows[0].v_px = Eigen::Vector2d(3.0, 4.0);  // |v| = 5
  rows[1].capture = 2;
  rows[1].v_px = Eigen::Vector2d(0.0, 0.0);
  rows[2].capture = 0;
  rows[2].station = 1;
  rows[2].v_px = Eigen::Vector2d(1.0, 0.0);
  const std::vector<ImageRms> images = PerImageRms(rows);
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(images[0].capture, 0);
  EXPECT_EQ(images[0].station, 1);
  EXPECT_DOUBLE_EQ(images[0].rms_px, 1.0);
  EXPECT_EQ(images[1].points, 2);
  EXPECT_DOUBLE_EQ(images[1].rms_px, std::sqrt(25.0 / 2.0));
  EXPECT_DOUBLE_EQ(MaxResidualPx(rows), 5.0);
}

TEST(ReportResidualStatisticsTest, BinsResidualsIntoSquareCells) {
  // 100 x 50 px image, 2 columns -> 50 px cells, 1 row.
  std::vector<ResidualRow> rows;
  for (int k = 0; k < 4; ++k) {  // left cell: mean (1, 2)
    ResidualRow row;
    row.p_px = Eigen::Vector2d(10.0 + k, 20.0);
    row.v_px = Eigen::Vector2d(k < 2 ? 0.0 : 2.0, 2.0);
    rows.push_back(row);
  }
  for (int k = 0; k < 2; ++k) {  // right cell: too few points
    ResidualRow row;
    row.p_px = Eigen::Vector2d(80.0, 10.0);
    rows.push_back(row);
  }
  ResidualRow unplaced;  // no position: ignored
  unplaced.v_px = Eigen::Vector2d(100.0, 100.0);
  rows.push_back(unplaced);
  const std::vector<ResidualCell> cells = BinResiduals(rows, 100.0, 50.0, 2);
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0].points, 4);
  EXPECT_DOUBLE_EQ(cells[0].mean_v_px.x(), 1.0);
  EXPECT_DOUBLE_EQ(cells[0].mean_v_px.y(), 2.0);
  EXPECT_DOUBLE_EQ(cells[0].centre_px.x(), 24.5);
}

TEST(ReportInputTest, MissingFieldsBecomeNotesNotErrors) {
  const std::string folder = TempFolder("report_input_empty");
  const StatusOr<ReportInput> input = LoadReportInput(WriteJson(folder, nlohmann::json::object()));
  ASSERT_TRUE(input.ok()) << input.message();
  EXPECT_TRUE(input->parameters.empty());
  EXPECT_FALSE(input->sigma0.has_value());
  EXPECT_GE(input->notes.size(), 2u);  // no parameters, no residuals
}

TEST(ReportInputTest, BrokenJsonNamesTheFile) {
  const std::string folder = TempFolder("report_input_broken");
  const std::string path = folder + "/result.json";
  std::ofstream(path) << "{\"sigma0\": ";
  const StatusOr<ReportInput> input = LoadReportInput(path);
  ASSERT_FALSE(input.ok());
  EXPECT_NE(input.message().find(path + ": not valid JSON"), std::string::npos) << input.message();
}

TEST(ReportInputTest, CameraPoseFromFlangePoseAndHandEye) {
  // T_b_s = T_b_t * T_s_t^-1 for a capture that carries T_b_t.
  const double hand_eye[6] = {0.05, 0.03, 0.1, 0.3, 0.5, 0.7};
  nlohmann::json root;
  root["parameters"] = PoseParameters("hand_eye", hand_eye);
  Pose6d flange_pose;
  flange_pose << 0.4, -0.1, 0.6, 3.0, 0.2, -1.0;
  const Rigid3d T_b_t = RigidFromPose(flange_pose);
  nlohmann::json matrix = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    matrix.push_back({T_b_t.Matrix()(r, 0), T_b_t.Matrix()(r, 1), T_b_t.Matrix()(r, 2),
                      T_b_t.Matrix()(r, 3)});
  }
  root["captures"] = {{{"station", 0}, {"T_b_t", matrix}}};
  const std::string folder = TempFolder("report_input_pose");
  const StatusOr<ReportInput> input = LoadReportInput(WriteJson(folder, root));
  ASSERT_TRUE(input.ok()) << input.message();
  ASSERT_EQ(input->captures.size(), 1u);
  const Rigid3d T_s_t = RigidFromPose(Pose6d(Eigen::Map<const Pose6d>(hand_eye)));
  const Rigid3d expected = T_b_t * T_s_t.Inverse();
  EXPECT_LT((input->captures[0].T_b_s.Matrix() - expected.Matrix()).norm(), 1e-9);
}

TEST(ReportRenderTest, RendersNonTrivialImagesWithoutADisplay) {
  const char* display = std::getenv("DISPLAY");
  const std::string previous_display = display != nullptr ? display : "";
  ::unsetenv("DISPLAY");

  const double world_base[6] = {0.5, 0.0, 0.0, 0.0, 0.0, 0.0};
  const double hand_eye[6] = {0.0, 0.0, 0.1, 0.0, 0.0, 0.0};
  nlohmann::json root;
  root["parameters"] = PoseParameters("world_base[0]", world_base);
  for (const auto& row : PoseParameters("hand_eye", hand_eye)) root["parameters"].push_back(row);
  root["sigma0"] = 1.0;
  root["image_width_px"] = 640;
  root["image_height_px"] = 480;
  // Four cameras 0.4 m above the plate centre, looking down (z_s = -z_b).
  root["captures"] = nlohmann::json::array();
  for (int j = 0; j < 4; ++j) {
    const double x = 0.4 + 0.07 * j;
    root["captures"].push_back(
        {{"station", 0},
         {"T_b_s", {{1, 0, 0, x}, {0, -1, 0, 0.05 * j}, {0, 0, -1, 0.4}, {0, 0, 0, 1}}}});
  }
  root["residuals"] = nlohmann::json::array();
  for (int j = 0; j < 4; ++j) {
    for (int k = 0; k < 30; ++k) {
      root["residuals"].push_back({{"capture", j},
                                   {"station", 0},
                                   {"point_id", k},
                                   {"dx_px", 0.1 * (j + 1) * std::cos(k)},
                                   {"dy_px", 0.1 * (j + 1) * std::sin(k)},
                                   {"x_px", 20.0 + 10.0 * k},
                                   {"y_px", 40.0 + 100.0 * j}});
    }
  }
  const std::string folder = TempFolder("report_render");
  const StatusOr<ReportInput> input = LoadReportInput(WriteJson(folder, root));
  ASSERT_TRUE(input.ok()) << input.message();
  const Status rendered = RenderReport(*input, folder + "/out");
  const char* display_after = std::getenv("DISPLAY");
  EXPECT_EQ(display_after, nullptr) << "DISPLAY not restored: " << display_after;
  if (!previous_display.empty()) ::setenv("DISPLAY", previous_display.c_str(), 1);
  ASSERT_TRUE(rendered.ok()) << rendered.message();

  const cv::Mat scene = cv::imread(folder + "/out/scene.png", cv::IMREAD_COLOR);
  const cv::Mat bars = cv::imread(folder + "/out/residuals_per_image.png", cv::IMREAD_COLOR);
  const cv::Mat vectors = cv::imread(folder + "/out/residual_vectors.png", cv::IMREAD_COLOR);
  const cv::Mat field = cv::imread(folder + "/out/residual_field.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(field.empty());
  EXPECT_GT(CountColour(field, 214, 39, 40, 40), 100);
  ASSERT_FALSE(scene.empty());
  ASSERT_FALSE(bars.empty());
  ASSERT_FALSE(vectors.empty());
  for (const cv::Mat* image : {&scene, &bars, &vectors}) {
    cv::Scalar mean, stddev;
    cv::meanStdDev(*image, mean, stddev);
    EXPECT_GT(stddev[0], 5.0);  // not uniform
  }
  // The frusta of station 0 (blue), the base frame's x axis (red), the bars,
  // and the residual vectors (red) are really drawn.
  const int frustum_pixels = CountColour(scene, 31, 119, 180, 40);
  const int axis_pixels = CountColour(scene, 220, 30, 30, 40);
  const int bar_pixels = CountColour(bars, 31, 119, 180, 40);
  const int vector_pixels = CountColour(vectors, 214, 39, 40, 40);
  std::printf("frustum %d, axis %d, bar %d, vector %d pixels\n", frustum_pixels, axis_pixels,
              bar_pixels, vector_pixels);
  EXPECT_GT(frustum_pixels, 200);
  EXPECT_GT(axis_pixels, 50);
  EXPECT_GT(bar_pixels, 10000);
  EXPECT_GT(vector_pixels, 300);

  std::ifstream report_file(folder + "/out/report.json");
  const nlohmann::json report = nlohmann::json::parse(report_file);
  EXPECT_EQ(report["images"]["scene.png"]["camera_poses"], 4);
  EXPECT_EQ(report["images"]["residual_vectors.png"]["vectors"], 120);
  EXPECT_EQ(report["images"]["residuals_per_image.png"]["per_image"].size(), 4u);
  EXPECT_NEAR(report["images"]["residuals_per_image.png"]["per_image"][3]["rms_px"].get<double>(),
              0.4, 1e-9);
}

}  // namespace
}  // namespace robocal::report
