#include "mark_extraction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <opencv2/imgproc.hpp>

namespace robocal::circles {

namespace {

// Dark pixels (255) of the image against its local mean.
cv::Mat ThresholdDark(const cv::Mat& gray, const MarkExtractionOptions& options) {
  const int side = std::min(gray.cols, gray.rows);
  const int block = std::max(31, (side / 6) | 1);
  cv::Mat mean;
  cv::boxFilter(gray, mean, CV_16U, cv::Size(block, block), cv::Point(-1, -1), true,
                cv::BORDER_REPLICATE);
  // Threshold per local mean m (0..255): m - max(offset, relative * m).
  std::array<int, 256> threshold;
  for (int m = 0; m < 256; ++m) {
    threshold[m] = static_cast<int>(std::ceil(m - std::max(options.threshold_offset, options.threshold_relative * m)));
  }
  cv::Mat dark(gray.size(), CV_8U);
  for (int y = 0; y < gray.rows; ++y) {
    const std::uint8_t* g = gray.ptr<std::uint8_t>(y);
    const std::uint16_t* m = mean.ptr<std::uint16_t>(y);
    std::uint8_t* out = dark.ptr<std::uint8_t>(y);
    for (int x = 0; x < gray.cols; ++x) out[x] = g[x] < threshold[std::min<int>(m[x], 255)] ? 255 : 0;
  }
  return dark;
}

std::vector<Eigen::Vector2d> ToPoints(const std::vector<cv::Point>& contour) {
  std::vector<Eigen::Vector2d> points;
  points.reserve(contour.size());
  for (const cv::Point& p : contour) points.emplace_back(p.x, p.y);
  return points;
}

// Bilinear interpolation in a float image (x, y in the image's pixel frame).
float Bilinear(const cv::Mat& img, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const int xc = std::clamp(x0, 0, img.cols - 2), yc = std::clamp(y0, 0, img.rows - 2);
  const double fx = std::clamp(x - xc, 0.0, 1.0), fy = std::clamp(y - yc, 0.0, 1.0);
  const float* r0 = img.ptr<float>(yc);
  const float* r1 = img.ptr<float>(yc + 1);
  return static_cast<float>((1 - fy) * ((1 - fx) * r0[xc] + fx * r0[xc + 1]) +
                            fy * ((1 - fx) * r1[xc] + fx * r1[xc + 1]));
}

// One pass of steps 3-4: edge points along the normals of `ellipse` in the
// smoothed region `smooth` whose top-left pixel is `offset` in the image.
std::vector<Eigen::Vector2d> RefineEdges(const cv::Mat& smooth, const Eigen::Vector2d& offset,
                                         const Ellipse& ellipse, double inner_reach,
                                         double outer_reach, double min_contrast) {
  const double perimeter = M_PI * (3.0 * (ellipse.a + ellipse.b) -
                                   std::sqrt((3.0 * ellipse.a + ellipse.b) * (ellipse.a + 3.0 * ellipse.b)));
  const int n = std::clamp(static_cast<int>(std::lround(perimeter)), 24, 2000);
  constexpr double kStep = 0.25;
  const int inner_steps = std::max(2, static_cast<int>(inner_reach / kStep));
  const int outer_steps = std::max(2, static_cast<int>(outer_reach / kStep));
  const int level_samples = 3;  // samples at each end that give the two levels
  std::vector<float> profile(inner_steps + outer_steps + 1);
  std::vector<Eigen::Vector2d> edges;
  edges.reserve(n);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * M_PI * k / n;
    const Eigen::Vector2d p = ellipse.PointAt(t) - offset;
    const Eigen::Vector2d normal = ellipse.NormalAt(t);
    for (int i = -inner_steps; i <= outer_steps; ++i) {
      const Eigen::Vector2d q = p + (i * kStep) * normal;
      profile[i + inner_steps] = Bilinear(smooth, q.x(), q.y());
    }
    double dark = 0.0, light = 0.0;
    for (int i = 0; i < level_samples; ++i) {
      dark += profile[i];
      light += profile[profile.size() - 1 - i];
    }
    dark /= level_samples;
    light /= level_samples;
    if (light - dark < min_contrast) continue;
    const double level = 0.5 * (dark + light);
    // The crossing nearest to the current boundary (index inner_steps).
    double best = 1e9;
    for (size_t i = 0; i + 1 < profile.size(); ++i) {
      if (profile[i] < level && profile[i + 1] >= level) {
        const double s = (static_cast<double>(i) - inner_steps +
                          (level - profile[i]) / (profile[i + 1] - profile[i])) * kStep;
        if (std::abs(s) < std::abs(best)) best = s;
      }
    }
    if (std::abs(best) < 1e8) edges.push_back(ellipse.PointAt(t) + best * normal);
  }
  return edges;
}

}  // namespace

