// Tests of the opencv_boards target plugin (docs/targets-opencv.md): the
// three definition spellings and their errors, rendered boards detected with
// the right ids and accurate points (chessboard, ChArUco, circle grids of
// both polarities, rolled past 90 deg), images without the board.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "plugin_test_util.h"
#include "robocal/circle_bias.h"
#include "robocal/homography_renderer.h"
#include "robocal/pinhole_sensor.h"
#include "robocal/rigid3.h"
#include "test_paths.h"

namespace robocal {
namespace {

const std::string kShareTargets = std::string(robocal::test_paths::DataDir()) + "/../../share/targets";

std::string ReadShareTarget(const std::string& name) {
  std::ifstream file(kShareTargets + "/" + name);
  std::ostringstream text;
  text << file.rdbuf();
  return text.str();
}

// A target from the built opencv_boards plugin, or null with *error.
std::unique_ptr<PointTarget> CreateBoard(const std::string& definition, std::string* error) {
  const PluginInfo* info = testing::LoadBuiltPlugin("opencv_boards", error);
  if (info == nullptr) return nullptr;
  std::unique_ptr<TargetModel> created(info->create_target(definition, kShareTargets, error));
  return TakePointTarget(&created);
}

std::string ErrorOf(const std::string& definition) {
  std::string error;
  EXPECT_FALSE(CreateBoard(definition, &error)) << definition;
  return error;
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(OpenCvBoardsDefinition, KalibrRosIndustrialAndOpenCvSpellings) {
  std::string error;
  const auto checker = CreateBoard(ReadShareTarget("checkerboard_7x6.yaml"), &error);
  ASSERT_TRUE(checker) << error;
  ASSERT_EQ(checker->ControlPoints().size(), 42u);
  EXPECT_NEAR(checker->ControlPoints()[8].p_w.x(), 0.03, 1e-12);  // id 8 = row 1, column 1
  EXPECT_NEAR(checker->ControlPoints()[8].p_w.y(), 0.03, 1e-12);
  EXPECT_EQ(checker->ControlPoints()[8].radius, 0.0);
  EXPECT_EQ(checker->PrintedSide(), -1);

  const auto circles = CreateBoard(ReadShareTarget("circlegrid_7x6.yaml"), &error);
  ASSERT_TRUE(circles) << error;
  ASSERT_EQ(circles->ControlPoints().size(), 42u);
  EXPECT_NEAR(circles->ControlPoints()[41].p_w.x(), 0.18, 1e-12);
  EXPECT_NEAR(circles->ControlPoints()[41].radius, 0.0075, 1e-12);

  const auto acircles = CreateBoard(ReadShareTarget("acircles_4x11.json"), &error);
  ASSERT_TRUE(acircles) << error;
  ASSERT_EQ(acircles->ControlPoints().size(), 44u);
  // Row 1 is shifted by one pitch: id 4 = (2 * 0 + 1) * 20 mm.
  EXPECT_NEAR(acircles->ControlPoints()[4].p_w.x(), 0.02, 1e-12);
  EXPECT_NEAR(acircles->ControlPoints()[4].p_w.y(), 0.02, 1e-12);

  const auto charuco = CreateBoard(ReadShareTarget("charuco_5x7.yaml"), &error);
  ASSERT_TRUE(charuco) << error;
  ASSERT_EQ(charuco->ControlPoints().size(), 24u);  // (5 - 1) x (7 - 1)
  EXPECT_NEAR(charuco->ControlPoints()[0].p_w.x(), 0.036195, 1e-6);

  const auto from_json = CreateBoard(
      R"({"plugin": "opencv_boards", "pattern": "charuco", "board_width": 6, "board_height": 4,
          "square_size": 0.04, "marker_size": 0.03, "dictionary": "DICT_5X5_100"})",
      &error);
  ASSERT_TRUE(from_json) << error;
  EXPECT_EQ(from_json->ControlPoints().size(), 15u);
}

TEST(OpenCvBoardsDefinition, BadDefinitionsNameTheFieldAndTheExpectation) {
  EXPECT_TRUE(Contains(ErrorOf("target_type: aprilgrid\ntagCols: 6\n"), "apriltag_board")) << ErrorOf("target_type: aprilgrid\n");
  EXPECT_TRUE(Contains(ErrorOf("target_type: checkerboard\ntargetCols: six\ntargetRows: 6\nrowSpacingMeters: 0.03\n"
                               "colSpacingMeters: 0.03\n"),
                       "targetCols: expected an integer >= 3, got 'six'"));
  EXPECT_TRUE(Contains(ErrorOf("target_type: checkerboard\ntargetCols: 7\ntargetRows: 6\nrowSpacingMeters: 0.03\n"),
                       "colSpacingMeters: missing"));
  EXPECT_TRUE(Contains(ErrorOf("target_type: circlegrid\ntargetCols: 7\ntargetRows: 6\nspacingMeters: 0.03\n"),
                       "circleDiameterMeters: missing"));
  EXPECT_TRUE(Contains(ErrorOf("target_type: circlegrid\ntargetCols: 7\ntargetRows: 6\nspacingMeters: 0.03\n"
                               "circleDiameterMeters: 0.04\n"),
                       "they must not touch"));
  EXPECT_TRUE(Contains(ErrorOf("target_type: checkerboard\ntargetCols: 7\ntargetRows: 6\nrowSpacingMeters: 0.03\n"
                               "colSpacingMeters: 0.03\ntagSize: 1\n"),
                       "tagSize: unknown key"));
  EXPECT_TRUE(Contains(ErrorOf("target_finder:\n  type: ModifiedCircleGridTargetFinder\n  rows: 10\n"),
                       "halcon_circles"));
  EXPECT_TRUE(Contains(ErrorOf("target_finder:\n  type: CharucoGridTargetFinder\n  rows: 7\n  cols: 5\n"
                               "  chessboard_dim: 0.03\n  aruco_marker_dim: 0.02\n  dictionary: 99\n"),
                       "dictionary: expected an OpenCV ArUco dictionary"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"pattern": "charuco", "board_width": 40, "board_height": 40, "square_size": 0.01,
                                   "marker_size": 0.005, "dictionary": "DICT_4X4_50"})"),
                       "expected a dictionary with at least 800 markers"));
  EXPECT_TRUE(Contains(ErrorOf(R"({"pattern": "hexagons"})"), "pattern: expected chessboard, charuco"));
  EXPECT_TRUE(Contains(ErrorOf("{ not json"), "not valid YAML/JSON"));
  EXPECT_TRUE(Contains(ErrorOf("just a line"), "expected a map"));
  EXPECT_TRUE(Contains(ErrorOf("name: x\n"), "expected target_type (Kalibr), pattern (OpenCV) or target_finder"));
}

