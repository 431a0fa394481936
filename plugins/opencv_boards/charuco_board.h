// OpenCV's CharucoBoard for a definition: the one place that builds it, for
// the layout (geometry, marker bits) and the detector (board_layout.h,
// charuco_detection.cc).
#pragma once

#include <opencv2/aruco/charuco.hpp>

#include "board_definition.h"

namespace robocal::opencv_boards {

inline cv::Ptr<cv::aruco::CharucoBoard> MakeCharucoBoard(const BoardDefinition& def) {
  return cv::aruco::CharucoBoard::create(def.cols, def.rows, static_cast<float>(def.pitch_x),
                                         static_cast<float>(def.marker_size),
                                         cv::aruco::getPredefinedDictionary(def.dictionary));
}

}  // namespace robocal::opencv_boards
