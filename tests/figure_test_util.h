// Test helpers for rendered figures: count the pixels of a PNG read by
// cv::imread (BGR, 8 bit) that have a given colour.
#pragma once

#include <array>
#include <cstdlib>
#include <functional>

#include <opencv2/core.hpp>

namespace robocal::figure_test {

// Pixels of `image` (CV_8UC3, BGR) for which `match(r, g, b)` holds.
inline int CountPixels(const cv::Mat& image, const std::function<bool(int, int, int)>& match) {
  int count = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b bgr = image.at<cv::Vec3b>(y, x);
      count += match(bgr[2], bgr[1], bgr[0]) ? 1 : 0;
    }
  }
  return count;
}

// Pixels whose colour is within `tolerance` of (r, g, b) in every channel.
inline int CountColour(const cv::Mat& image, int r, int g, int b, int tolerance) {
  return CountPixels(image, [&](int pr, int pg, int pb) {
    return std::abs(pr - r) <= tolerance && std::abs(pg - g) <= tolerance &&
           std::abs(pb - b) <= tolerance;
  });
}

// The same for a colour of the report's palette (app/report/colours.h `Rgb`).
inline int CountColour(const cv::Mat& image, const std::array<unsigned char, 3>& rgb, int tolerance) {
  return CountColour(image, rgb[0], rgb[1], rgb[2], tolerance);
}

}  // namespace robocal::figure_test
