#include "synthetic_scan.h"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace robocal::testing {
namespace {

struct Triangle {
  std::array<Eigen::Vector3d, 3> corners;
  int label = 0;
};

// Ray o + t d against a triangle (Moeller-Trumbore); t > 0 or infinity.
double IntersectTriangle(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Triangle& tri) {
  const Eigen::Vector3d e1 = tri.corners[1] - tri.corners[0];
  const Eigen::Vector3d e2 = tri.corners[2] - tri.corners[0];
  const Eigen::Vector3d h = d.cross(e2);
  const double det = e1.dot(h);
  constexpr double kNone = std::numeric_limits<double>::infinity();
  if (std::abs(det) < 1e-15) return kNone;
  const Eigen::Vector3d s = o - tri.corners[0];
  const double u = s.dot(h) / det;
  if (u < 0.0 || u > 1.0) return kNone;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0.0 || u + v > 1.0) return kNone;
  const double t = e2.dot(q) / det;
  return t > 0.0 ? t : kNone;
}

void AddQuad(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d, int label, std::vector<Triangle>* out) {
  out->push_back({{a, b, c}, label});
  out->push_back({{a, c, d}, label});
}

std::vector<Triangle> SceneTriangles(const SurfaceTarget& target, const SyntheticScanOptions& options) {
  std::vector<Triangle> triangles;
  if (options.with_object) {
    const auto& vertices = target.Vertices();
    const auto& mesh = target.Triangles();
    std::vector<int> label(mesh.size(), kWallLabel);
    for (size_t f = 0; f < target.Faces().size(); ++f) {
      for (const int t : target.Faces()[f].triangles) label[t] = static_cast<int>(f);
    }
    std::map<std::pair<int, int>, int> edge_uses;
    for (size_t t = 0; t < mesh.size(); ++t) {
      triangles.push_back({{vertices[mesh[t][0]], vertices[mesh[t][1]], vertices[mesh[t][2]]}, label[t]});
      for (int k = 0; k < 3; ++k) {
        const int a = mesh[t][k], b = mesh[t][(k + 1) % 3];
        ++edge_uses[{std::min(a, b), std::max(a, b)}];
      }
    }
    // The open boundary extruded down to the table: the object's sides.
    for (const auto& [edge, uses] : edge_uses) {
      if (uses != 1) continue;
      const Eigen::Vector3d a = vertices[edge.first], b = vertices[edge.second];
      Eigen::Vector3d a_low = a, b_low = b;
      a_low.z() = b_low.z() = options.table_z_w;
      AddQuad(a, b, b_low, a_low, kWallLabel, &triangles);
    }
  }
  if (options.with_clutter_box) {
    const Eigen::Vector3d c = options.clutter_centre_w, h = 0.5 * options.clutter_size_m;
    Eigen::Vector3d p[8];
    for (int i = 0; i < 8; ++i) {
      p[i] = c + Eigen::Vector3d((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
    }
    const int quads[6][4] = {{0, 1, 3, 2}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 3, 7, 5}};
    for (const auto& q : quads) AddQuad(p[q[0]], p[q[1]], p[q[2]], p[q[3]], kWallLabel, &triangles);
  }
  return triangles;
}

}  // namespace