// A pinhole view of the board from its printed side (z_w < 0): the camera
// `distance` from the board point `aim_w`, tilted about x_w, rolled about
// its axis [rad].
Rigid3d LookAt(const Eigen::Vector3d& aim_w, double distance, double tilt, double roll) {
  Rigid3d T = RotationZ(roll) * RotationX(tilt);
  T.translation = Eigen::Vector3d(0.0, 0.0, distance) - T.rotation * aim_w;
  return T;
}

Eigen::Vector3d Centre(const PointTarget& board) {
  const Eigen::Vector4d e = board.PlateExtent();
  return Eigen::Vector3d(0.5 * (e[0] + e[1]), 0.5 * (e[2] + e[3]), 0.0);
}

struct ViewErrors {
  bool found = false;
  std::string message;
  int points = 0;
  int wrong_ids = 0;  // farther than 1 px from their truth
  double rms_px = 0.0;
};

// Renders the board (1280 x 1024, f = 1600 px), detects it and compares every
// point with its projected truth; circle centres after removing their bias.
ViewErrors RenderAndDetect(const PointTarget& board, const Rigid3d& T_s_w) {
  const std::vector<double> k = {1600.0, 639.5, 511.5};
  HomographyRenderOptions options;
  options.width = 1280;
  options.height = 1024;
  const GrayImage image = RenderThroughHomography(board, PinholeHomography(k[0], k[1], k[2], T_s_w), options);
  const Detection d = board.Detect(image);
  ViewErrors e;
  e.found = d.found;
  e.message = d.message;
  const PinholeSensor sensor;
  double sum = 0.0;
  for (const ImagePoint& p : d.points) {
    const ControlPoint& cp = board.ControlPoints().at(p.id);
    Eigen::Vector2d truth;
    EXPECT_TRUE(sensor.Project(k.data(), T_s_w * cp.p_w, &truth, nullptr, nullptr));
    if (cp.radius > 0.0) truth += *CircleCentreBias(sensor, k.data(), T_s_w, cp);
    const double error = (p.p_i - truth).norm();
    if (error > 1.0) ++e.wrong_ids;
    else sum += error * error;
    ++e.points;
  }
  e.rms_px = e.points > e.wrong_ids ? std::sqrt(sum / (e.points - e.wrong_ids)) : 0.0;
  return e;
}

