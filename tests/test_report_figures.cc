// Every figure of the report rendered from one small fixture (a UR5e with a
// camera, two stations, six captures, a radial residual pattern, a
// correlation matrix, an evaluation): the PNG has the expected size, is not
// blank and shows its key colours; the same input gives the same bytes;
// report.json validates against docs/report.schema.json; index.html escapes
// what comes from input files. The VTK-free geometry and profiles are
// checked against their definitions.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "cell_geometry.h"
#include "correlation_heatmap.h"
#include "dataset_test_util.h"
#include "evaluation_bars.h"
#include "figure_test_util.h"
#include "offscreen_display.h"
#include "profile_charts.h"
#include "report_html.h"
#include "report_renderer.h"
#include "residual_plots.h"
#include "residual_profiles.h"
#include "robocal/kinematics.h"
#include "robocal/robot_io.h"
#include "scene_view.h"
#include "support/json_schema_subset.h"

namespace robocal::report {
namespace {

namespace fs = std::filesystem;
using robocal::figure_test::CountColour;
using robocal::figure_test::CountPixels;

std::string TempFolder(const std::string& name) {
  const fs::path folder = fs::path(testing::TempDir()) / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder.string();
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

const Pose6d kHandEye = (Pose6d() << 0.05, 0.03, 0.1, 0.35, 0.52, 0.70).finished();

// The fixture: UR5e at six joint configurations (two stations), a 200 x 160
// mm plate per station, 40 residuals per image with v = 2e-3 (p - c) (a
// radial pattern), four estimated parameters with one strong correlation.
ReportInput SmallCell() {
  ReportInput input;
  input.result_file = "fixture/result.json";
  SystemState state;
  state.robot = LoadRobotModelByName("ur5e").value();
  state.offsets.assign(static_cast<size_t>(kParametersPerJoint * state.robot.NumJoints()), 0.0);
  state.hand_eye = kHandEye;
  input.state = state;
  input.T_s_t = RigidFromPose(kHandEye);
  input.camera.width_px = 640;
  input.camera.height_px = 480;
  input.camera.half_fov_x = 0.35;
  input.camera.half_fov_y = 0.27;
  for (int l = 0; l < 2; ++l) {
    StationScene station;
    station.T_b_w = RigidFromPose((Pose6d() << 0.45, -0.2 + 0.4 * l, 0.0, 0.0, 0.0, 0.3).finished());
    station.plate_extent_w = Eigen::Vector4d(-0.1, 0.1, -0.08, 0.08);
    for (int i = 0; i < 5; ++i) {
      for (int j = 0; j < 4; ++j) station.control_points_w.emplace_back(-0.08 + 0.04 * i, -0.06 + 0.04 * j, 0.0);
    }
    input.stations.push_back(station);
  }
  const Eigen::Vector2d centre(319.5, 239.5);
  for (int k = 0; k < 6; ++k) {
    CaptureScene capture;
    capture.index = k;
    capture.station = k % 2;
    capture.joints = std::vector<double>{-0.3 + 0.6 * capture.station + 0.05 * k, -1.2 + 0.1 * k,
                                         1.4 - 0.05 * k, -1.7, -1.57, 0.2 * k};
    capture.T_b_s = ForwardKinematics(state.robot, *capture.joints) * input.T_s_t->Inverse();
    input.captures.push_back(capture);
    for (int p = 0; p < 40; ++p) {
      ResidualRow row;
      row.capture = k;
      row.station = capture.station;
      row.point_id = p;
      row.p_px = Eigen::Vector2d(20.0 + 75.0 * (p % 8) + 3.0 * k, 20.0 + 100.0 * (p / 8) + 2.0 * k);
      row.v_px = 2e-3 * (*row.p_px - centre) + Eigen::Vector2d(0.05 * std::sin(7.0 * p + k), 0.05 * std::cos(5.0 * p));
      input.residuals.push_back(row);
    }
  }
  input.parameters = {{"camera.c", 0.00843, 1e-6, "m", true, 7.1e7, true, true},
                      {"camera.sy", 5.2e-6, std::nullopt, "m/px", false, std::nullopt, std::nullopt, std::nullopt},
                      {"joint2.a", 1.2e-4, 3e-6, "m", true, 1600.0, true, true},
                      {"name<&\"'>", 1.0, 1.0, "<b>", true, 1.0, false, false}};
  input.sigma0 = 0.987654321;
  input.redundancy = 321;
  input.iterations = 6;
  input.converged = true;
  input.rms_px = 0.98;
  input.estimated_names = {"camera.c", "joint2.a", "joint3.a", "hand_eye.tz"};
  input.correlation = Eigen::Matrix4d::Identity();
  input.correlation(0, 3) = input.correlation(3, 0) = 0.95;
  input.correlation(1, 2) = input.correlation(2, 1) = -0.6;
  input.evaluation = {{"nominal", 20.0, 1.2e-3, 3.5e-3, 10}, {"calibrated", 1.0, 0.2e-3, 0.8e-3, 10}};
  input.evaluation_file = "fixture/evaluation.json";
  input.result_notes = {"sigma0 <check> & note"};
  return input;
}

class ReportFigures : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    display_ = new OffscreenDisplay();
    const Status acquired = display_->Acquire();
    ASSERT_TRUE(acquired.ok()) << acquired.message();
  }
  static void TearDownTestSuite() {
    delete display_;
    display_ = nullptr;
  }