SyntheticScan CastScan(const SurfaceTarget& target, const Rigid3d& T_s_w, const SyntheticScanOptions& options) {
  SyntheticScan scan;
  const std::vector<Triangle> triangles = SceneTriangles(target, options);
  // Bounding sphere of the triangles: most rays (the table) miss it.
  Eigen::Vector3d low = Eigen::Vector3d::Constant(1e9), high = -low;
  for (const Triangle& t : triangles) {
    for (const auto& c : t.corners) {
      low = low.cwiseMin(c);
      high = high.cwiseMax(c);
    }
  }
  const Eigen::Vector3d centre = 0.5 * (low + high);
  const double radius = 0.5 * (high - low).norm();
  const Rigid3d T_w_s = T_s_w.Inverse();
  const Eigen::Vector3d origin_w = T_w_s.translation;
  std::mt19937 random(options.seed);
  std::normal_distribution<double> noise(0.0, options.noise_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double tan_x = std::tan(0.5 * options.fov_x_deg * M_PI / 180.0);
  const double tan_y = std::tan(0.5 * options.fov_y_deg * M_PI / 180.0);
  scan.points_s.reserve(size_t(options.width) * options.height);
  scan.labels.reserve(size_t(options.width) * options.height);
  for (int row = 0; row < options.height; ++row) {
    const double v = (row + 0.5) / options.height;
    for (int column = 0; column < options.width; ++column) {
      const double u = (column + 0.5) / options.width;
      const Eigen::Vector3d d_s = Eigen::Vector3d((2.0 * u - 1.0) * tan_x, (2.0 * v - 1.0) * tan_y, 1.0).normalized();
      const Eigen::Vector3d d_w = T_w_s.rotation * d_s;
      double best = std::numeric_limits<double>::infinity();
      int label = kTableLabel;
      const Eigen::Vector3d oc = origin_w - centre;
      const double b = oc.dot(d_w);
      if (b * b - (oc.squaredNorm() - radius * radius) >= 0.0) {
        for (const Triangle& t : triangles) {
          const double hit = IntersectTriangle(origin_w, d_w, t);
          if (hit < best) {
            best = hit;
            label = t.label;
          }
        }
      }
      if (std::abs(d_w.z()) > 1e-12) {
        const double t_table = (options.table_z_w - origin_w.z()) / d_w.z();
        const Eigen::Vector3d p = origin_w + t_table * d_w;
        if (t_table > 0.0 && t_table < best && std::abs(p.x()) <= options.table_half_size_m &&
            std::abs(p.y()) <= options.table_half_size_m) {
          best = t_table;
          label = kTableLabel;
        }
      }
      if (!std::isfinite(best)) continue;
      const bool inside = u >= options.window(0) && v >= options.window(1) && u <= options.window(2) &&
                          v <= options.window(3);
      if (label >= 0) {
        ++scan.object_points_in_view;
        if (inside) ++scan.object_points_kept;
      }
      if (!inside) continue;
      Eigen::Vector3d p_s = best * d_s + Eigen::Vector3d(noise(random), noise(random), noise(random));
      if (unit(random) < options.outlier_share) {
        p_s = best * (0.6 + 0.3 * unit(random)) * d_s;
        label = kOutlierLabel;
      }
      scan.points_s.push_back(p_s);
      scan.labels.push_back(label);
    }
  }
  return scan;
}

Rigid3d RandomViewOfObject(std::mt19937* random, double min_distance_m, double max_distance_m,
                           double max_tilt_deg, double aim_jitter_m) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double cos_max = std::cos(max_tilt_deg * M_PI / 180.0);
  const double tilt = std::acos(1.0 - unit(*random) * (1.0 - cos_max));
  const double azimuth = 2.0 * M_PI * unit(*random);
  const double roll = 2.0 * M_PI * unit(*random);
  const double distance = min_distance_m + (max_distance_m - min_distance_m) * unit(*random);
  const Eigen::Vector3d aim = Eigen::Vector3d(0.0, 0.0, -0.018) +
                              aim_jitter_m * Eigen::Vector3d(2 * unit(*random) - 1, 2 * unit(*random) - 1, 0.0);
  const Eigen::Vector3d up(std::sin(tilt) * std::cos(azimuth), std::sin(tilt) * std::sin(azimuth), std::cos(tilt));
  const Eigen::Vector3d position = aim + distance * up;
  const Eigen::Vector3d z_s = -up;
  Eigen::Vector3d x0 = z_s.cross(Eigen::Vector3d::UnitX());
  if (x0.norm() < 0.1) x0 = z_s.cross(Eigen::Vector3d::UnitY());
  x0.normalize();
  const Eigen::Vector3d y0 = z_s.cross(x0);
  const Eigen::Vector3d x_s = std::cos(roll) * x0 + std::sin(roll) * y0;
  const Eigen::Vector3d y_s = z_s.cross(x_s);
  Rigid3d T_w_s;
  T_w_s.rotation.col(0) = x_s;
  T_w_s.rotation.col(1) = y_s;
  T_w_s.rotation.col(2) = z_s;
  T_w_s.translation = position;
  return T_w_s.Inverse();
}

}  // namespace robocal::testing
