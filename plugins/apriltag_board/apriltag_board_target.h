// The apriltag_board target: an AprilGrid of tag36h11 tags, detected with
// libapriltag (two passes), refined by edge fits and checked against the
// board's geometry (docs/targets-apriltag.md).
#pragma once

#include <array>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "aprilgrid_layout.h"
#include "robocal/target_model.h"

struct apriltag_detector;
struct apriltag_family;

namespace robocal::apriltag_board {

class AprilTagBoardTarget : public PointTarget {
 public:
  explicit AprilTagBoardTarget(const AprilGridDefinition& definition);
  ~AprilTagBoardTarget() override;

  std::string Name() const override { return "apriltag_board"; }
  const std::vector<ControlPoint>& ControlPoints() const override { return layout_.ControlPoints(); }
  Eigen::Vector4d PlateExtent() const override { return layout_.PlateExtent(); }
  double Reflectance(double x, double y) const override { return layout_.Reflectance(x, y); }
  // Kalibr's frame: z_w points out of the printed side.
  int PrintedSide() const override { return +1; }

  // Thread-safe: concurrent calls use separate libapriltag detectors.
  Detection Detect(const GrayImage& image) const override;

  const AprilGridLayout& Layout() const { return layout_; }

 private:
  // A libapriltag detector with its own tag36h11 family (the family's decode
  // table belongs to one detector).
  struct Detector {
    apriltag_detector* detector = nullptr;
    apriltag_family* family = nullptr;
  };
  Detector* AcquireDetector() const;
  // A tag decoded by libapriltag: board index and corners (board order) in
  // the pixels of the original image.
  struct Candidate {
    int board_index = -1;
    std::array<Eigen::Vector2d, 4> corners;
  };
  // libapriltag on the 3 x 3-dilated image, upsampled by `upsampling` first
  // when > 1; ids not on the board counted in *foreign.
  std::vector<Candidate> DecodeTags(const GrayImage& image, int upsampling, int* foreign) const;
  // True when no tag was found, or the homography of the tags found puts a
  // board tag that was not found wholly inside the image.
  bool MissesVisibleTags(const GrayImage& image, const std::map<int, std::array<Eigen::Vector2d, 4>>& tags) const;
  void ReleaseDetector(Detector* detector) const;

  AprilGridLayout layout_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<Detector>> all_detectors_;
  mutable std::vector<Detector*> idle_detectors_;
};

}  // namespace robocal::apriltag_board
