// Chessboard detection (board_detection.h).
#include <algorithm>

#include <opencv2/calib3d.hpp>

#include "board_detection.h"
#include "corner_refinement.h"
#include "grid_ids.h"

namespace robocal::opencv_boards {

Detection DetectChessboard(const BoardLayout& layout, const cv::Mat& gray) {
  const BoardDefinition& def = layout.Definition();
  Detection detection;
  std::vector<cv::Point2f> corners;
  const int flags = cv::CALIB_CB_NORMALIZE_IMAGE;  // the default search; cornerSubPix below refines
  if (!cv::findChessboardCornersSB(gray, cv::Size(def.cols, def.rows), corners, flags)) {
    detection.message = "no " + std::to_string(def.cols) + " x " + std::to_string(def.rows) +
                        " chessboard (inner corners) found by findChessboardCornersSB; the whole board must be "
                        "in view";
    return detection;
  }
  // cornerSubPix on each X-junction, to 0.001 px, in a window of half-size
  // 0.45 x the distance to the nearest other corner (2-30 px): as large as
  // the four squares around the corner allow (more pixels, less noise),
  // never reaching the next corner.
  const std::vector<cv::Point2f> found = corners;
  for (size_t k = 0; k < corners.size(); ++k) {
    const int half = std::clamp(static_cast<int>(0.45 * NearestOtherDistance(found, k)), 2, 30);
    corners[k] = RefineCorner(gray, found[k], half);
  }
  std::string note, error;
  detection.points = AssignGridIds(layout, corners, gray, &note, &error);
  if (detection.points.empty()) {
    detection.message = "chessboard found but not identified: " + error;
    return detection;
  }
  detection.found = true;
  detection.message = std::to_string(detection.points.size()) + " corners" + (note.empty() ? "" : "; " + note);
  return detection;
}

}  // namespace robocal::opencv_boards