void ExpectIdentified(const std::string& definition, double distance, double max_rms_px) {
  std::string error;
  const auto board = CreateBoard(definition, &error);
  ASSERT_TRUE(board) << error;
  // Rolls all round the optical axis: OpenCV's order starts anywhere, the
  // ids must not (boards whose print is not symmetric).
  for (const double roll_deg : {0.0, 100.0, 190.0, 280.0}) {
    for (const double tilt_deg : {0.0, 40.0}) {
      const ViewErrors e = RenderAndDetect(*board, LookAt(Centre(*board), distance, tilt_deg * M_PI / 180.0,
                                                          roll_deg * M_PI / 180.0));
      ASSERT_TRUE(e.found) << "roll " << roll_deg << " tilt " << tilt_deg << ": " << e.message;
      EXPECT_EQ(e.points, static_cast<int>(board->ControlPoints().size())) << e.message;
      EXPECT_EQ(e.wrong_ids, 0) << "roll " << roll_deg << " tilt " << tilt_deg;
      EXPECT_LT(e.rms_px, max_rms_px) << "roll " << roll_deg << " tilt " << tilt_deg;
      std::printf("roll %5.0f tilt %4.0f: %3d points, RMS %.4f px  (%s)\n", roll_deg, tilt_deg, e.points, e.rms_px,
                  e.message.c_str());
    }
  }
}

TEST(OpenCvBoardsDetect, ChessboardIdsAtAnyRoll) { ExpectIdentified(ReadShareTarget("checkerboard_7x6.yaml"), 0.5, 0.08); }

TEST(OpenCvBoardsDetect, CharucoIdsAtAnyRoll) { ExpectIdentified(ReadShareTarget("charuco_5x7.yaml"), 0.55, 0.08); }

TEST(OpenCvBoardsDetect, AsymmetricCircleGridIdsAtAnyRoll) {
  ExpectIdentified(ReadShareTarget("acircles_4x11.json"), 0.55, 0.08);
}

TEST(OpenCvBoardsDetect, LightCirclesOnADarkPlate) {
  std::string text = ReadShareTarget("circlegrid_7x6.yaml") + "polarity: light\n";
  std::string error;
  const auto light = CreateBoard(text, &error);
  ASSERT_TRUE(light) << error;
  const ViewErrors e = RenderAndDetect(*light, LookAt(Centre(*light), 0.5, 0.5, 0.2));
  ASSERT_TRUE(e.found) << e.message;
  EXPECT_EQ(e.points, 42);
  EXPECT_EQ(e.wrong_ids, 0);
  EXPECT_LT(e.rms_px, 0.08);
  // "either" finds the light circles too; "dark" does not.
  const auto either = CreateBoard(ReadShareTarget("circlegrid_7x6.yaml"), &error);
  const GrayImage image = RenderThroughHomography(
      *light, PinholeHomography(1600.0, 639.5, 511.5, LookAt(Centre(*light), 0.5, 0.5, 0.2)), HomographyRenderOptions{1280, 1024});
  EXPECT_TRUE(either->Detect(image).found);
  const auto dark = CreateBoard(ReadShareTarget("circlegrid_7x6.yaml") + "polarity: dark\n", &error);
  const Detection not_found = dark->Detect(image);
  EXPECT_FALSE(not_found.found);
  EXPECT_TRUE(Contains(not_found.message, "dark circles")) << not_found.message;
}