  using Renderer = Status (*)(const ReportInput&, const std::string&, nlohmann::json*);

  // Renders one figure of SmallCell() and reads it back (colour).
  cv::Mat Render(Renderer render, const std::string& name, nlohmann::json* summary = nullptr) {
    const std::string path = TempFolder("report_figures_" + name) + "/" + name + ".png";
    nlohmann::json details = nlohmann::json::object();
    const Status rendered = render(SmallCell(), path, &details);
    EXPECT_TRUE(rendered.ok()) << rendered.message();
    if (summary != nullptr) *summary = details;
    const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
    EXPECT_FALSE(image.empty()) << path;
    if (!image.empty()) {
      cv::Scalar mean, stddev;
      cv::meanStdDev(image, mean, stddev);
      EXPECT_GT(stddev[0], 5.0) << name << " is (nearly) uniform";
    }
    return image;
  }

  static OffscreenDisplay* display_;
};

OffscreenDisplay* ReportFigures::display_ = nullptr;

TEST_F(ReportFigures, SceneShowsTheRobotTheFrustaOfBothStationsAndThePlates) {
  nlohmann::json summary;
  const cv::Mat scene = Render(&RenderScene, "scene", &summary);
  ASSERT_FALSE(scene.empty());
  EXPECT_EQ(scene.cols, 1280);
  EXPECT_EQ(scene.rows, 960);
  EXPECT_EQ(summary["robot_joints"], 6);
  EXPECT_EQ(summary["camera_poses"], 6);
  // Joint axes: lit cyan cylinders (blue and green high, red low).
  const int joints = CountPixels(scene, [](int r, int g, int b) { return r < 90 && g > 110 && b > 130 && std::abs(g - b) < 45; });
  const int station0 = CountColour(scene, 31, 119, 180, 12);
  const int station1 = CountColour(scene, 255, 127, 14, 12);
  const int plate_fill = CountColour(scene, 199, 221, 236, 6);  // station 0 blue mixed 75 % with white
  std::printf("joint %d, station0 %d, station1 %d, plate %d pixels\n", joints, station0, station1, plate_fill);
  EXPECT_GT(joints, 150);
  EXPECT_GT(station0, 150);
  EXPECT_GT(station1, 150);
  EXPECT_GT(plate_fill, 500);
}

TEST_F(ReportFigures, TopViewShowsTheCell) {
  const cv::Mat top = Render(&RenderSceneTop, "scene_top");
  ASSERT_FALSE(top.empty());
  EXPECT_GT(CountColour(top, 31, 119, 180, 12), 100);
  EXPECT_GT(CountColour(top, 255, 127, 14, 12), 100);
}

TEST_F(ReportFigures, JointResidualsHaveAPanelPerJointWithBothComponents) {
  nlohmann::json summary;
  const cv::Mat image = Render(&RenderJointResiduals, "joint_residuals", &summary);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 1280);
  EXPECT_EQ(summary["panels"].size(), 6u);
  EXPECT_GT(CountColour(image, 31, 119, 180, 20), 50);    // dx line (partly under dy)
  EXPECT_GT(CountColour(image, 255, 127, 14, 20), 300);   // dy line
}

TEST_F(ReportFigures, RadialProfileShowsBothComponents) {
  nlohmann::json summary;
  const cv::Mat image = Render(&RenderRadialProfile, "radial_profile", &summary);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.rows, 720);
  EXPECT_GT(CountColour(image, 31, 119, 180, 20), 300);
  EXPECT_GT(CountColour(image, 255, 127, 14, 20), 300);
  EXPECT_GT(summary["largest_mean_radial_px"].get<double>(), 0.3);
}

