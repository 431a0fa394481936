// The opencv_boards target plugin (docs/targets-opencv.md): chessboards,
// ChArUco boards and OpenCV's circle grids, defined in Kalibr, ROS-Industrial
// or OpenCV terms and found with OpenCV's own detectors.
#include <memory>
#include <string>

#include "board_detection.h"
#include "board_layout.h"
#include "robocal/plugin_abi.h"

namespace robocal::opencv_boards {
namespace {

class OpenCvBoardTarget : public PointTarget {
 public:
  explicit OpenCvBoardTarget(const BoardDefinition& definition) : layout_(definition) {}

  std::string Name() const override { return "opencv_boards"; }
  const std::vector<ControlPoint>& ControlPoints() const override { return layout_.ControlPoints(); }
  Eigen::Vector4d PlateExtent() const override { return layout_.PlateExtent(); }
  double Reflectance(double x, double y) const override { return layout_.Reflectance(x, y); }
  int PrintedSide() const override { return -1; }  // OpenCV's object frame: z_w into the print

  Detection Detect(const GrayImage& image) const override {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
      Detection detection;
      detection.message = "empty or malformed image";
      return detection;
    }
    const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
    switch (layout_.Definition().type) {
      case BoardType::kChessboard: return DetectChessboard(layout_, gray);
      case BoardType::kCharuco: return DetectCharuco(layout_, gray);
      default: return DetectCircleGrid(layout_, gray);
    }
  }

 private:
  BoardLayout layout_;
};

TargetModel* Create(const std::string& config, const std::string& base_dir, std::string* error) {
  (void)base_dir;
  StatusOr<BoardDefinition> definition = ParseBoardDefinition(config, "opencv_boards definition");
  if (!definition.ok()) {
    *error = definition.message();
    return nullptr;
  }
  return new OpenCvBoardTarget(*definition);
}

}  // namespace
}  // namespace robocal::opencv_boards

ROBOCAL_DEFINE_TARGET_PLUGIN("opencv_boards", "1.0.0",
                             "chessboards, ChArUco boards, symmetric and asymmetric circle grids "
                             "(Kalibr, ROS-Industrial, OpenCV definitions; OpenCV detectors)",
                             &robocal::opencv_boards::Create)
