// Labelling of OpenCV's ordered grids by board ids (rules in grid_ids.h).
#include "grid_ids.h"

#include <algorithm>
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "corner_refinement.h"

namespace robocal::opencv_boards {
namespace {

struct Candidate {
  std::vector<int> ids;  // board id of found[k]
  double rms_px = 0.0;
  double colour_agreement = 0.0;
  double x_rightness = 0.0;  // image x component of the unit +x_w direction
};

// Mean grey of a 3 x 3 neighbourhood (bilinear), or -1 outside the image.
double Grey(const cv::Mat& gray, const cv::Point2f& p) {
  if (p.x < 2 || p.y < 2 || p.x > gray.cols - 3 || p.y > gray.rows - 3) return -1.0;
  cv::Mat patch;
  cv::getRectSubPix(gray, cv::Size(3, 3), p, patch, CV_32F);
  return cv::mean(patch)[0];
}

// Projects a board point through H.
cv::Point2d Apply(const cv::Mat& H, double x, double y) {
  const double w = H.at<double>(2, 0) * x + H.at<double>(2, 1) * y + H.at<double>(2, 2);
  return {(H.at<double>(0, 0) * x + H.at<double>(0, 1) * y + H.at<double>(0, 2)) / w,
          (H.at<double>(1, 0) * x + H.at<double>(1, 1) * y + H.at<double>(1, 2)) / w};
}

// Scores one labelling; false when its homography keeps no handedness.
bool Score(const BoardLayout& layout, const std::vector<cv::Point2f>& found, const cv::Mat& gray,
           Candidate* candidate) {
  const std::vector<ControlPoint>& points = layout.ControlPoints();
  std::vector<cv::Point2f> board;
  for (const int id : candidate->ids) board.emplace_back(points[id].p_w.x(), points[id].p_w.y());
  const cv::Mat H = cv::findHomography(board, found, 0);
  if (H.empty()) return false;
  // Handedness: the Jacobian of H at the board's first point.
  const double x0 = board[0].x, y0 = board[0].y, h = 1e-4;
  const cv::Point2d p = Apply(H, x0, y0), px = Apply(H, x0 + h, y0), py = Apply(H, x0, y0 + h);
  const cv::Point2d dx = px - p, dy = py - p;
  if (dx.x * dy.y - dx.y * dy.x <= 0.0) return false;
  candidate->x_rightness = dx.x / std::hypot(dx.x, dx.y);
  double sum = 0.0;
  for (size_t k = 0; k < found.size(); ++k) {
    const cv::Point2d e = Apply(H, board[k].x, board[k].y) - cv::Point2d(found[k]);
    sum += e.dot(e);
  }
  candidate->rms_px = std::sqrt(sum / found.size());
  if (layout.Definition().type != BoardType::kChessboard) return true;
  // Colours: the centre of the inner square with upper-left corner (c, r) of
  // the board is square (c + 1, r + 1), black iff c + r is even.
  const int cols = layout.Definition().cols, rows = layout.Definition().rows;
  std::vector<cv::Point2f> by_id(found.size());
  for (size_t k = 0; k < found.size(); ++k) by_id[candidate->ids[k]] = found[k];
  std::vector<std::pair<double, bool>> samples;  // grey, should be black
  for (int r = 0; r + 1 < rows; ++r) {
    for (int c = 0; c + 1 < cols; ++c) {
      const cv::Point2f centre = 0.25f * (by_id[r * cols + c] + by_id[r * cols + c + 1] +
                                          by_id[(r + 1) * cols + c] + by_id[(r + 1) * cols + c + 1]);
      const double g = Grey(gray, centre);
      if (g >= 0.0) samples.emplace_back(g, (c + r) % 2 == 0);
    }
  }
  if (samples.empty()) return true;
  std::vector<double> greys;
  for (const auto& s : samples) greys.push_back(s.first);
  std::nth_element(greys.begin(), greys.begin() + greys.size() / 2, greys.end());
  const double median = greys[greys.size() / 2];
  int agree = 0;
  for (const auto& [g, black] : samples) agree += (g < median) == black ? 1 : 0;
  candidate->colour_agreement = static_cast<double>(agree) / samples.size();
  return true;
}

}  // namespace

std::vector<ImagePoint> AssignGridIds(const BoardLayout& layout, const std::vector<cv::Point2f>& found,
                                      const cv::Mat& gray, std::string* note, std::string* error) {
  const int cols = layout.Definition().cols, rows = layout.Definition().rows;
  note->clear();
  if (static_cast<int>(found.size()) != cols * rows) {
    *error = "OpenCV returned " + std::to_string(found.size()) + " points, expected " + std::to_string(cols * rows);
    return {};
  }
  // The symmetries of the index grid: (c, r) -> flips, and transposes when square.
  std::vector<Candidate> candidates;
  for (int transpose = 0; transpose < (cols == rows ? 2 : 1); ++transpose) {
    for (int flip = 0; flip < 4; ++flip) {
      Candidate candidate;
      for (int r = 0; r < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
          int bc = (flip & 1) ? cols - 1 - c : c, br = (flip & 2) ? rows - 1 - r : r;
          if (transpose) std::swap(bc, br);
          candidate.ids.push_back(br * cols + bc);
        }
      }
      if (Score(layout, found, gray, &candidate)) candidates.push_back(std::move(candidate));
    }
  }
  if (candidates.empty()) {
    *error = "no labelling of the grid keeps the printed side's handedness";
    return {};
  }
  double best_rms = 1e300;
  for (const Candidate& c : candidates) best_rms = std::min(best_rms, c.rms_px);
  // A labelling of the grid is off by about a pitch where it is wrong; OpenCV's
  // order can be so at extreme foreshortening, then no labelling fits.
  std::vector<double> nearest;
  for (size_t k = 0; k < found.size(); ++k) nearest.push_back(NearestOtherDistance(found, k));
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  const double limit_px = std::max(1.0, 0.15 * nearest[nearest.size() / 2]);
  if (best_rms > limit_px) {
    *error = "OpenCV's order of the points fits no labelling of the board (homography RMS " +
             std::to_string(best_rms) + " px, limit " + std::to_string(limit_px) + " px)";
    return {};
  }
  std::vector<Candidate> fitting;
  for (Candidate& c : candidates) {
    if (c.rms_px <= 2.0 * best_rms + 0.1) fitting.push_back(std::move(c));
  }
  double best_colour = 0.0;
  for (const Candidate& c : fitting) best_colour = std::max(best_colour, c.colour_agreement);
  std::vector<Candidate> left;
  for (Candidate& c : fitting) {
    if (c.colour_agreement >= best_colour - 0.1) left.push_back(std::move(c));
  }
  const auto chosen = std::max_element(left.begin(), left.end(), [](const Candidate& a, const Candidate& b) {
    return a.x_rightness < b.x_rightness;
  });
  if (left.size() > 1) {
    *note = "the print is symmetric: ids assume +x of the board to the right in the image";
  }
  std::vector<ImagePoint> points;
  for (size_t k = 0; k < found.size(); ++k) {
    points.push_back({chosen->ids[k], Eigen::Vector2d(found[k].x, found[k].y)});
  }
  std::sort(points.begin(), points.end(), [](const ImagePoint& a, const ImagePoint& b) { return a.id < b.id; });
  return points;
}

}  // namespace robocal::opencv_boards