TEST_F(ReportFigures, CorrelationHeatmapColoursAndLabelsTheStrongPair) {
  nlohmann::json summary;
  const cv::Mat image = Render(&RenderCorrelationHeatmap, "correlation", &summary);
  ASSERT_FALSE(image.empty());
  const Rgb strong = CorrelationColour(0.95);
  const Rgb negative = CorrelationColour(-0.6);
  EXPECT_GT(CountColour(image, strong[0], strong[1], strong[2], 4), 2000);
  EXPECT_GT(CountColour(image, negative[0], negative[1], negative[2], 4), 2500);  // two 40 px cells
  ASSERT_EQ(summary["strong_pairs"].size(), 1u);
  EXPECT_EQ(summary["strong_pairs"][0][0], "camera.c");
  EXPECT_EQ(summary["strong_pairs"][0][1], "hand_eye.tz");
}

TEST_F(ReportFigures, EvaluationBarsShowNominalAndCalibrated) {
  nlohmann::json summary;
  const cv::Mat image = Render(&RenderEvaluationBars, "evaluation", &summary);
  ASSERT_FALSE(image.empty());
  EXPECT_GT(CountColour(image, 127, 127, 127, 6), 3000);
  EXPECT_GT(CountColour(image, 44, 160, 44, 6), 300);
  EXPECT_NEAR(summary["metrics"]["E_T"]["nominal"].get<double>(), 1.2, 1e-12);
}

TEST_F(ReportFigures, StationResidualFieldUsesOnlyThatStation) {
  const std::string path = TempFolder("report_figures_station") + "/field.png";
  nlohmann::json summary;
  ASSERT_TRUE(RenderStationResidualField(SmallCell(), 1, path, &summary).ok());
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_GT(CountColour(image, 214, 39, 40, 20), 200);
  EXPECT_EQ(summary["station"], 1);
}

TEST_F(ReportFigures, SameInputGivesByteIdenticalPngs) {
  const std::string folder = TempFolder("report_figures_determinism");
  for (const auto& [name, render] : std::vector<std::pair<std::string, Renderer>>{
           {"scene", &RenderScene}, {"joint_residuals", &RenderJointResiduals},
           {"correlation", &RenderCorrelationHeatmap}, {"field", &RenderResidualField}}) {
    nlohmann::json summary;
    ASSERT_TRUE(render(SmallCell(), folder + "/" + name + "_1.png", &summary).ok());
    ASSERT_TRUE(render(SmallCell(), folder + "/" + name + "_2.png", &summary).ok());
    const std::string first = FileBytes(folder + "/" + name + "_1.png");
    EXPECT_GT(first.size(), 5000u) << name;
    EXPECT_TRUE(first == FileBytes(folder + "/" + name + "_2.png")) << name << " differs";
  }
}

TEST(ReportSchema, ReportJsonOfTheFixtureIsValidAndThePageEscapesInput) {
  const std::string folder = TempFolder("report_schema");
  const Status rendered = RenderReport(SmallCell(), folder);
  ASSERT_TRUE(rendered.ok()) << rendered.message();
  const nlohmann::json schema =
      dataset_test::ReadJsonFile(dataset_test::TestDataFile("../../docs/report.schema.json"));
  const nlohmann::json report = dataset_test::ReadJsonFile(folder + "/report.json");
  const test_support::SchemaSubsetValidator validator(schema);
  EXPECT_EQ(validator.Check(report, schema, ""), "");
  // A report.json that breaks the schema is caught (the check can fail).
  nlohmann::json broken = report;
  broken["summary"]["sigma0"] = "0.9";
  EXPECT_NE(validator.Check(broken, schema, ""), "");
  broken = report;
  broken["figures"][0].erase("caption");
  EXPECT_NE(validator.Check(broken, schema, ""), "");

  EXPECT_GE(report["figures"].size(), 10u);  // incl. both station fields and the evaluation
  for (const auto& figure : report["figures"]) {
    EXPECT_TRUE(fs::exists(folder + "/" + figure["file"].get<std::string>())) << figure["file"];
  }
  const std::string page = FileBytes(folder + "/index.html");
  EXPECT_NE(page.find("name&lt;&amp;&quot;&#39;&gt;"), std::string::npos);
  EXPECT_NE(page.find("&lt;b&gt;"), std::string::npos);
  EXPECT_NE(page.find("sigma0 &lt;check&gt; &amp; note"), std::string::npos);
  EXPECT_EQ(page.find("<check>"), std::string::npos);
  EXPECT_NE(page.find("data-key=\"summary.sigma0\" data-value=\"0.987654321\">0.987654<"),
            std::string::npos);
  EXPECT_EQ(page.find("http"), std::string::npos) << "the page must not reference the network";
}

