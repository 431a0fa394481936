#include "robocal/scan_simulator.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include <Eigen/Cholesky>

namespace robocal {
namespace {

// Parameters of a shadow ray q -> P: hits closer to q than this fraction of
// |P - q| are q's own triangle (or its edge neighbours at q).
constexpr double kShadowRayStart = 1e-7;

// The nearest surface hit of a camera ray: object (SurfaceIndex) or table.
struct RayHitOnScene {
  double t = 0.0;
  int surface = kTableSurface;  // face index or kTableSurface
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
};

bool CastCameraRay(const SurfaceIndex& object, const TablePlane& table,
                   const Eigen::Vector3d& origin_w, const Eigen::Vector3d& direction_w,
                   RayHitOnScene* hit) {
  bool found = false;
  if (table.Enabled() && direction_w.z() != 0.0) {
    // z_w(t) = o_z + t d_z = table.z_w.
    const double t = (table.z_w - origin_w.z()) / direction_w.z();
    const Eigen::Vector3d q = origin_w + t * direction_w;
    if (t > 0.0 && std::abs(q.x() - table.centre_x_w) <= table.half_x &&
        std::abs(q.y() - table.centre_y_w) <= table.half_y) {
      hit->t = t;
      hit->surface = kTableSurface;
      hit->normal_w = Eigen::Vector3d::UnitZ();
      found = true;
    }
  }
  const std::optional<SurfaceIndex::RayHit> object_hit = object.Raycast(
      origin_w, direction_w, 0.0, found ? hit->t : std::numeric_limits<double>::infinity());
  if (object_hit) {
    hit->t = object_hit->t;
    hit->surface = object_hit->face;
    hit->normal_w = object.Faces()[static_cast<size_t>(object_hit->face)].normal_w;
    found = true;
  }
  return found;
}

// cos of the incidence angle at q seen from `centre_w`, signed: > 0 when the
// centre is on the side the normal points to.
double IncidenceCosine(const Eigen::Vector3d& q_w, const Eigen::Vector3d& n_w,
                       const Eigen::Vector3d& centre_w) {
  return n_w.dot((centre_w - q_w).normalized());
}

// Whether the segment q -> centre hits a triangle (other than q's own, at
// the segment's start): q is hidden from the camera or in the projector's
// shadow. The table lies below the object and hides nothing of it.
bool Occluded(const SurfaceIndex& object, const Eigen::Vector3d& q_w,
              const Eigen::Vector3d& centre_w) {
  return object.Raycast(q_w, centre_w - q_w, kShadowRayStart, 1.0 - kShadowRayStart).has_value();
}

}  // namespace

SimulatedScan SimulateScan(const SurfaceIndex& object, const Rigid3d& T_s_w,
                           const PointSensor& sensor, const ScanOptions& options) {
  const ProjectorCameraGeometry& geometry = options.geometry;
  const int stride = std::max(1, geometry.pixel_stride);
  const Rigid3d T_w_s = T_s_w.Inverse();
  const Eigen::Vector3d camera_w = T_w_s.translation;
  const Eigen::Vector3d projector_w = T_w_s * geometry.projector_s;
  const double cos_max_incidence = std::cos(geometry.max_incidence_rad);
  const int rows = (geometry.height_px + stride - 1) / stride;

  // One result per cast row, joined in row order (deterministic).
  std::vector<SimulatedScan> row_results(static_cast<size_t>(rows));
  auto cast_rows = [&](int first, int step) {
    for (int r = first; r < rows; r += step) {
      SimulatedScan& out = row_results[static_cast<size_t>(r)];
      const int v = r * stride;
      std::seed_seq sequence{options.seed, static_cast<std::uint64_t>(v), std::uint64_t{0x7363616e}};
      std::mt19937_64 rng(sequence);
      std::normal_distribution<double> normal(0.0, 1.0);
      std::uniform_real_distribution<double> unit(0.0, 1.0);
      for (int u = 0; u < geometry.width_px; u += stride) {
        ++out.rays;
        const Eigen::Vector3d ray_s((u - geometry.principal_u_px) / geometry.focal_px,
                                    (v - geometry.principal_v_px) / geometry.focal_px, 1.0);
        const Eigen::Vector3d ray_w = T_w_s.rotation * ray_s;
        RayHitOnScene hit;
        if (!CastCameraRay(object, options.table, camera_w, ray_w, &hit)) { ++out.missed; continue; }
        // ray_s has z = 1: the ray parameter is the depth z_s.
        if (hit.t < geometry.min_range_m || hit.t > geometry.max_range_m) {
          ++out.out_of_range;
          continue;
        }
        const Eigen::Vector3d q_w = camera_w + hit.t * ray_w;
        double camera_cos = IncidenceCosine(q_w, hit.normal_w, camera_w);
        double projector_cos = IncidenceCosine(q_w, hit.normal_w, projector_w);
        // Seen from behind (an open mesh seen through its inside, or the
        // table from below): the same tests with the flipped normal.
        if (camera_cos < 0.0) {
          camera_cos = -camera_cos;
          projector_cos = -projector_cos;
        }
        if (camera_cos < cos_max_incidence || projector_cos < cos_max_incidence) {
          ++out.grazing;
          continue;
        }
        if (Occluded(object, q_w, projector_w)) { ++out.shadowed; continue; }
        Eigen::Vector3d p_s = hit.t * ray_s;
        int surface = hit.surface;
        if (options.add_noise) {
          const Eigen::Matrix3d covariance = sensor.PointCovariance(p_s);
          const Eigen::Matrix3d L = covariance.llt().matrixL();
          p_s += L * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
        }
        if (options.outlier_fraction > 0.0 && unit(rng) < options.outlier_fraction) {
          p_s += (2.0 * unit(rng) - 1.0) * options.outlier_range_m * ray_s.normalized();
          surface = kOutlierSurface;
        }
        out.points_s.push_back(p_s);
        out.surface.push_back(surface);
      }
    }
  };
  const int threads = std::max(1, std::min(options.threads, rows));
  std::vector<std::thread> workers;
  for (int k = 1; k < threads; ++k) workers.emplace_back(cast_rows, k, threads);
  cast_rows(0, threads);
  for (std::thread& worker : workers) worker.join();

  SimulatedScan scan;
  size_t total = 0;
  for (const SimulatedScan& row : row_results) total += row.points_s.size();
  scan.points_s.reserve(total);
  scan.surface.reserve(total);
  for (const SimulatedScan& row : row_results) {
    scan.points_s.insert(scan.points_s.end(), row.points_s.begin(), row.points_s.end());
    scan.surface.insert(scan.surface.end(), row.surface.begin(), row.surface.end());
    scan.rays += row.rays;
    scan.missed += row.missed;
    scan.out_of_range += row.out_of_range;
    scan.grazing += row.grazing;
    scan.shadowed += row.shadowed;
  }
  return scan;
}

bool SurfacePointVisible(const SurfaceIndex& object, const Rigid3d& T_s_w,
                         const ProjectorCameraGeometry& geometry, const Eigen::Vector3d& q_w,
                         const Eigen::Vector3d& n_w) {
  const Eigen::Vector3d q_s = T_s_w * q_w;
  if (q_s.z() < geometry.min_range_m || q_s.z() > geometry.max_range_m) return false;
  const double u = geometry.focal_px * q_s.x() / q_s.z() + geometry.principal_u_px;
  const double v = geometry.focal_px * q_s.y() / q_s.z() + geometry.principal_v_px;
  if (u < -0.5 || v < -0.5 || u > geometry.width_px - 0.5 || v > geometry.height_px - 0.5) {
    return false;
  }
  const Rigid3d T_w_s = T_s_w.Inverse();
  const Eigen::Vector3d camera_w = T_w_s.translation;
  const Eigen::Vector3d projector_w = T_w_s * geometry.projector_s;
  const double cos_max_incidence = std::cos(geometry.max_incidence_rad);
  if (IncidenceCosine(q_w, n_w, camera_w) < cos_max_incidence ||
      IncidenceCosine(q_w, n_w, projector_w) < cos_max_incidence) {
    return false;
  }
  return !Occluded(object, q_w, camera_w) && !Occluded(object, q_w, projector_w);
}

SurfaceSamples SampleUsedFaces(const SurfaceIndex& object, int count) {
  const std::vector<Eigen::Vector3d>& vertices = object.Vertices();
  const std::vector<Eigen::Vector3i>& triangles = object.Triangles();
  std::vector<double> areas(triangles.size(), 0.0);
  double total = 0.0;
  for (size_t t = 0; t < triangles.size(); ++t) {
    if (!object.Faces()[static_cast<size_t>(object.FaceOf(static_cast<int>(t)))].used) continue;
    const Eigen::Vector3d& a = vertices[triangles[t][0]];
    areas[t] = 0.5 * (vertices[triangles[t][1]] - a).cross(vertices[triangles[t][2]] - a).norm();
    total += areas[t];
  }
  SurfaceSamples samples;
  if (!(total > 0.0)) return samples;
  std::mt19937_64 rng(0x73616d706c6573ULL);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (size_t t = 0; t < triangles.size(); ++t) {
    const int n = static_cast<int>(std::lround(count * areas[t] / total));
    const Eigen::Vector3d& a = vertices[triangles[t][0]];
    const Eigen::Vector3d& b = vertices[triangles[t][1]];
    const Eigen::Vector3d& c = vertices[triangles[t][2]];
    const Eigen::Vector3d& normal = object.Faces()[static_cast<size_t>(object.FaceOf(static_cast<int>(t)))].normal_w;
    for (int k = 0; k < n; ++k) {
      // Uniform on the triangle: reflect (r1, r2) into r1 + r2 <= 1.
      double r1 = unit(rng), r2 = unit(rng);
      if (r1 + r2 > 1.0) { r1 = 1.0 - r1; r2 = 1.0 - r2; }
      samples.points_w.push_back(a + r1 * (b - a) + r2 * (c - a));
      samples.normals_w.push_back(normal);
    }
  }
  return samples;
}

double VisibleFraction(const SurfaceIndex& object, const Rigid3d& T_s_w,
                       const ProjectorCameraGeometry& geometry, const SurfaceSamples& samples) {
  if (samples.points_w.empty()) return 0.0;
  size_t visible = 0;
  for (size_t k = 0; k < samples.points_w.size(); ++k) {
    if (SurfacePointVisible(object, T_s_w, geometry, samples.points_w[k], samples.normals_w[k])) {
      ++visible;
    }
  }
  return static_cast<double>(visible) / static_cast<double>(samples.points_w.size());
}

}  // namespace robocal
