#include "mark_index.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace robocal::circles {

MarkIndex::MarkIndex(const std::vector<Eigen::Vector2d>& centres, double cell_size)
    : centres_(centres), cell_(std::max(cell_size, 1.0)) {
  for (size_t i = 0; i < centres.size(); ++i) {
    const int cx = static_cast<int>(std::floor(centres[i].x() / cell_));
    const int cy = static_cast<int>(std::floor(centres[i].y() / cell_));
    cells_[Key(cx, cy)].push_back(static_cast<int>(i));
  }
}

std::vector<int> MarkIndex::Within(const Eigen::Vector2d& p, double radius) const {
  std::vector<std::pair<double, int>> found;
  const int x0 = static_cast<int>(std::floor((p.x() - radius) / cell_));
  const int x1 = static_cast<int>(std::floor((p.x() + radius) / cell_));
  const int y0 = static_cast<int>(std::floor((p.y() - radius) / cell_));
  const int y1 = static_cast<int>(std::floor((p.y() + radius) / cell_));
  for (int cy = y0; cy <= y1; ++cy) {
    for (int cx = x0; cx <= x1; ++cx) {
      const auto it = cells_.find(Key(cx, cy));
      if (it == cells_.end()) continue;
      for (int i : it->second) {
        const double d = (centres_[i] - p).norm();
        if (d <= radius) found.emplace_back(d, i);
      }
    }
  }
  std::sort(found.begin(), found.end());
  std::vector<int> result;
  result.reserve(found.size());
  for (const auto& f : found) result.push_back(f.second);
  return result;
}

int MarkIndex::Nearest(const Eigen::Vector2d& p, double radius, int exclude) const {
  for (int i : Within(p, radius)) {
    if (i != exclude) return i;
  }
  return -1;
}

std::optional<Eigen::Matrix<double, 2, 3>> FitAffine(const std::vector<Eigen::Vector2d>& from,
                                                     const std::vector<Eigen::Vector2d>& to) {
  if (from.size() < 3 || from.size() != to.size()) return std::nullopt;
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Matrix<double, 3, 2> rhs = Eigen::Matrix<double, 3, 2>::Zero();
  for (size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector3d x(from[i].x(), from[i].y(), 1.0);
    normal += x * x.transpose();
    rhs += x * to[i].transpose();
  }
  // Collinear points make the 2 x 2 spread singular.
  const Eigen::Matrix2d spread =
      normal.topLeftCorner<2, 2>() - normal.topRightCorner<2, 1>() * normal.bottomLeftCorner<1, 2>() / normal(2, 2);
  if (spread.determinant() < 1e-6 * std::pow(spread.trace(), 2)) return std::nullopt;
  const Eigen::Matrix<double, 3, 2> a = normal.ldlt().solve(rhs);
  return Eigen::Matrix<double, 2, 3>(a.transpose());
}

namespace {
// Similarity that moves the centroid to 0 and the mean distance to sqrt(2).
Eigen::Matrix3d Normaliser(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  double spread = 0.0;
  for (const auto& p : points) spread += (p - mean).norm();
  spread = std::max(spread / points.size(), 1e-12);
  const double s = std::sqrt(2.0) / spread;
  Eigen::Matrix3d t;
  t << s, 0, -s * mean.x(), 0, s, -s * mean.y(), 0, 0, 1;
  return t;
}
}  // namespace

std::optional<Eigen::Matrix3d> FitHomography(const std::vector<Eigen::Vector2d>& from,
                                             const std::vector<Eigen::Vector2d>& to) {
  const int n = static_cast<int>(from.size());
  if (n < 4 || to.size() != from.size()) return std::nullopt;
  const Eigen::Matrix3d tf = Normaliser(from), tt = Normaliser(to);
  Eigen::MatrixXd a(2 * n, 9);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d x = tf * Eigen::Vector3d(from[i].x(), from[i].y(), 1.0);
    const Eigen::Vector3d y = tt * Eigen::Vector3d(to[i].x(), to[i].y(), 1.0);
    // y x (H x) = 0, two rows.
    a.row(2 * i) << 0, 0, 0, -y.z() * x.transpose(), y.y() * x.transpose();
    a.row(2 * i + 1) << y.z() * x.transpose(), 0, 0, 0, -y.x() * x.transpose();
  }
  Eigen::Matrix<double, 9, 9> ata = a.transpose() * a;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 9, 9>> eig(ata);
  const Eigen::Matrix<double, 9, 1> h = eig.eigenvectors().col(0);
  Eigen::Matrix3d hn;
  hn << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), h(8);
  const Eigen::Matrix3d result = tt.inverse() * hn * tf;
  if (!result.allFinite() || std::abs(result(2, 2)) < 1e-300) return std::nullopt;
  return Eigen::Matrix3d(result / result(2, 2));
}

Eigen::Vector2d ApplyHomography(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return q.head<2>() / q.z();
}

}  // namespace robocal::circles
