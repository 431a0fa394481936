#include "face_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

namespace robocal::matching_internal {
namespace {

// Squared distance of p to the segment [a, b].
double SquaredDistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).squaredNorm();
}

// The closest point to p on the segment [a, b].
Eigen::Vector3d ClosestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  const double s = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return a + s * ab;
}

// True when x, a point of the triangle's plane, lies inside the triangle:
// the three edge cross products point along the normal n.
bool InsideTriangle(const Eigen::Vector3d& x, const std::array<Eigen::Vector3d, 3>& t,
                    const Eigen::Vector3d& n) {
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& a = t[k];
    const Eigen::Vector3d& b = t[(k + 1) % 3];
    if ((b - a).cross(x - a).dot(n) < 0.0) return false;
  }
  return true;
}

// The faces (index, h = n . p - offset) with allowed[k] (all when empty),
// sorted by ascending |h| into a buffer on the stack for up to kStackFaces
// faces (heap beyond). A face nearer than |h| cannot exist, so a search in
// this order stops once |h| reaches the best distance.
constexpr size_t kStackFaces = 16;
struct FaceOrder {
  std::array<std::pair<double, int>, kStackFaces> stack;
  std::vector<std::pair<double, int>> heap;
  std::pair<double, int>* begin = nullptr;
  std::pair<double, int>* end = nullptr;
};

void OrderFaces(const std::vector<PlanarFace>& faces, const Eigen::Vector3d& p_w, const std::vector<char>& allowed,
                FaceOrder* order) {
  std::pair<double, int>* out = order->stack.data();
  if (faces.size() > kStackFaces) {
    order->heap.resize(faces.size());
    out = order->heap.data();
  }
  order->begin = out;
  for (size_t k = 0; k < faces.size(); ++k) {
    if (!allowed.empty() && !allowed[k]) continue;
    *out++ = {faces[k].normal_w.dot(p_w) - faces[k].offset_m, static_cast<int>(k)};
  }
  order->end = out;
  std::sort(order->begin, order->end,
            [](const auto& a, const auto& b) { return std::abs(a.first) < std::abs(b.first); });
}

}  // namespace

FaceGeometry::FaceGeometry(const SurfaceTarget& target) {
  const std::vector<Eigen::Vector3d>& vertices = target.Vertices();
  const std::vector<Eigen::Vector3i>& triangles = target.Triangles();
  const std::vector<SurfaceFace>& faces = target.Faces();
  // How many used faces each mesh edge belongs to (an edge of two used
  // faces is an edge of the modelled object, not its open border).
  std::map<std::pair<int, int>, int> used_faces_of_edge;
  for (size_t f = 0; f < faces.size(); ++f) {
    if (!faces[f].used_for_calibration) continue;
    std::map<std::pair<int, int>, int> in_face;
    for (const int t : faces[f].triangles) {
      for (int k = 0; k < 3; ++k) {
        const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
        in_face[{std::min(a, b), std::max(a, b)}] = 1;
      }
    }
    for (const auto& [edge, one] : in_face) used_faces_of_edge[edge] += one;
  }
  bool first = true;
  for (size_t f = 0; f < faces.size(); ++f) {
    if (!faces[f].used_for_calibration || faces[f].triangles.empty()) continue;
    PlanarFace face;
    face.face_id = static_cast<int>(f);
    face.normal_w = faces[f].normal_w.normalized();
    face.offset_m = faces[f].offset_m;
    std::map<std::pair<int, int>, int> edge_uses;
    for (const int t : faces[f].triangles) {
      for (int k = 0; k < 3; ++k) {
        const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
        ++edge_uses[{std::min(a, b), std::max(a, b)}];
      }
    }
    for (const auto& [edge, uses] : edge_uses) {
      if (uses != 1) continue;
      face.border_w.push_back({vertices[edge.first], vertices[edge.second]});
      face.border_shared.push_back(used_faces_of_edge[edge] >= 2);
    }
    for (const int t : faces[f].triangles) {
      std::array<Eigen::Vector3d, 3> corners;
      for (int k = 0; k < 3; ++k) {
        corners[k] = vertices[triangles[t][k]];
        if (first) {
          box_min_w_ = box_max_w_ = corners[k];
          first = false;
        }
        box_min_w_ = box_min_w_.cwiseMin(corners[k]);
        box_max_w_ = box_max_w_.cwiseMax(corners[k]);
      }
      // Orient the corners counter-clockwise about the face normal.
      if ((corners[1] - corners[0]).cross(corners[2] - corners[0]).dot(face.normal_w) < 0.0) {
        std::swap(corners[1], corners[2]);
      }
      face.area_m2 += 0.5 * (corners[1] - corners[0]).cross(corners[2] - corners[0]).norm();
      face.triangles_w.push_back(corners);
    }
    faces_.push_back(std::move(face));
  }
}

