// ChArUco detection (board_detection.h).
#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/aruco/charuco.hpp>

#include "board_detection.h"
#include "charuco_board.h"
#include "corner_refinement.h"

namespace robocal::opencv_boards {

Detection DetectCharuco(const BoardLayout& layout, const cv::Mat& gray) {
  const BoardDefinition& def = layout.Definition();
  const cv::Ptr<cv::aruco::CharucoBoard> board = MakeCharucoBoard(def);
  Detection detection;
  std::vector<std::vector<cv::Point2f>> markers, rejected;
  std::vector<int> marker_ids;
  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  cv::aruco::detectMarkers(gray, board->dictionary, markers, marker_ids, parameters, rejected);
  if (marker_ids.empty()) {
    detection.message = "no ArUco marker of the board's dictionary found";
    return detection;
  }
  // Markers missed at first, found again where the board predicts them.
  cv::aruco::refineDetectedMarkers(gray, board, markers, marker_ids, rejected);
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  if (cv::aruco::interpolateCornersCharuco(markers, marker_ids, gray, board, corners, ids) < 4) {
    detection.message = std::to_string(marker_ids.size()) + " markers but fewer than 4 ChArUco corners found";
    return detection;
  }
  // Refined once more, to 0.001 px (interpolateCornersCharuco stops at
  // 0.1 px), each in a window that stays clear of the markers: half-size
  // 0.55 x the distance to the nearest marker corner (a marker edge is at
  // (square - marker) / 2 along x and y, its corner sqrt(2) times that).
  for (size_t k = 0; k < corners.size(); ++k) {
    double nearest = 1e300;
    for (const std::vector<cv::Point2f>& marker : markers) {
      for (const cv::Point2f& q : marker) nearest = std::min(nearest, cv::norm(q - corners[k]));
    }
    const int half = std::clamp(static_cast<int>(0.55 * nearest), 2, 12);
    const cv::Point2f refined = RefineCorner(gray, corners[k], half);
    // A corner that moved by more than 1.5 px (interpolateCornersCharuco's
    // are within ~0.7 px) was pulled away by noise or a marker: dropped.
    if (cv::norm(refined - corners[k]) > 1.5) ids[k] = -1;
    corners[k] = refined;
  }
  std::vector<size_t> order(ids.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ids[a] < ids[b]; });
  for (const size_t k : order) {
    if (ids[k] >= 0) detection.points.push_back({ids[k], Eigen::Vector2d(corners[k].x, corners[k].y)});
  }
  if (detection.points.size() < 4) {
    detection.points.clear();
    detection.message = std::to_string(marker_ids.size()) + " markers but fewer than 4 ChArUco corners found";
    return detection;
  }
  detection.found = true;
  detection.message = std::to_string(detection.points.size()) + " of " + std::to_string(def.NumPoints()) + " ChArUco corners (" +
                      std::to_string(marker_ids.size()) + " markers)";
  return detection;
}

}  // namespace robocal::opencv_boards
