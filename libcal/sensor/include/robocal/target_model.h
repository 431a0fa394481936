// The calibration-target interfaces that target plugins implement
// (docs/plugins.md), one per kind of object:
//   PointTarget    control points with ids, found in images (circle plates,
//                  AprilTag boards): the camera path (paper Section 5);
//   SurfaceTarget  a triangulated surface grouped into planar faces, matched
//                  with point clouds (the CAD frustum): the 3D path (Section 6).
// A plugin's factory returns a TargetModel; the host asks for the kind it
// needs with AsPointTarget() / AsSurfaceTarget() (virtual: no RTTI across
// dlopen). Doubles, Eigen and std types only: they cross dlopen.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robocal {

// The most control points (marks, tag corners) a target definition may
// describe (docs/targets.md); a plugin refuses a larger definition before it
// allocates anything.
constexpr long long kMaxTargetMarks = 1000000;

// A control point of the target in the world (object) frame w, metres.
// `radius` is the radius of a circular mark (0 for corners); it lets the
// host remove the perspective bias of circle centres (paper Section 5.6).
struct ControlPoint {
  int id = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

// An observed control point: id and pixel position (x = column, y = row,
// (0, 0) = centre of the top-left pixel).
struct ImagePoint {
  int id = 0;
  Eigen::Vector2d p_i = Eigen::Vector2d::Zero();
};

// 8-bit grey image, row-major, no padding.
struct GrayImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;
  std::uint8_t at(int x, int y) const { return pixels[static_cast<size_t>(y) * width + x]; }
};

struct Detection {
  bool found = false;
  std::string message;                 // Why nothing was found, or notes.
  std::vector<ImagePoint> points;      // Identified control points.
  // For overlays: one closed polyline (pixels) per mark/tag outline, with the
  // id to draw beside it.
  std::vector<std::vector<Eigen::Vector2d>> outlines;
  std::vector<int> outline_ids;
};

class PointTarget;
class SurfaceTarget;

class TargetModel {
 public:
  virtual ~TargetModel() = default;
  virtual std::string Name() const = 0;
  // The kind-specific interface, or null.
  virtual const PointTarget* AsPointTarget() const { return nullptr; }
  virtual const SurfaceTarget* AsSurfaceTarget() const { return nullptr; }
};

class PointTarget : public TargetModel {
 public:
  const PointTarget* AsPointTarget() const final { return this; }

  virtual const std::vector<ControlPoint>& ControlPoints() const = 0;

  // Planar targets lie in the plane z = 0 of w.
  virtual bool IsPlanar() const { return true; }

  // The side of the plane z_w = 0 that carries the print, i.e. where a camera
  // must be to see the target unmirrored: -1 for z_w < 0 (HALCON's plates:
  // z_w points into the plate and the camera looks along +z_w), +1 for
  // z_w > 0 (Kalibr's AprilGrid). The simulator and the evaluation place
  // their cameras on this side.
  virtual int PrintedSide() const { return -1; }

  // Extent of the plate in w (for rendering and plotting): [x0, x1] x [y0, y1].
  virtual Eigen::Vector4d PlateExtent() const = 0;

  // Reflectance in [0, 1] at plate point (x, y) of w; used by the image
  // simulator. Points outside the plate return a negative value.
  virtual double Reflectance(double x, double y) const = 0;

  // Finds and identifies the control points in an image. A target that is
  // not in the image is a normal outcome: found = false with a message.
  virtual Detection Detect(const GrayImage& image) const = 0;
};

// A planar face of a surface target: the plane n_w . p_w = offset_m (|n_w| = 1,
// pointing out of the object) and the triangles that form it.
struct SurfaceFace {
  std::string name;                 // e.g. "top", "tilted", "frustum_side_2"
  Eigen::Vector3d normal_w = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
  std::vector<int> triangles;       // indices into SurfaceTarget::Triangles()
  bool used_for_calibration = true; // faces the point-to-plane conditions use
};

class SurfaceTarget : public TargetModel {
 public:
  const SurfaceTarget* AsSurfaceTarget() const final { return this; }

  // The triangulated surface in w (metres); triangles counter-clockwise seen
  // from outside.
  virtual const std::vector<Eigen::Vector3d>& Vertices() const = 0;
  virtual const std::vector<Eigen::Vector3i>& Triangles() const = 0;
  // Coplanar triangles grouped into faces; every triangle in exactly one face.
  virtual const std::vector<SurfaceFace>& Faces() const = 0;
};

// Ownership of `*target` as its point / surface interface; null (and
// *target untouched) when it is of the other kind.
std::unique_ptr<PointTarget> TakePointTarget(std::unique_ptr<TargetModel>* target);
std::unique_ptr<SurfaceTarget> TakeSurfaceTarget(std::unique_ptr<TargetModel>* target);

}  // namespace robocal
