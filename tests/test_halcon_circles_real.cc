// The halcon_circles rect grid on the 15 real images of ROS-Industrial's
// 10 x 10 set (tests/data/ros-industrial-10x10; issue 23 item 6: OpenCV's
// findCirclesGrid finds the grid in all 15, so must robocal, image 3 with its
// origin dot at the image border included). Each identification is checked
// against OpenCV's centres (every identified dot has one within 0.5 px) and
// against one homography through the plate positions of its ids.
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "halcon_circles_test_util.h"
#include "test_paths.h"

namespace robocal {
namespace {

GrayImage ToGrayImage(const cv::Mat& gray) {
  GrayImage image;
  image.width = gray.cols;
  image.height = gray.rows;
  image.pixels.assign(gray.data, gray.data + gray.total());
  return image;
}

TEST(HalconCirclesReal, AllFifteenImagesOfTheRosIndustrialSet) {
  const auto target = circle_test::LoadTarget("ros_circle_grid_10x10.json");
  ASSERT_TRUE(target);
  int identified = 0;
  for (int k = 0; k < 15; ++k) {
    const std::string file =
        std::string(robocal::test_paths::DataDir()) + "/ros-industrial-10x10/" + std::to_string(k) + ".png";
    if (!std::filesystem::exists(file)) GTEST_SKIP() << "real image set absent: " << file;
    const cv::Mat gray = cv::imread(file, cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(gray.empty()) << file;
    const Detection d = target->Detect(ToGrayImage(gray));
    std::printf("image %2d: %s, %zu dots: %s\n", k, d.found ? "found" : "NOT found", d.points.size(),
                d.message.c_str());
    EXPECT_TRUE(d.found) << file << ": " << d.message;
    if (!d.found) continue;
    ++identified;
    EXPECT_GE(d.points.size(), 80u) << file;  // image 11: 85, its right column is below the 5 px mark minimum
    // One homography from the plate (ids) to the image.
    std::vector<cv::Point2f> plate, image;
    for (const ImagePoint& p : d.points) {
      const Eigen::Vector3d& w = target->ControlPoints()[p.id].p_w;
      plate.emplace_back(static_cast<float>(w.x()), static_cast<float>(w.y()));
      image.emplace_back(static_cast<float>(p.p_i.x()), static_cast<float>(p.p_i.y()));
    }
    const cv::Mat H = cv::findHomography(plate, image, 0);
    ASSERT_FALSE(H.empty()) << file;
    std::vector<cv::Point2f> predicted;
    cv::perspectiveTransform(plate, predicted, H);
    double sum = 0.0;
    for (size_t i = 0; i < image.size(); ++i) sum += cv::norm(predicted[i] - image[i]) * cv::norm(predicted[i] - image[i]);
    EXPECT_LT(std::sqrt(sum / image.size()), 1.0) << file << ": ids inconsistent with the plate";
    // OpenCV's centres (region centroids) beside ours.
    std::vector<cv::Point2f> opencv;
    if (cv::findCirclesGrid(gray, cv::Size(10, 10), opencv, cv::CALIB_CB_SYMMETRIC_GRID)) {
      int near = 0;
      for (const cv::Point2f& p : image) {
        for (const cv::Point2f& q : opencv) near += cv::norm(p - q) < 0.5 ? 1 : 0;
      }
      EXPECT_EQ(near, static_cast<int>(image.size())) << file;
    }
  }
  EXPECT_EQ(identified, 15);
}

}  // namespace
}  // namespace robocal