TEST(OpenCvBoardsDetect, SymmetricGridTakesTheRightPointingAxis) {
  std::string error;
  const auto board = CreateBoard(ReadShareTarget("circlegrid_7x6.yaml"), &error);
  ASSERT_TRUE(board) << error;
  // Within +-90 deg of roll the ids are the true ones; the message says why.
  // Far away at 60 deg tilt (circles 14 px across, 7 px high) OpenCV's order
  // of the points can be no grid order: then the grid is refused, never
  // given wrong ids.
  int refused = 0;
  for (const double roll_deg : {-60.0, 0.0, 17.0, 60.0}) {
    for (const double tilt_deg : {35.0, -60.0, 60.0}) {
      for (const double distance : {0.5, 1.7}) {
        const ViewErrors e = RenderAndDetect(*board, LookAt(Centre(*board), distance, tilt_deg * M_PI / 180.0,
                                                            roll_deg * M_PI / 180.0));
        const bool hard = distance > 1.0 && std::abs(tilt_deg) > 45.0;
        EXPECT_EQ(e.wrong_ids, 0) << "roll " << roll_deg << " tilt " << tilt_deg << " distance " << distance;
        if (!e.found) {
          EXPECT_TRUE(hard) << "roll " << roll_deg << " tilt " << tilt_deg << ": " << e.message;
          EXPECT_TRUE(Contains(e.message, "fits no labelling")) << e.message;
          ++refused;
          continue;
        }
        EXPECT_TRUE(Contains(e.message, "symmetric")) << e.message;
      }
    }
  }
  std::printf("symmetric grid: %d of 24 views refused (far, 60 deg tilt)\n", refused);
}

TEST(OpenCvBoardsDetect, NoBoardInTheImageIsAMessage) {
  GrayImage blank;
  blank.width = 320;
  blank.height = 240;
  blank.pixels.assign(320 * 240, 128);
  for (const char* name : {"checkerboard_7x6.yaml", "charuco_5x7.yaml", "circlegrid_7x6.yaml", "acircles_4x11.json"}) {
    std::string error;
    const auto board = CreateBoard(ReadShareTarget(name), &error);
    ASSERT_TRUE(board) << error;
    const Detection d = board->Detect(blank);
    EXPECT_FALSE(d.found) << name;
    EXPECT_FALSE(d.message.empty()) << name;
    EXPECT_TRUE(d.points.empty()) << name;
    EXPECT_FALSE(board->Detect(GrayImage()).found) << name;
  }
}

TEST(OpenCvBoardsDetect, PartialCharucoBoardGivesTheCornersInView) {
  std::string error;
  const auto board = CreateBoard(ReadShareTarget("charuco_5x7.yaml"), &error);
  ASSERT_TRUE(board) << error;
  // Aimed at the first column of squares, close: part of the board is out of view.
  const Eigen::Vector3d aim(0.04, 0.06, 0.0);
  const ViewErrors e = RenderAndDetect(*board, LookAt(aim, 0.3, 0.2, 0.1));
  ASSERT_TRUE(e.found) << e.message;
  EXPECT_GT(e.points, 4);
  EXPECT_LT(e.points, 24);
  EXPECT_EQ(e.wrong_ids, 0);
  EXPECT_LT(e.rms_px, 0.08);
}

}  // namespace
}  // namespace robocal
