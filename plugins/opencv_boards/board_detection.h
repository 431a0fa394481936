// Detection of the OpenCV-style boards in a grey image, one function per
// kind (docs/targets-opencv.md "Detection"). Each returns found = false with
// a message when the board is not in the image; points carry board ids
// (board_layout.h), sorted by id.
#pragma once

#include <opencv2/core.hpp>

#include "board_layout.h"
#include "robocal/target_model.h"

namespace robocal::opencv_boards {

// cv::findChessboardCornersSB (normalised image; its sub-pixel corners),
// each corner refined by cornerSubPix to 0.001 px; the whole board in view;
// ids by grid_ids.h.
Detection DetectChessboard(const BoardLayout& layout, const cv::Mat& gray);

// cv::aruco markers (detectMarkers, refineDetectedMarkers against the board),
// ChArUco corners by interpolateCornersCharuco, refined again by
// cornerSubPix to 0.001 px in a window clear of the markers;
// partial boards give the corners they show, with OpenCV's ids.
Detection DetectCharuco(const BoardLayout& layout, const cv::Mat& gray);

// cv::findCirclesGrid (symmetric or asymmetric) as plain OpenCV calls it,
// then with clustering, then with a blob detector open to every blob size;
// dark circles, light ones (in the inverted image) or either (polarity).
// Centres are blob centres; their perspective bias is removed by the host
// (circle_bias.h) from the radius in the control points.
Detection DetectCircleGrid(const BoardLayout& layout, const cv::Mat& gray);

}  // namespace robocal::opencv_boards
