// Gross-error check of decoded tags: local homographies of the board plane
// (board_consistency.h).
#include "board_consistency.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace robocal::apriltag_board {

// Direct linear solution with h33 = 1: for each pair (x, y) -> (u, v)
//   u = (h11 x + h12 y + h13) / (h31 x + h32 y + 1)
//   v = (h21 x + h22 y + h23) / (h31 x + h32 y + 1),
// i.e. two linear equations in the 8 unknowns, solved in the least-squares
// sense; the board coordinates are centred and scaled first (the system is
// then well conditioned).
bool FitHomography(const std::vector<Eigen::Vector2d>& xy, const std::vector<Eigen::Vector2d>& uv,
                   Eigen::Matrix3d* H) {
  const int n = static_cast<int>(xy.size());
  if (n < 4 || uv.size() != xy.size()) return false;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : xy) mean += p / n;
  double scale = 0.0;
  for (const auto& p : xy) scale += (p - mean).norm() / n;
  if (!(scale > 0.0)) return false;
  Eigen::Matrix3d N;  // normalised = N [x, y, 1]
  N << 1.0 / scale, 0.0, -mean.x() / scale, 0.0, 1.0 / scale, -mean.y() / scale, 0.0, 0.0, 1.0;
  Eigen::MatrixXd A(2 * n, 8);
  Eigen::VectorXd b(2 * n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d q = N * Eigen::Vector3d(xy[i].x(), xy[i].y(), 1.0);
    const double x = q.x(), y = q.y(), u = uv[i].x(), v = uv[i].y();
    A.row(2 * i) << x, y, 1.0, 0.0, 0.0, 0.0, -u * x, -u * y;
    A.row(2 * i + 1) << 0.0, 0.0, 0.0, x, y, 1.0, -v * x, -v * y;
    b(2 * i) = u;
    b(2 * i + 1) = v;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < 8) return false;
  const Eigen::VectorXd h = qr.solve(b);
  Eigen::Matrix3d Hn;
  Hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1.0;
  *H = Hn * N;
  return H->allFinite();
}

namespace {

std::array<Eigen::Vector2d, 4> BoardXy(const AprilGridLayout& layout, int k) {
  std::array<Eigen::Vector2d, 4> xy;
  for (int c = 0; c < 4; ++c) xy[c] = layout.TagCorner(k, c).head<2>();
  return xy;
}

// Largest distance between the corners of tag i and their images under H.
double PredictionError(const Eigen::Matrix3d& H, const std::array<Eigen::Vector2d, 4>& board_xy,
                       const std::array<Eigen::Vector2d, 4>& image) {
  double max = 0.0;
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d q = H * Eigen::Vector3d(board_xy[c].x(), board_xy[c].y(), 1.0);
    if (!(q.z() > 1e-12 || q.z() < -1e-12)) return INFINITY;
    max = std::max(max, (q.head<2>() / q.z() - image[c]).norm());
  }
  return std::isfinite(max) ? max : INFINITY;
}

}  // namespace

std::vector<int> TagsContradictingTheBoard(const AprilGridLayout& layout,
                                           const std::map<int, std::array<Eigen::Vector2d, 4>>& tags,
                                           const ConsistencyOptions& options) {
  std::vector<int> contradicting;
  if (tags.size() <= 1) return contradicting;
  const int cols = layout.Definition().tag_cols;
  std::map<int, Eigen::Matrix3d> homographies;  // tags whose own H is defined
  for (const auto& [k, corners] : tags) {
    const auto xy = BoardXy(layout, k);
    Eigen::Matrix3d H;
    if (FitHomography({xy.begin(), xy.end()}, {corners.begin(), corners.end()}, &H)) homographies[k] = H;
  }
  for (const auto& [i, corners] : tags) {
    double edge_px = 0.0;
    for (int c = 0; c < 4; ++c) edge_px += 0.25 * (corners[c] - corners[(c + 1) % 4]).norm();
    const double tolerance_px = options.tolerance_cells * edge_px / layout.CellsAcross();
    // Found neighbours by board distance (in pitches).
    std::vector<std::pair<double, int>> by_distance;
    for (const auto& [j, H] : homographies) {
      if (j == i) continue;
      const double d = std::hypot(j % cols - i % cols, j / cols - i / cols);
      by_distance.emplace_back(d, j);
    }
    std::sort(by_distance.begin(), by_distance.end());
    size_t n = 0;
    while (n < by_distance.size() && by_distance[n].first <= options.neighbour_pitches + 1e-9) ++n;
    if (n == 0) n = std::min<size_t>(3, by_distance.size());
    int support = 0;
    const auto board_xy = BoardXy(layout, i);
    for (size_t m = 0; m < n; ++m) {
      const int j = by_distance[m].second;
      if (PredictionError(homographies.at(j), board_xy, corners) <= tolerance_px) ++support;
    }
    if (n == 0 || 2 * support <= static_cast<int>(n)) contradicting.push_back(i);
  }
  return contradicting;
}

}  // namespace robocal::apriltag_board
