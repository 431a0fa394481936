// Detection of an AprilGrid: libapriltag finds and decodes the tags (a
// second pass on the image upsampled 2x when tags the board should show are
// missing), the board keeps the tags whose ids it owns, the corners are
// refined by edge fits (tag_corner_refinement.h), and tags whose place
// contradicts their neighbours' are dropped (board_consistency.h).
#include "apriltag_board_target.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <Eigen/Dense>

#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>

#include "board_consistency.h"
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

// Bilinear upsampling by an integer factor n, pixel centres aligned:
// output pixel (X, Y) samples the input at ((X + 1/2) / n - 1/2, ...).
GrayImage UpsampleBilinear(const GrayImage& image, int n) {
  GrayImage out;
  out.width = image.width * n;
  out.height = image.height * n;
  out.pixels.resize(static_cast<size_t>(out.width) * out.height);
  const int w = image.width, h = image.height;
  for (int Y = 0; Y < out.height; ++Y) {
    const double y = std::clamp((Y + 0.5) / n - 0.5, 0.0, h - 1.0);
    const int y0 = std::min(static_cast<int>(y), h - 2 < 0 ? 0 : h - 2);
    const double fy = y - y0;
    const std::uint8_t* r0 = &image.pixels[static_cast<size_t>(y0) * w];
    const std::uint8_t* r1 = &image.pixels[static_cast<size_t>(std::min(y0 + 1, h - 1)) * w];
    std::uint8_t* o = &out.pixels[static_cast<size_t>(Y) * out.width];
    for (int X = 0; X < out.width; ++X) {
      const double x = std::clamp((X + 0.5) / n - 0.5, 0.0, w - 1.0);
      const int x0 = std::min(static_cast<int>(x), w - 2 < 0 ? 0 : w - 2);
      const int x1 = std::min(x0 + 1, w - 1);
      const double fx = x - x0;
      const double top = r0[x0] + fx * (r0[x1] - r0[x0]);
      const double bottom = r1[x0] + fx * (r1[x1] - r1[x0]);
      o[X] = static_cast<std::uint8_t>(std::lround(top + fy * (bottom - top)));
    }
  }
  return out;
}


