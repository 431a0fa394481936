// The geometry of a circle-mark calibration plate (docs/targets.md):
// a HALCON-style hexagonal plate with finder patterns, or a rectangular grid
// with one larger origin dot. Parsed from the target JSON file.
//
// Marks are addressed by integer lattice coordinates (a, b) whose plate
// position is linear:  p_w = origin + a e_a + b e_b  (z_w = 0, metres).
//   hexagonal:            a = 2 col + (row mod 2), b = row  (origin at the field centre, y_w along the rows)
//   rect_grid_origin_dot: a = col, b = row                  (origin dot at (0, 0))
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal::circles {

enum class CircleLayout { kHexagonal, kRectGridOriginDot };

// A finder pattern of the hexagonal plate: a mark and its six neighbours.
// hole_at[k] tells whether the neighbour in direction atan2(y_w, x_w) =
// 60 k degrees carries a light hole.
struct Finder {
  int col = 0;
  int row = 0;
  bool centre_hole = true;
  std::array<bool, 6> hole_at{};
};

struct CircleTargetDefinition {
  std::string name;
  CircleLayout layout = CircleLayout::kHexagonal;
  int cols = 0;  // marks per row
  int rows = 0;
  double spacing = 0.0;            // distance of neighbouring mark centres [m]
  double mark_radius = 0.0;        // [m]
  double hole_radius = 0.0;        // hexagonal: radius of the light finder holes [m]
  double origin_dot_radius = 0.0;  // rect grid: radius of the origin dot [m]
  Eigen::Vector4d plate_extent = Eigen::Vector4d::Zero();  // x0, x1, y0, y1 [m]
  // The printed face looks towards +z_w (true) or -z_w (HALCON: z_w points
  // into the plate, cameras look along +z_w). Cameras on that side see the
  // plate unmirrored, which fixes the handedness of identification.
  bool front_is_positive_z = true;
  std::vector<Finder> finders;
};

// Parses the target JSON text; `source` (the file name) prefixes errors,
// which name the field and what was expected.
StatusOr<CircleTargetDefinition> ParseCircleTarget(const std::string& json_text,
                                                   const std::string& source);

// The plate: control points, lattice addressing, holes and reflectance.
class CirclePlate {
 public:
  explicit CirclePlate(CircleTargetDefinition definition);

  const CircleTargetDefinition& definition() const { return definition_; }
  const std::vector<ControlPoint>& control_points() const { return control_points_; }

  // Id of the mark at lattice coordinates (a, b), or -1 if there is none.
  int IdAt(const Eigen::Vector2i& ab) const;
  Eigen::Vector2i LatticeOf(int id) const;
  Eigen::Vector2d PlanePosition(const Eigen::Vector2i& ab) const;
  bool HasHole(int id) const { return has_hole_[id]; }
  // Offsets to the nearest neighbours: the hexagonal ones in direction
  // 60 k degrees (k = 0..5), or for the rect grid +x, +y, -x, -y.
  const std::vector<Eigen::Vector2i>& NeighbourOffsets() const { return neighbour_offsets_; }
  // Lattice offsets within which a local affine map is estimated.
  int WindowA() const;
  int WindowB() const;

  // Reflectance at (x, y) of w: 0.1 on marks, 0.9 on the plate and in holes,
  // -1 off the plate.
  double Reflectance(double x, double y) const;

 private:
  CircleTargetDefinition definition_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero(), e_a_ = Eigen::Vector2d::Zero(),
                  e_b_ = Eigen::Vector2d::Zero();
  std::vector<ControlPoint> control_points_;
  std::vector<bool> has_hole_;
  std::vector<Eigen::Vector2i> neighbour_offsets_;
};

constexpr double kMarkReflectance = 0.1;
constexpr double kPlateReflectance = 0.9;

}  // namespace robocal::circles
