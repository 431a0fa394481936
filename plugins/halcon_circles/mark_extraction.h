// Dark elliptical marks in a grey image, located to subpixel accuracy
// (docs/targets.md "Detection"):
//  1. local threshold (dark = below the box mean over ~1/6 of the image minus
//     an offset), contours of the dark regions and of their light holes;
//  2. shape check (a coarse ellipse fit to the boundary pixels);
//  3. subpixel edge points: along the normals of the current ellipse, the
//     grey profile (image smoothed with a Gaussian, sigma 0.6-1 px, bilinear) is
//     searched for the crossing of the mean of its inner and outer levels;
//  4. an ellipse fitted to the edge points (Fitzgibbon); steps 3-4 three
//     times (the third makes the centre independent of the threshold's
//     contour, e.g. of a crop of the image, to < 0.05 px).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "robocal/ellipse_fit.h"

namespace robocal::circles {

struct ImageMark {
  Ellipse ellipse;                          // from the subpixel edge points
  double area_px = 0.0;                     // of the dark region
  bool has_hole = false;                    // a light concentric hole inside
  std::vector<Eigen::Vector2d> edge_points; // subpixel, on the outer boundary
};

struct MarkExtractionOptions {
  double min_diameter_px = 5.0;
  // Marks larger than this fraction of the smaller image side are ignored.
  double max_diameter_fraction = 0.3;
  // Dark means below (local mean - max(offset, relative * local mean)).
  double threshold_offset = 8.0;
  double threshold_relative = 0.08;
  double min_contrast = 15.0;  // grey levels between mark and plate
};

// A dark region that touches the image border (within 2 px): a mark cut by
// the border, or anything else dark there. Never an observation (the centre
// of a cut ellipse is biased); the rect grid compares its area with the part
// of a predicted dot inside the image to recognise a cut origin dot
// (rect_grid_border.h).
struct BorderRegion {
  double area_px = 0.0;  // polygon through its boundary pixels, as ImageMark::area_px
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // of the dark pixels
  Eigen::Vector2d box_min = Eigen::Vector2d::Zero();   // bounding box of its pixels
  Eigen::Vector2d box_max = Eigen::Vector2d::Zero();
};

// Finds the marks in an 8-bit single-channel image; with `border_regions`,
// also the dark regions that touch the image border (at most 0.3 image sides
// across, like marks).
std::vector<ImageMark> ExtractMarks(const cv::Mat& gray, const MarkExtractionOptions& options,
                                    std::vector<BorderRegion>* border_regions = nullptr);

}  // namespace robocal::circles
