// Circle-grid detection (board_detection.h).
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "board_detection.h"
#include "grid_ids.h"

namespace robocal::opencv_boards {
namespace {

// findCirclesGrid on `image` as plain OpenCV calls it (its default blob
// detector), then with clustering, then both again with the blob detector
// open to every blob size from 8 px^2 to a quarter of the image (the default
// drops blobs above 5000 px^2, i.e. circles above 80 px); the first result
// whose order labels the board (grid_ids.h) is taken.
std::vector<ImagePoint> FindGrid(const BoardLayout& layout, const cv::Mat& image, const cv::Mat& gray,
                                 std::string* note, std::string* error) {
  const BoardDefinition& def = layout.Definition();
  const cv::Size size(def.cols, def.rows);
  const int kind = def.type == BoardType::kSymmetricCircles ? cv::CALIB_CB_SYMMETRIC_GRID
                                                            : cv::CALIB_CB_ASYMMETRIC_GRID;
  cv::SimpleBlobDetector::Params open;
  open.minArea = 8.0f;
  open.maxArea = 0.25f * static_cast<float>(image.total());
  for (const cv::Ptr<cv::FeatureDetector>& blobs :
       {cv::Ptr<cv::FeatureDetector>(cv::SimpleBlobDetector::create()),
        cv::Ptr<cv::FeatureDetector>(cv::SimpleBlobDetector::create(open))}) {
    for (const int flags : {kind, kind | cv::CALIB_CB_CLUSTERING}) {
      std::vector<cv::Point2f> centres;
      if (!cv::findCirclesGrid(image, size, centres, flags, blobs)) continue;
      std::vector<ImagePoint> points = AssignGridIds(layout, centres, gray, note, error);
      if (!points.empty()) return points;
    }
  }
  return {};
}

}  // namespace

Detection DetectCircleGrid(const BoardLayout& layout, const cv::Mat& gray) {
  const BoardDefinition& def = layout.Definition();
  Detection detection;
  // The blob detector looks for dark blobs; light circles are dark in the
  // inverted image, at the same centres.
  std::string note, error;
  if (def.polarity != Polarity::kLight) detection.points = FindGrid(layout, gray, gray, &note, &error);
  if (detection.points.empty() && def.polarity != Polarity::kDark) {
    cv::Mat inverted;
    cv::bitwise_not(gray, inverted);
    detection.points = FindGrid(layout, inverted, gray, &note, &error);
  }
  if (detection.points.empty()) {
    const char* polarity = def.polarity == Polarity::kDark ? "dark " : def.polarity == Polarity::kLight ? "light " : "";
    detection.message = "no " + std::to_string(def.cols) + " x " + std::to_string(def.rows) + " " +
                        (def.type == BoardType::kSymmetricCircles ? "symmetric" : "asymmetric") + " grid of " +
                        polarity + "circles found by findCirclesGrid" +
                        (error.empty() ? "; the whole grid must be in view" : ": " + error);
    return detection;
  }
  detection.found = true;
  detection.message = std::to_string(detection.points.size()) + " circles" + (note.empty() ? "" : "; " + note);
  return detection;
}

}  // namespace robocal::opencv_boards