double FaceGeometry::TotalArea() const {
  double area = 0.0;
  for (const PlanarFace& face : faces_) area += face.area_m2;
  return area;
}

double FaceGeometry::DistanceToFace(int k, const Eigen::Vector3d& p_w, bool* inside) const {
  const PlanarFace& face = faces_[k];
  const double h = face.normal_w.dot(p_w) - face.offset_m;
  const Eigen::Vector3d x = p_w - h * face.normal_w;  // projection into the plane
  double e2 = std::numeric_limits<double>::infinity();
  for (const auto& t : face.triangles_w) {
    if (InsideTriangle(x, t, face.normal_w)) {
      if (inside) *inside = true;
      return std::abs(h);
    }
    for (int j = 0; j < 3; ++j) e2 = std::min(e2, SquaredDistanceToSegment(x, t[j], t[(j + 1) % 3]));
  }
  if (inside) *inside = false;
  return std::sqrt(h * h + e2);
}

NearestFace FaceGeometry::Nearest(const Eigen::Vector3d& p_w) const {
  NearestFace best;
  best.distance_m = std::numeric_limits<double>::infinity();
  FaceOrder order;
  OrderFaces(faces_, p_w, {}, &order);
  for (const auto* it = order.begin; it != order.end; ++it) {
    const int k = it->second;
    if (std::abs(it->first) >= best.distance_m) break;
    bool inside = false;
    const double d = DistanceToFace(k, p_w, &inside);
    if (d < best.distance_m) {
      best.distance_m = d;
      best.face = k;
      best.inside = inside;
    }
  }
  if (best.face >= 0 && best.inside) {
    const PlanarFace& face = faces_[best.face];
    const double h = face.normal_w.dot(p_w) - face.offset_m;
    const Eigen::Vector3d x = p_w - h * face.normal_w;
    double e2 = std::numeric_limits<double>::infinity();
    for (const auto& edge : face.border_w) e2 = std::min(e2, SquaredDistanceToSegment(x, edge[0], edge[1]));
    best.border_distance_m = std::sqrt(e2);
  }
  return best;
}

SurfacePoint FaceGeometry::ClosestOnFaces(const Eigen::Vector3d& p_w, const std::vector<char>& allowed) const {
  SurfacePoint best;
  best.distance_m = std::numeric_limits<double>::infinity();
  FaceOrder order;
  OrderFaces(faces_, p_w, allowed, &order);
  for (const auto* it = order.begin; it != order.end; ++it) {
    const double h = it->first;
    const int k = it->second;
    if (std::abs(h) >= best.distance_m) break;
    const PlanarFace& face = faces_[k];
    const Eigen::Vector3d x = p_w - h * face.normal_w;  // projection into the plane
    bool inside = false;
    for (const auto& t : face.triangles_w) {
      if (InsideTriangle(x, t, face.normal_w)) {
        inside = true;
        break;
      }
    }
    if (inside) {
      best.face = k;
      best.closest_w = x;
      best.distance_m = std::abs(h);
      best.inside = true;
      best.shared_edge = false;
      double e2 = std::numeric_limits<double>::infinity();
      for (size_t e = 0; e < face.border_w.size(); ++e) {
        if (!face.border_shared[e]) e2 = std::min(e2, SquaredDistanceToSegment(x, face.border_w[e][0], face.border_w[e][1]));
      }
      best.open_border_distance_m = std::sqrt(e2);
      break;  // the remaining faces have |h| >= this distance
    }
    // Outside the polygon: its nearest point lies on the border.
    for (size_t e = 0; e < face.border_w.size(); ++e) {
      const Eigen::Vector3d c = ClosestOnSegment(x, face.border_w[e][0], face.border_w[e][1]);
      const double d = std::sqrt(h * h + (c - x).squaredNorm());
      if (d < best.distance_m) {
        best.face = k;
        best.closest_w = c;
        best.distance_m = d;
        best.inside = false;
        best.shared_edge = face.border_shared[e];
      }
    }
  }
  return best;
}

bool FaceGeometry::Hides(const Eigen::Vector3d& origin_w, const Eigen::Vector3d& p_w,
                         double tolerance_m) const {
  const Eigen::Vector3d ray = p_w - origin_w;
  const double length = ray.norm();
  if (length <= tolerance_m) return false;
  const double t_max = 1.0 - tolerance_m / length;  // along the segment, 0..1
  for (const PlanarFace& face : faces_) {
    const double facing = face.normal_w.dot(ray);
    if (facing >= 0.0) continue;  // seen from behind or edge-on
    const double t = (face.offset_m - face.normal_w.dot(origin_w)) / facing;
    if (t <= 0.0 || t >= t_max) continue;
    const Eigen::Vector3d x = origin_w + t * ray;
    for (const auto& triangle : face.triangles_w) {
      if (InsideTriangle(x, triangle, face.normal_w)) return true;
    }
  }
  return false;
}

}  // namespace robocal::matching_internal
