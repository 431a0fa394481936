// Detection of an AprilGrid: libapriltag finds and decodes the tags, the
// board keeps the tags whose ids it owns, and the corners are refined by edge
// fits (tag_corner_refinement.h).
#include "apriltag_board_target.h"

#include <algorithm>
#include <map>
#include <sstream>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "tag_corner_refinement.h"

namespace robocal::apriltag_board {
namespace {

// Decodes with more corrected bits are rejected (false positives grow fast).
constexpr int kMaxHamming = 1;

// 3 x 3 grey-level dilation (maximum filter). An AprilGrid's corner squares
// touch the tags' black squares diagonally; after thresholding, a 4-connected
// black bridge there merges tags and squares into one component whose outline
// is no quad, and libapriltag misses the tag. Shrinking black by one pixel
// opens these contacts; the corners are refined on the original image.
std::vector<std::uint8_t> Dilate3x3(const GrayImage& image) {
  const int w = image.width, h = image.height;
  std::vector<std::uint8_t> rows(image.pixels.size()), out(image.pixels.size());
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* in = &image.pixels[static_cast<size_t>(y) * w];
    std::uint8_t* r = &rows[static_cast<size_t>(y) * w];
    for (int x = 0; x < w; ++x)
      r[x] = std::max({in[std::max(x - 1, 0)], in[x], in[std::min(x + 1, w - 1)]});
  }
  for (int y = 0; y < h; ++y) {
    const std::uint8_t* up = &rows[static_cast<size_t>(std::max(y - 1, 0)) * w];
    const std::uint8_t* mid = &rows[static_cast<size_t>(y) * w];
    const std::uint8_t* down = &rows[static_cast<size_t>(std::min(y + 1, h - 1)) * w];
    std::uint8_t* o = &out[static_cast<size_t>(y) * w];
    for (int x = 0; x < w; ++x) o[x] = std::max({up[x], mid[x], down[x]});
  }
  return out;
}

}  // namespace

AprilTagBoardTarget::AprilTagBoardTarget(const AprilGridDefinition& definition)
    : layout_(definition) {}

AprilTagBoardTarget::~AprilTagBoardTarget() {
  for (auto& d : all_detectors_) {
    apriltag_detector_destroy(d->detector);
    tag36h11_destroy(d->family);
  }
}

AprilTagBoardTarget::Detector* AprilTagBoardTarget::AcquireDetector() const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!idle_detectors_.empty()) {
    Detector* d = idle_detectors_.back();
    idle_detectors_.pop_back();
    return d;
  }
  auto d = std::make_unique<Detector>();
  d->family = tag36h11_create();
  d->detector = apriltag_detector_create();
  apriltag_detector_add_family_bits(d->detector, d->family, kMaxHamming);
  d->detector->nthreads = 1;  // parallelism is per image, in the caller
  d->detector->quad_decimate = static_cast<float>(layout_.Definition().quad_decimate);
  d->detector->quad_sigma = 0.0f;
  d->detector->refine_edges = true;
  all_detectors_.push_back(std::move(d));
  return all_detectors_.back().get();
}

void AprilTagBoardTarget::ReleaseDetector(Detector* detector) const {
  std::lock_guard<std::mutex> lock(mutex_);
  idle_detectors_.push_back(detector);
}

Detection AprilTagBoardTarget::Detect(const GrayImage& image) const {
  Detection result;
  if (image.width < 8 || image.height < 8 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
    result.message = "image is empty or inconsistent";
    return result;
  }
  std::vector<std::uint8_t> opened = Dilate3x3(image);
  image_u8_t im{image.width, image.height, image.width, opened.data()};
  Detector* detector = AcquireDetector();
  zarray_t* detections = apriltag_detector_detect(detector->detector, &im);
  ReleaseDetector(detector);

  // Board index -> libapriltag corners; ids seen twice are ambiguous.
  std::map<int, std::array<Eigen::Vector2d, 4>> tags;
  std::map<int, int> seen;
  int foreign = 0;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    const int k = layout_.BoardIndex(det->id);
    if (k < 0 || det->hamming > kMaxHamming) {
      ++foreign;
      continue;
    }
    ++seen[k];
    // libapriltag's p[0..3] wrap counter-clockwise in the image starting at
    // the tag's bottom-left: exactly the board corners 0..3 (aprilgrid_layout.h).
    std::array<Eigen::Vector2d, 4> corners;
    for (int c = 0; c < 4; ++c) corners[c] = Eigen::Vector2d(det->p[c][0], det->p[c][1]);
    tags[k] = corners;
  }
  apriltag_detections_destroy(detections);

  CornerRefinementOptions refinement;
  refinement.cells_across = layout_.CellsAcross();
  refinement.gap_cells = layout_.Definition().tag_spacing * layout_.CellsAcross();
  int ambiguous = 0, unrefined = 0;
  for (const auto& [k, corners] : tags) {
    if (seen[k] > 1) {
      ++ambiguous;
      continue;
    }
    const auto refined = RefineTagCorners(image, corners, refinement);
    if (!refined) {
      ++unrefined;
      continue;
    }
    const int tag_id = k + layout_.Definition().code_offset;
    std::vector<Eigen::Vector2d> outline;
    for (int c = 0; c < 4; ++c) {
      result.points.push_back(ImagePoint{4 * tag_id + c, (*refined)[c]});
      outline.push_back((*refined)[c]);
    }
    result.outlines.push_back(outline);
    result.outline_ids.push_back(tag_id);
  }
  result.found = !result.points.empty();
  std::ostringstream m;
  if (result.found) {
    m << result.outlines.size() << " of " << layout_.Definition().NumTags() << " tags";
  } else {
    m << "no tag of the AprilGrid found";
  }
  if (foreign > 0) m << "; " << foreign << " tag(s) with ids not on this board ignored";
  if (ambiguous > 0) m << "; " << ambiguous << " id(s) seen twice dropped";
  if (unrefined > 0) m << "; " << unrefined << " tag(s) dropped: edges could not be fitted";
  result.message = m.str();
  return result;
}

}  // namespace robocal::apriltag_board