// The quad with every edge line moved outward by `d` px (corners = the
// intersections of adjacent moved lines). libapriltag runs on the dilated
// image, where black squares are 1 px (in that image's pixels) smaller on
// every side: its quads sit inside the printed square by about that much.
std::array<Eigen::Vector2d, 4> GrowQuad(const std::array<Eigen::Vector2d, 4>& q, double d) {
  const Eigen::Vector2d centre = 0.25 * (q[0] + q[1] + q[2] + q[3]);
  std::array<Eigen::Vector2d, 4> point, dir;  // edge k: point + s dir, moved out
  for (int k = 0; k < 4; ++k) {
    dir[k] = (q[(k + 1) % 4] - q[k]).normalized();
    Eigen::Vector2d n(-dir[k].y(), dir[k].x());
    if (n.dot(q[k] - centre) < 0.0) n = -n;
    point[k] = q[k] + d * n;
  }
  std::array<Eigen::Vector2d, 4> grown = q;
  for (int k = 0; k < 4; ++k) {
    const int a = (k + 3) % 4;  // edge a ends at corner k, edge k starts there
    Eigen::Matrix2d A;
    A << dir[a], -dir[k];
    if (std::abs(A.determinant()) < 1e-6) continue;
    const Eigen::Vector2d st = A.inverse() * (point[k] - point[a]);
    grown[k] = point[a] + st(0) * dir[a];
  }
  return grown;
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

std::vector<AprilTagBoardTarget::Candidate> AprilTagBoardTarget::DecodeTags(const GrayImage& image,
                                                                           int upsampling, int* foreign) const {
  const GrayImage scaled = upsampling > 1 ? UpsampleBilinear(image, upsampling) : GrayImage();
  const GrayImage& source = upsampling > 1 ? scaled : image;
  std::vector<std::uint8_t> opened = Dilate3x3(source);
  image_u8_t im{source.width, source.height, source.width, opened.data()};
  Detector* detector = AcquireDetector();
  zarray_t* detections = apriltag_detector_detect(detector->detector, &im);
  ReleaseDetector(detector);
  std::vector<Candidate> candidates;
  for (int i = 0; i < zarray_size(detections); ++i) {
    apriltag_detection_t* det = nullptr;
    zarray_get(detections, i, &det);
    const int k = layout_.BoardIndex(det->id);
    if (k < 0 || det->hamming > kMaxHamming) {
      ++*foreign;
      continue;
    }
    // libapriltag's p[0..3] wrap counter-clockwise in the image starting at
    // the tag's bottom-left: exactly the board corners 0..3 (aprilgrid_layout.h).
    // Pixel centres: x = (x_up + 1/2) / n - 1/2 (both with centres at integers).
    Candidate c;
    c.board_index = k;
    for (int j = 0; j < 4; ++j) {
      c.corners[j] = (Eigen::Vector2d(det->p[j][0], det->p[j][1]) + Eigen::Vector2d::Constant(0.5)) / upsampling -
                     Eigen::Vector2d::Constant(0.5);
    }
    candidates.push_back(c);
  }
  apriltag_detections_destroy(detections);
  return candidates;
}

bool AprilTagBoardTarget::MissesVisibleTags(const GrayImage& image,
                                            const std::map<int, std::array<Eigen::Vector2d, 4>>& tags) const {
  if (tags.empty()) return true;
  // Least-squares homography through every corner found (DLT, board
  // coordinates normalised); the board tags it puts inside the image.
  std::vector<Eigen::Vector2d> xy, uv;
  for (const auto& [k, corners] : tags) {
    for (int c = 0; c < 4; ++c) {
      xy.push_back(layout_.TagCorner(k, c).head<2>());
      uv.push_back(corners[c]);
    }
  }
  Eigen::Matrix3d H;
  if (!FitHomography(xy, uv, &H)) return true;
  for (int k = 0; k < layout_.Definition().NumTags(); ++k) {
    if (tags.count(k)) continue;
    bool inside = true;
    for (int c = 0; c < 4 && inside; ++c) {
      const Eigen::Vector3d w = layout_.TagCorner(k, c);
      const Eigen::Vector3d q = H * Eigen::Vector3d(w.x(), w.y(), 1.0);
      const Eigen::Vector2d p = q.head<2>() / q.z();
      inside = q.z() > 0.0 && p.x() >= 3.0 && p.y() >= 3.0 && p.x() <= image.width - 4.0 && p.y() <= image.height - 4.0;
    }
    if (inside) return true;
  }
  return false;
}

Detection AprilTagBoardTarget::Detect(const GrayImage& image) const {
  Detection result;
  if (image.width < 8 || image.height < 8 ||
      image.pixels.size() != static_cast<size_t>(image.width) * image.height) {
    result.message = "image is empty or inconsistent";
    return result;
  }
  CornerRefinementOptions refinement;
  refinement.cells_across = layout_.CellsAcross();
  refinement.gap_cells = layout_.Definition().tag_spacing * layout_.CellsAcross();

  // Pass 1 on the image itself; pass 2 on the image upsampled 2x, for the
  // tags pass 1 left out (small tags, whose cells the dilation erodes), only
  // when the tags found let board tags inside the image unexplained.
  int foreign = 0, ambiguous = 0, unrefined = 0;
  std::map<int, std::array<Eigen::Vector2d, 4>> refined_tags;
  std::map<int, int> seen_in_pass;  // board index -> decodes in the pass that gave it
  for (const int upsampling : {1, 2}) {
    if (upsampling > 1 && !MissesVisibleTags(image, refined_tags)) break;
    int pass_foreign = 0;
    const std::vector<Candidate> candidates = DecodeTags(image, upsampling, &pass_foreign);
    foreign = std::max(foreign, pass_foreign);  // the same foreign tags, seen again
    std::map<int, int> seen;
    for (const Candidate& c : candidates) ++seen[c.board_index];
    for (const Candidate& c : candidates) {
      if (refined_tags.count(c.board_index) || seen_in_pass.count(c.board_index)) continue;
      if (seen[c.board_index] > 1) {
        ++ambiguous;
        seen_in_pass[c.board_index] = seen[c.board_index];
        continue;
      }
      seen_in_pass[c.board_index] = 1;
      const auto refined = RefineTagCorners(image, GrowQuad(c.corners, 1.0 / upsampling), refinement);
      if (!refined) {
        ++unrefined;
        continue;
      }
      refined_tags[c.board_index] = *refined;
    }
  }
  // Gross-error check: a tag whose place contradicts its neighbours' is dropped.
  const std::vector<int> contradicting = TagsContradictingTheBoard(layout_, refined_tags);
  for (const int k : contradicting) refined_tags.erase(k);

  for (const auto& [k, refined] : refined_tags) {
    const int tag_id = k + layout_.Definition().code_offset;
    std::vector<Eigen::Vector2d> outline;
    for (int c = 0; c < 4; ++c) {
      result.points.push_back(ImagePoint{4 * tag_id + c, refined[c]});
      outline.push_back(refined[c]);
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
  if (!contradicting.empty())
    m << "; " << contradicting.size() << " tag(s) dropped: place contradicts the board's other tags";
  result.message = m.str();
  return result;
}

}  // namespace robocal::apriltag_board
