// Small image-point helpers shared by the detectors and grid_ids.cc.
#pragma once

#include <algorithm>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace robocal::opencv_boards {

// Distance [px] from points[k] to the nearest other point of `points`.
inline double NearestOtherDistance(const std::vector<cv::Point2f>& points, size_t k) {
  double nearest = 1e300;
  for (size_t m = 0; m < points.size(); ++m) {
    if (m != k) nearest = std::min(nearest, static_cast<double>(cv::norm(points[m] - points[k])));
  }
  return nearest;
}

// cv::cornerSubPix on one X-junction to 0.001 px (at most 50 iterations) in
// a square window of half-size `half` px.
inline cv::Point2f RefineCorner(const cv::Mat& gray, const cv::Point2f& corner, int half) {
  std::vector<cv::Point2f> one = {corner};
  cv::cornerSubPix(gray, one, cv::Size(half, half), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 0.001));
  return one[0];
}

}  // namespace robocal::opencv_boards