TEST(ReportHtml, EscapesEveryMarkupCharacter) {
  EXPECT_EQ(HtmlEscape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
  EXPECT_EQ(HtmlEscape("plain σ"), "plain σ");
}

TEST(ReportCellGeometry, JointFramesEndAtTheForwardKinematics) {
  const RobotModel robot = LoadRobotModelByName("ur5e").value();
  std::vector<double> offsets(static_cast<size_t>(kParametersPerJoint * robot.NumJoints()), 0.0);
  offsets[kParametersPerJoint * 1 + kJointA] = 2e-3;
  offsets[kParametersPerJoint * 3 + kJointTheta] = 0.01;
  const std::vector<double> joints = {0.1, -1.0, 1.2, -0.4, 0.7, 2.0};
  const std::vector<Rigid3d> frames = JointFrames(robot, offsets, joints);
  ASSERT_EQ(frames.size(), 7u);
  EXPECT_LT((frames[0].Matrix() - Eigen::Matrix4d::Identity()).norm(), 1e-15);
  EXPECT_LT((frames.back().Matrix() - ForwardKinematics(robot, joints, offsets).Matrix()).norm(), 1e-12);
  // Joint 1 of a UR5e lifts frame 1 by d1 = 0.1625 m above the base.
  EXPECT_NEAR(frames[1].translation.z(), 0.1625, 1e-12);
}

TEST(ReportResidualProfiles, BinnedMeanAndStdFollowTheirDefinition) {
  const std::vector<double> xs = {0.0, 0.1, 0.2, 0.9, 1.0, 0.95};
  const std::vector<double> ys = {1.0, 2.0, 3.0, 10.0, 14.0, 12.0};
  const std::vector<ProfileBin> bins = BinProfile(xs, ys, 2, 3);
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_DOUBLE_EQ(bins[0].mean, 2.0);
  EXPECT_DOUBLE_EQ(bins[0].std, 1.0);
  EXPECT_DOUBLE_EQ(bins[1].mean, 12.0);
  EXPECT_DOUBLE_EQ(bins[1].std, 2.0);
  EXPECT_DOUBLE_EQ(bins[0].x_centre, 0.25);
  EXPECT_TRUE(BinProfile(xs, ys, 2, 4).empty());
  EXPECT_TRUE(BinProfile({1.0, 1.0}, {0.0, 0.0}, 3, 1).empty());
}

TEST(ReportResidualProfiles, RadialPatternIsRadialNotTangential) {
  ReportInput input = SmallCell();
  for (ResidualRow& row : input.residuals) {
    row.v_px = 2e-3 * (*row.p_px - Eigen::Vector2d(319.5, 239.5));
  }
  const RadialProfile profile = RadialResidualProfile(input, 8);
  ASSERT_FALSE(profile.radial.empty());
  for (const ProfileBin& bin : profile.radial) {
    EXPECT_NEAR(bin.mean, 2e-3 * bin.x_centre, 2e-3 * 25.0) << "r = " << bin.x_centre;
  }
  for (const ProfileBin& bin : profile.tangential) EXPECT_NEAR(bin.mean, 0.0, 1e-12);
}

TEST(ReportResidualProfiles, JointProfileFollowsAResidualThatGrowsWithAJoint) {
  ReportInput input = SmallCell();
  // dx = 0.5 px per rad of joint 6 (index 5), dy = 0.
  for (ResidualRow& row : input.residuals) {
    row.v_px = Eigen::Vector2d(0.5 * (*input.captures[row.capture].joints)[5], 0.0);
  }
  const std::vector<JointProfile> profiles = JointResidualProfiles(input, 6);
  ASSERT_EQ(profiles.size(), 6u);
  EXPECT_EQ(profiles[5].x_unit, "deg");
  ASSERT_FALSE(profiles[5].dx.empty());
  for (const ProfileBin& bin : profiles[5].dx) {
    EXPECT_NEAR(bin.mean, 0.5 * bin.x_centre * M_PI / 180.0, 0.5 * 0.2 / 2 + 1e-9);
  }
  for (const ProfileBin& bin : profiles[5].dy) EXPECT_DOUBLE_EQ(bin.mean, 0.0);
}

}  // namespace
}  // namespace robocal::report
