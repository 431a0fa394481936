#include "robocal/surface_index.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace robocal {
namespace {

constexpr int kMaxLeafTriangles = 4;

// Squared distance from p to the box [lo, hi] (0 inside).
double BoxDistanceSquared(const Eigen::Vector3d& p, const Eigen::Vector3d& lo,
                          const Eigen::Vector3d& hi) {
  const Eigen::Vector3d d = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
  return d.squaredNorm();
}

// Slab test: the entry parameter of the ray into the box, if it enters
// within (t_min, t_max).
bool RayHitsBox(const Eigen::Vector3d& origin, const Eigen::Vector3d& inverse_direction,
                const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double t_min, double t_max,
                double* t_enter) {
  double t0 = t_min, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double near = (lo[k] - origin[k]) * inverse_direction[k];
    double far = (hi[k] - origin[k]) * inverse_direction[k];
    if (near > far) std::swap(near, far);
    // NaN (0 * inf: origin on a slab plane, ray parallel) leaves t0/t1 as they are.
    if (near > t0) t0 = near;
    if (far < t1) t1 = far;
    if (t0 > t1) return false;
  }
  *t_enter = t0;
  return true;
}

// Moeller-Trumbore: o + t d = (1 - u - v) a + u b + v c, solved by Cramer's
// rule with e1 = b - a, e2 = c - a, q = d x e2, det = e1 . q. Both sides.
bool RayHitsTriangle(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                     const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     double* t) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d q = direction.cross(e2);
  const double det = e1.dot(q);
  if (det == 0.0) return false;
  const double inverse_det = 1.0 / det;
  const Eigen::Vector3d s = origin - a;
  const double u = s.dot(q) * inverse_det;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d r = s.cross(e1);
  const double v = direction.dot(r) * inverse_det;
  if (v < 0.0 || u + v > 1.0) return false;
  *t = e2.dot(r) * inverse_det;
  return true;
}

}  // namespace

// Regions of p relative to the triangle, in terms of d_k = (p - a) . e and
// the barycentric coordinates (v, w) of its projection: vertex regions where
// both adjacent edge parameters are out of [0, 1], edge regions where the
// barycentric weight of the opposite vertex is negative, else the interior.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double denominator = 1.0 / (va + vb + vc);
  return a + ab * (vb * denominator) + ac * (vc * denominator);
}

SurfaceIndex::SurfaceIndex(const std::vector<Eigen::Vector3d>& vertices,
                           const std::vector<Eigen::Vector3i>& triangles,
                           const std::vector<int>& triangle_face, const std::vector<Face>& faces)
    : vertices_(vertices), triangles_(triangles), triangle_face_(triangle_face), faces_(faces) {
  if (triangles.empty() || triangle_face.size() != triangles.size()) {
    throw std::logic_error("SurfaceIndex: need at least one triangle and one face id per triangle");
  }
  for (size_t k = 0; k < triangles.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      if (triangles[k][j] < 0 || triangles[k][j] >= static_cast<int>(vertices.size())) {
        throw std::logic_error("SurfaceIndex: triangle " + std::to_string(k) +
                               " has a vertex index out of range");
      }
    }
    if (triangle_face[k] < 0 || triangle_face[k] >= static_cast<int>(faces.size())) {
      throw std::logic_error("SurfaceIndex: triangle " + std::to_string(k) +
                             " has a face id out of range");
    }
  }
  std::vector<Eigen::Vector3d> centroids(triangles.size());
  order_.resize(triangles.size());
  for (size_t k = 0; k < triangles.size(); ++k) {
    order_[k] = static_cast<int>(k);
    centroids[k] = (vertices[triangles[k][0]] + vertices[triangles[k][1]] +
                    vertices[triangles[k][2]]) / 3.0;
  }
  nodes_.reserve(2 * triangles.size() / kMaxLeafTriangles + 2);
  Build(0, static_cast<int>(triangles.size()), &centroids);
}

