// Circle-grid detection (board_detection.h).
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "board_detection.h"
#include "grid_ids.h"

namespace robocal::opencv_boards {
namespace {

// OpenCV's blob detector with its defaults except the size limits: any blob
// from 8 px^2 to a quarter of the image (the default drops blobs above
// 5000 px^2, i.e. circles above 80 px).
cv::Ptr<cv::FeatureDetector> Blobs(const cv::Mat& gray) {
  cv::SimpleBlobDetector::Params params;
  params.minArea = 8.0f;
  params.maxArea = 0.25f * static_cast<float>(gray.total());
  return cv::SimpleBlobDetector::create(params);
}

bool FindGrid(const BoardDefinition& def, const cv::Mat& image, std::vector<cv::Point2f>* centres) {
  const cv::Size size(def.cols, def.rows);
  const int kind = def.type == BoardType::kSymmetricCircles ? cv::CALIB_CB_SYMMETRIC_GRID
                                                            : cv::CALIB_CB_ASYMMETRIC_GRID;
  const cv::Ptr<cv::FeatureDetector> blobs = Blobs(image);
  return cv::findCirclesGrid(image, size, *centres, kind, blobs) ||
         cv::findCirclesGrid(image, size, *centres, kind | cv::CALIB_CB_CLUSTERING, blobs);
}

}  // namespace

Detection DetectCircleGrid(const BoardLayout& layout, const cv::Mat& gray) {
  const BoardDefinition& def = layout.Definition();
  Detection detection;
  std::vector<cv::Point2f> centres;
  // The blob detector looks for dark blobs; light circles are dark in the
  // inverted image, at the same centres.
  bool found = false;
  if (def.polarity != Polarity::kLight) found = FindGrid(def, gray, &centres);
  if (!found && def.polarity != Polarity::kDark) {
    cv::Mat inverted;
    cv::bitwise_not(gray, inverted);
    found = FindGrid(def, inverted, &centres);
  }
  if (!found) {
    const char* polarity = def.polarity == Polarity::kDark ? "dark " : def.polarity == Polarity::kLight ? "light " : "";
    detection.message = "no " + std::to_string(def.cols) + " x " + std::to_string(def.rows) + " " +
                        (def.type == BoardType::kSymmetricCircles ? "symmetric" : "asymmetric") + " grid of " +
                        polarity + "circles found by findCirclesGrid; the whole grid must be in view";
    return detection;
  }
  std::string note, error;
  detection.points = AssignGridIds(layout, centres, gray, &note, &error);
  if (detection.points.empty()) {
    detection.message = "circle grid found but not identified: " + error;
    return detection;
  }
  detection.found = true;
  detection.message = std::to_string(detection.points.size()) + " circles" + (note.empty() ? "" : "; " + note);
  return detection;
}

}  // namespace robocal::opencv_boards
