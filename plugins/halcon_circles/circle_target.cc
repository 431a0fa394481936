#include "circle_target.h"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "json_node.h"

namespace robocal::circles {

namespace {

using internal::JsonNode;

Status ParseFinders(const JsonNode& root, CircleTargetDefinition* def) {
  const JsonNode finders = root.Field("finders");
  if (!finders.IsArray() || finders.Size() == 0) {
    return finders.Expected("a non-empty array of finder patterns");
  }
  for (size_t i = 0; i < finders.Size(); ++i) {
    const JsonNode f = finders.Element(i);
    Finder finder;
    if (!f.IsObject() || !f.Field("col").ReadInt(&finder.col).ok() ||
        !f.Field("row").ReadInt(&finder.row).ok()) {
      return f.Expected("an object with integer col and row");
    }
    if (finder.col < 1 || finder.col > def->cols - 2 || finder.row < 1 ||
        finder.row > def->rows - 2) {
      return f.Error("expected an interior mark (all six neighbours on the plate)");
    }
    if (f.Has("centre_hole")) {
      ROBOCAL_RETURN_IF_ERROR(f.Field("centre_hole").ReadBool(&finder.centre_hole));
    }
    const JsonNode holes = f.Field("holes_at_deg");
    if (!holes.IsArray()) return holes.Expected("an array of 4 or 6 of 0, 60, ..., 300");
    for (size_t k = 0; k < holes.Size(); ++k) {
      int deg = -1;
      if (!holes.Element(k).ReadInt(&deg).ok() || deg < 0 || deg % 60 != 0 || deg >= 360 ||
          finder.hole_at[deg / 60]) {
        return holes.Error("expected distinct values of 0, 60, ..., 300");
      }
      finder.hole_at[deg / 60] = true;
    }
    if (holes.Size() != 4 && holes.Size() != 6) {
      return holes.Error("expected 4 or 6 neighbours with holes");
    }
    def->finders.push_back(finder);
  }
  // Each finder must differ from every rotation of every other one, and
  // finder neighbourhoods must not touch (otherwise holes would mix).
  for (size_t i = 0; i < def->finders.size(); ++i) {
    for (size_t k = i + 1; k < def->finders.size(); ++k) {
      const Finder& f = def->finders[i];
      const Finder& g = def->finders[k];
      for (int s = 0; s < 6; ++s) {
        bool same = f.centre_hole == g.centre_hole;
        for (int d = 0; d < 6 && same; ++d) same = f.hole_at[d] == g.hole_at[(d + s) % 6];
        if (same) {
          return finders.Element(k).Error(
              "expected a hole pattern that differs from every rotation of finders[" +
              std::to_string(i) + "]");
        }
      }
      if (std::abs(f.row - g.row) < 4 && std::abs(f.col - g.col) < 4) {
        return finders.Element(k).Error("expected at least 4 rows or columns away from finders[" +
                                        std::to_string(i) + "]");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<CircleTargetDefinition> ParseCircleTarget(const std::string& json_text,
                                                   const std::string& source) {
  StatusOr<nlohmann::json> document = internal::ParseJson(json_text, source);
  ROBOCAL_RETURN_IF_ERROR(document.status());
  const JsonNode root = JsonNode::Root(*document, source);
  if (!root.IsObject()) return Status::Error(source + ": expected a JSON object");
  CircleTargetDefinition def;
  def.name = "halcon_circles";
  if (root.Has("name")) ROBOCAL_RETURN_IF_ERROR(root.Field("name").ReadString(&def.name));
  std::string layout;
  ROBOCAL_RETURN_IF_ERROR(
      root.Field("layout").ReadChoice({"hexagonal", "rect_grid_origin_dot"}, &layout));
  def.layout = layout == "hexagonal" ? CircleLayout::kHexagonal : CircleLayout::kRectGridOriginDot;
  double spacing_mm, diameter_mm, width_mm, height_mm;
  ROBOCAL_RETURN_IF_ERROR(root.Field("marks_per_row").ReadPositiveInt(&def.cols));
  ROBOCAL_RETURN_IF_ERROR(root.Field("rows").ReadPositiveInt(&def.rows));
  ROBOCAL_RETURN_IF_ERROR(root.Field("spacing_mm").ReadPositiveNumber(&spacing_mm));
  ROBOCAL_RETURN_IF_ERROR(root.Field("mark_diameter_mm").ReadPositiveNumber(&diameter_mm));
  ROBOCAL_RETURN_IF_ERROR(root.Field("plate_width_mm").ReadPositiveNumber(&width_mm));
  ROBOCAL_RETURN_IF_ERROR(root.Field("plate_height_mm").ReadPositiveNumber(&height_mm));
  def.spacing = spacing_mm * 1e-3;
  def.mark_radius = diameter_mm * 0.5e-3;
  if (def.cols < 2 || def.rows < 2) {
    return root.Field("rows").Error("expected at least 2 rows of 2 marks");
  }
  if (static_cast<long long>(def.cols) * def.rows > kMaxTargetMarks) {
    return root.Field("rows").Error(
        "expected at most " + std::to_string(kMaxTargetMarks) + " marks (rows x marks_per_row), got " +
        std::to_string(def.rows) + " x " + std::to_string(def.cols));
  }
  std::string front = "+z";
  if (root.Has("front")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("front").ReadChoice({"+z", "-z"}, &front));
  }
  def.front_is_positive_z = front == "+z";

  double max_radius = def.spacing / 2.0;
  if (def.layout == CircleLayout::kHexagonal) {
    double hole_mm;
    ROBOCAL_RETURN_IF_ERROR(root.Field("hole_diameter_mm").ReadPositiveNumber(&hole_mm));
    def.hole_radius = hole_mm * 0.5e-3;
    if (def.hole_radius >= 0.8 * def.mark_radius) {
      return root.Field("hole_diameter_mm").Error("expected at most 0.8 * mark_diameter_mm");
    }
    ROBOCAL_RETURN_IF_ERROR(ParseFinders(root, &def));
  } else {
    double origin_mm;
    ROBOCAL_RETURN_IF_ERROR(root.Field("origin_dot_diameter_mm").ReadPositiveNumber(&origin_mm));
    def.origin_dot_radius = origin_mm * 0.5e-3;
    if (def.origin_dot_radius < 1.2 * def.mark_radius) {
      return root.Field("origin_dot_diameter_mm")
          .Error("expected at least 1.2 * mark_diameter_mm");
    }
    max_radius = std::max(def.mark_radius, def.origin_dot_radius);
  }
  if (def.mark_radius >= def.spacing / 2.0 || max_radius >= 0.9 * def.spacing) {
    return root.Field("mark_diameter_mm")
        .Error("expected marks smaller than spacing_mm (they must not touch)");
  }

  // Plate extent: centred on the mark field unless plate_corner_mm gives the
  // lower-left corner (x0, y0) in w.
  CirclePlate probe_geometry(def);
  Eigen::Vector2d low = Eigen::Vector2d::Constant(1e300), high = -low;
  for (const ControlPoint& cp : probe_geometry.control_points()) {
    low = low.cwiseMin(cp.p_w.head<2>());
    high = high.cwiseMax(cp.p_w.head<2>());
  }
  const Eigen::Vector2d size(width_mm * 1e-3, height_mm * 1e-3);
  Eigen::Vector2d corner = 0.5 * (low + high) - 0.5 * size;
  if (root.Has("plate_corner_mm")) {
    std::vector<double> c;
    if (!root.Field("plate_corner_mm").ReadNumberArray(2, &c).ok()) {
      return root.Field("plate_corner_mm").Expected("[x0, y0], the lower-left plate corner in w");
    }
    corner = Eigen::Vector2d(c[0], c[1]) * 1e-3;
  }
  def.plate_extent << corner.x(), corner.x() + size.x(), corner.y(), corner.y() + size.y();
  const double margin = max_radius;
  if (low.x() - margin < def.plate_extent(0) || high.x() + margin > def.plate_extent(1) ||
      low.y() - margin < def.plate_extent(2) || high.y() + margin > def.plate_extent(3)) {
    return root.Field("plate_width_mm").Error("expected a plate that holds all marks (" +
                                              std::to_string((high.x() - low.x() + 2 * margin) * 1e3) +
                                              " x " +
                                              std::to_string((high.y() - low.y() + 2 * margin) * 1e3) +
                                              " mm)");
  }
  return def;
}

CirclePlate::CirclePlate(CircleTargetDefinition definition) : definition_(std::move(definition)) {
  const CircleTargetDefinition& d = definition_;
  if (d.layout == CircleLayout::kHexagonal) {
    // Rows sqrt(3)/2 spacing apart along +y_w, odd rows shifted by half a
    // spacing along +x_w; the field centred on the origin. Offsets in the
    // directions atan2(y_w, x_w) = 0, 60, ..., 300 degrees.
    const double row_step = d.spacing * std::sqrt(3.0) / 2.0;
    e_a_ = Eigen::Vector2d(d.spacing / 2.0, 0.0);
    e_b_ = Eigen::Vector2d(0.0, row_step);
    origin_ = Eigen::Vector2d(-(2.0 * d.cols - 1.0) * d.spacing / 4.0, -(d.rows - 1) * row_step / 2.0);
    neighbour_offsets_ = {{2, 0}, {1, 1}, {-1, 1}, {-2, 0}, {-1, -1}, {1, -1}};
  } else {
    e_a_ = Eigen::Vector2d(d.spacing, 0.0);
    e_b_ = Eigen::Vector2d(0.0, d.spacing);
    neighbour_offsets_ = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  }
  has_hole_.assign(static_cast<size_t>(d.cols) * d.rows, false);
  for (const Finder& f : d.finders) {
    const Eigen::Vector2i centre(2 * f.col + (f.row & 1), f.row);
    has_hole_[f.row * d.cols + f.col] = f.centre_hole;
    for (int k = 0; k < 6; ++k) {
      if (f.hole_at[k]) has_hole_[IdAt(centre + neighbour_offsets_[k])] = true;
    }
  }
  for (int row = 0; row < d.rows; ++row) {
    for (int col = 0; col < d.cols; ++col) {
      ControlPoint cp;
      cp.id = row * d.cols + col;
      const Eigen::Vector2i ab = LatticeOf(cp.id);
      cp.p_w.head<2>() = PlanePosition(ab);
      cp.radius = (d.layout == CircleLayout::kRectGridOriginDot && cp.id == 0) ? d.origin_dot_radius
                                                                                : d.mark_radius;
      control_points_.push_back(cp);
    }
  }
}

int CirclePlate::IdAt(const Eigen::Vector2i& ab) const {
  const int row = ab.y();
  if (row < 0 || row >= definition_.rows) return -1;
  int col = ab.x();
  if (definition_.layout == CircleLayout::kHexagonal) {
    const int shifted = ab.x() - (row & 1);
    if (shifted < 0 || shifted % 2 != 0) return -1;
    col = shifted / 2;
  }
  if (col < 0 || col >= definition_.cols) return -1;
  return row * definition_.cols + col;
}

Eigen::Vector2i CirclePlate::LatticeOf(int id) const {
  const int row = id / definition_.cols, col = id % definition_.cols;
  if (definition_.layout == CircleLayout::kHexagonal) return {2 * col + (row & 1), row};
  return {col, row};
}

Eigen::Vector2d CirclePlate::PlanePosition(const Eigen::Vector2i& ab) const {
  return origin_ + ab.x() * e_a_ + ab.y() * e_b_;
}

int CirclePlate::WindowA() const { return definition_.layout == CircleLayout::kHexagonal ? 4 : 2; }
int CirclePlate::WindowB() const { return 2; }

double CirclePlate::Reflectance(double x, double y) const {
  const CircleTargetDefinition& d = definition_;
  const Eigen::Vector4d& e = d.plate_extent;
  if (x < e(0) || x > e(1) || y < e(2) || y > e(3)) return -1.0;
  // Nearest mark candidates: the rounded lattice position and its rows around.
  const double bf = (y - origin_.y()) / e_b_.y();
  const int b0 = static_cast<int>(std::lround(bf));
  for (int b = b0 - 1; b <= b0 + 1; ++b) {
    // Hexagonal: the nearest mark of the row; rect grid: also its neighbours
    // (the origin dot may reach past half a spacing).
    int a0, da_max, a_step;
    if (d.layout == CircleLayout::kHexagonal) {
      const double af = (x - origin_.x()) / e_a_.x();
      a0 = 2 * static_cast<int>(std::lround((af - (b & 1)) / 2.0)) + (b & 1);
      da_max = 0;
      a_step = 2;
    } else {
      a0 = static_cast<int>(std::lround((x - origin_.x()) / e_a_.x()));
      da_max = 1;
      a_step = 1;
    }
    for (int a = a0 - da_max * a_step; a <= a0 + da_max * a_step; a += a_step) {
      const int id = IdAt({a, b});
      if (id < 0) continue;
      const double dist = (PlanePosition({a, b}) - Eigen::Vector2d(x, y)).norm();
      if (dist < control_points_[id].radius) {
        if (has_hole_[id] && dist < d.hole_radius) return kPlateReflectance;
        return kMarkReflectance;
      }
    }
  }
  return kPlateReflectance;
}

}  // namespace robocal::circles