// Top-down: the box of the triangles in order_[begin, end), split at the
// median centroid along the longest axis of the centroids' box.
int SurfaceIndex::Build(int begin, int end, std::vector<Eigen::Vector3d>* centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo, centre_lo = lo, centre_hi = hi;
  for (int k = begin; k < end; ++k) {
    const Eigen::Vector3i& triangle = triangles_[order_[k]];
    for (int j = 0; j < 3; ++j) {
      lo = lo.cwiseMin(vertices_[triangle[j]]);
      hi = hi.cwiseMax(vertices_[triangle[j]]);
    }
    centre_lo = centre_lo.cwiseMin((*centroids)[order_[k]]);
    centre_hi = centre_hi.cwiseMax((*centroids)[order_[k]]);
  }
  nodes_[index].box_min = lo;
  nodes_[index].box_max = hi;
  nodes_[index].begin = begin;
  nodes_[index].end = end;
  if (end - begin <= kMaxLeafTriangles) return index;
  int axis = 0;
  (centre_hi - centre_lo).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + middle, order_.begin() + end,
                   [&](int x, int y) { return (*centroids)[x][axis] < (*centroids)[y][axis]; });
  const int left = Build(begin, middle, centroids);
  const int right = Build(middle, end, centroids);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

std::optional<SurfaceIndex::ClosestHit> SurfaceIndex::Closest(
    const Eigen::Vector3d& p, const ClosestOptions& options) const {
  double best_squared = options.max_distance * options.max_distance;
  if (std::isinf(options.max_distance)) best_squared = std::numeric_limits<double>::infinity();
  int best_triangle = -1;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  // Depth-first, the nearer child first; a box farther than the best so far is skipped.
  int stack[128];
  int size = 0;
  stack[size++] = 0;
  while (size > 0) {
    const Node& node = nodes_[stack[--size]];
    if (BoxDistanceSquared(p, node.box_min, node.box_max) > best_squared) continue;
    if (node.left < 0) {
      for (int k = node.begin; k < node.end; ++k) {
        const int t = order_[k];
        if (options.used_faces_only && !faces_[triangle_face_[t]].used) continue;
        const Eigen::Vector3i& triangle = triangles_[t];
        const Eigen::Vector3d q = ClosestPointOnTriangle(p, vertices_[triangle[0]],
                                                         vertices_[triangle[1]],
                                                         vertices_[triangle[2]]);
        const double squared = (q - p).squaredNorm();
        if (squared <= best_squared && (best_triangle < 0 || squared < best_squared)) {
          best_squared = squared;
          best_triangle = t;
          best_point = q;
        }
      }
      continue;
    }
    const double left = BoxDistanceSquared(p, nodes_[node.left].box_min, nodes_[node.left].box_max);
    const double right =
        BoxDistanceSquared(p, nodes_[node.right].box_min, nodes_[node.right].box_max);
    // Push the farther child first so that the nearer one is visited next.
    if (left < right) {
      stack[size++] = node.right;
      stack[size++] = node.left;
    } else {
      stack[size++] = node.left;
      stack[size++] = node.right;
    }
  }
  if (best_triangle < 0) return std::nullopt;
  ClosestHit hit;
  hit.triangle = best_triangle;
  hit.face = triangle_face_[best_triangle];
  hit.closest_point = best_point;
  hit.distance = std::sqrt(best_squared);
  const Face& face = faces_[hit.face];
  hit.plane_distance = face.normal_w.dot(p) - face.offset;
  return hit;
}

std::optional<SurfaceIndex::RayHit> SurfaceIndex::Raycast(const Eigen::Vector3d& origin,
                                                          const Eigen::Vector3d& direction,
                                                          double t_min, double t_max) const {
  const Eigen::Vector3d inverse_direction = direction.cwiseInverse();
  double best_t = t_max;
  int best_triangle = -1;
  int stack[128];
  int size = 0;
  stack[size++] = 0;
  while (size > 0) {
    const Node& node = nodes_[stack[--size]];
    double t_enter = 0.0;
    if (!RayHitsBox(origin, inverse_direction, node.box_min, node.box_max, t_min, best_t,
                    &t_enter)) {
      continue;
    }
    if (node.left < 0) {
      for (int k = node.begin; k < node.end; ++k) {
        const Eigen::Vector3i& triangle = triangles_[order_[k]];
        double t = 0.0;
        if (RayHitsTriangle(origin, direction, vertices_[triangle[0]], vertices_[triangle[1]],
                            vertices_[triangle[2]], &t) &&
            t > t_min && t < best_t) {
          best_t = t;
          best_triangle = order_[k];
        }
      }
      continue;
    }
    stack[size++] = node.right;
    stack[size++] = node.left;
  }
  if (best_triangle < 0) return std::nullopt;
  return RayHit{best_t, best_triangle, triangle_face_[best_triangle]};
}

}  // namespace robocal