std::vector<ImageMark> ExtractMarks(const cv::Mat& gray, const MarkExtractionOptions& options,
                                    std::vector<BorderRegion>* border_regions) {
  CV_Assert(gray.type() == CV_8UC1);
  std::vector<ImageMark> marks;
  if (gray.cols < 8 || gray.rows < 8) return marks;
  cv::Mat dark = ThresholdDark(gray, options);
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(dark, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);

  const double min_area = M_PI / 4.0 * options.min_diameter_px * options.min_diameter_px;
  const double max_diameter = options.max_diameter_fraction * std::min(gray.cols, gray.rows);
  constexpr int kMargin = 9;  // smoothing kernel + profile reach + interpolation
  for (size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] >= 0) continue;  // a hole, handled with its parent
    const std::vector<cv::Point>& contour = contours[i];
    if (contour.size() < 8) continue;
    const cv::Rect box = cv::boundingRect(contour);
    if (box.x < 2 || box.y < 2 || box.x + box.width > gray.cols - 2 ||
        box.y + box.height > gray.rows - 2) {
      // Touches the image border: cut off, kept aside for the rect grid.
      if (border_regions != nullptr && std::max(box.width, box.height) <= max_diameter) {
        const cv::Moments m = cv::moments(contour);
        BorderRegion region;
        region.area_px = cv::contourArea(contour);
        region.centroid = m.m00 > 0.0 ? Eigen::Vector2d(m.m10 / m.m00, m.m01 / m.m00)
                                      : Eigen::Vector2d(box.x + 0.5 * (box.width - 1), box.y + 0.5 * (box.height - 1));
        region.box_min = Eigen::Vector2d(box.x, box.y);
        region.box_max = Eigen::Vector2d(box.x + box.width - 1, box.y + box.height - 1);
        border_regions->push_back(region);
      }
      continue;
    }
    if (std::max(box.width, box.height) > max_diameter) continue;
    const double area = cv::contourArea(contour);
    if (area < min_area) continue;
    std::optional<Ellipse> coarse = FitEllipse(ToPoints(contour));
    if (!coarse || coarse->b < 0.5 * options.min_diameter_px / 2.0 || coarse->a > 6.0 * coarse->b) {
      continue;
    }
    // Shape: the polygon through the boundary pixels must fill the ellipse
    // fitted to the same pixels.
    const double ellipse_area = M_PI * coarse->a * coarse->b;
    if (area / ellipse_area < 0.8 || area / ellipse_area > 1.2) continue;
    if (EllipseFitRms(*coarse, ToPoints(contour)) > 0.6 + 0.03 * coarse->b) continue;

    ImageMark mark;
    mark.area_px = area;
    double hole_extent = 0.0;  // relative size of the hole
    for (int c = hierarchy[i][2]; c >= 0; c = hierarchy[c][0]) {
      const double hole_area = cv::contourArea(contours[c]);
      if (hole_area < 0.04 * area || hole_area > 0.6 * area || contours[c].size() < 5) continue;
      const cv::Moments m = cv::moments(contours[c]);
      if (m.m00 <= 0.0) continue;
      const Eigen::Vector2d centroid(m.m10 / m.m00, m.m01 / m.m00);
      if ((centroid - coarse->centre).norm() > 0.3 * coarse->b) continue;
      mark.has_hole = true;
      hole_extent = std::max(hole_extent, std::sqrt(hole_area / area));
    }

    // Smoothed region around the mark, as float.
    const cv::Rect roi = (box + cv::Size(2 * kMargin, 2 * kMargin) - cv::Point(kMargin, kMargin)) &
                         cv::Rect(0, 0, gray.cols, gray.rows);
    cv::Mat smooth;
    gray(roi).convertTo(smooth, CV_32F);
    // Smoothing: sigma 1 px, less for marks whose minor axis is small.
    const double sigma = std::clamp(0.12 * coarse->b, 0.6, 1.0);
    cv::GaussianBlur(smooth, smooth, cv::Size(7, 7), sigma, sigma, cv::BORDER_REPLICATE);
    const Eigen::Vector2d offset(roi.x, roi.y);
    // Reach of the profiles: inside up to the hole, outside up to half the gap.
    const double ring = mark.has_hole ? (1.0 - hole_extent) : 1.0;
    const double inner_reach = std::clamp(0.45 * coarse->b * ring, 1.0, 3.0);
    const double outer_reach = std::clamp(0.45 * coarse->b, 1.5, 3.0);
    Ellipse current = *coarse;
    bool ok = true;
    for (int pass = 0; pass < 3 && ok; ++pass) {
      std::vector<Eigen::Vector2d> edges =
          RefineEdges(smooth, offset, current, inner_reach, outer_reach, options.min_contrast);
      std::optional<Ellipse> fine;
      if (edges.size() >= 12) fine = FitEllipse(edges);
      if (!fine || (fine->centre - coarse->centre).norm() > 0.25 * coarse->b + 1.0) {
        ok = false;
        break;
      }
      current = *fine;
      mark.edge_points = std::move(edges);
    }
    if (!ok) continue;
    mark.ellipse = current;
    marks.push_back(std::move(mark));
  }
  return marks;
}

}  // namespace robocal::circles
