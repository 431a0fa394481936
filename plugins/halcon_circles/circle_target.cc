#include "circle_target.h"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

namespace robocal::circles {

namespace {

using nlohmann::json;

class Fields {
 public:
  Fields(const json& j, std::string source) : j_(j), source_(std::move(source)) {}

  Status Error(const std::string& key, const std::string& expected) const {
    return Status::Error(source_ + ": " + key + ": expected " + expected);
  }
  bool Has(const std::string& key) const { return j_.contains(key); }

  Status PositiveNumber(const std::string& key, double* value) const {
    if (!j_.contains(key) || !j_[key].is_number() || !(j_[key].get<double>() > 0.0)) {
      return Error(key, "a positive number");
    }
    *value = j_[key].get<double>();
    return Status::Ok();
  }
  Status PositiveInt(const std::string& key, int* value) const {
    if (!j_.contains(key) || !j_[key].is_number_integer() || j_[key].get<int>() <= 0) {
      return Error(key, "a positive integer");
    }
    *value = j_[key].get<int>();
    return Status::Ok();
  }

 private:
  const json& j_;
  std::string source_;
};

Status ParseFinders(const json& j, const std::string& source, CircleTargetDefinition* def) {
  if (!j.contains("finders") || !j["finders"].is_array() || j["finders"].empty()) {
    return Status::Error(source + ": finders: expected a non-empty array of finder patterns");
  }
  for (size_t i = 0; i < j["finders"].size(); ++i) {
    const json& f = j["finders"][i];
    const std::string path = source + ": finders[" + std::to_string(i) + "]";
    if (!f.is_object() || !f.contains("col") || !f["col"].is_number_integer() ||
        !f.contains("row") || !f["row"].is_number_integer()) {
      return Status::Error(path + ": expected an object with integer col and row");
    }
    Finder finder;
    finder.col = f["col"].get<int>();
    finder.row = f["row"].get<int>();
    if (finder.col < 1 || finder.col > def->cols - 2 || finder.row < 1 ||
        finder.row > def->rows - 2) {
      return Status::Error(path + ": expected an interior mark (all six neighbours on the plate)");
    }
    finder.centre_hole = f.value("centre_hole", true);
    if (!f.contains("holes_at_deg") || !f["holes_at_deg"].is_array()) {
      return Status::Error(path + ".holes_at_deg: expected an array of 4 or 6 of 0, 60, ..., 300");
    }
    int count = 0;
    for (const json& angle : f["holes_at_deg"]) {
      const int deg = angle.is_number_integer() ? angle.get<int>() : -1;
      if (deg < 0 || deg % 60 != 0 || deg >= 360 || finder.hole_at[deg / 60]) {
        return Status::Error(path + ".holes_at_deg: expected distinct values of 0, 60, ..., 300");
      }
      finder.hole_at[deg / 60] = true;
      ++count;
    }
    if (count != 4 && count != 6) {
      return Status::Error(path + ".holes_at_deg: expected 4 or 6 neighbours with holes");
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
          return Status::Error(source + ": finders[" + std::to_string(k) +
                               "]: expected a hole pattern that differs from every rotation of "
                               "finders[" + std::to_string(i) + "]");
        }
      }
      if (std::abs(f.row - g.row) < 4 && std::abs(f.col - g.col) < 4) {
        return Status::Error(source + ": finders[" + std::to_string(k) +
                             "]: expected at least 4 rows or columns away from finders[" +
                             std::to_string(i) + "]");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<CircleTargetDefinition> ParseCircleTarget(const std::string& json_text,
                                                   const std::string& source) {
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::exception& e) {
    return Status::Error(source + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) return Status::Error(source + ": expected a JSON object");
  Fields fields(j, source);
  CircleTargetDefinition def;
  def.name = j.value("name", std::string("halcon_circles"));
  const std::string layout = j.value("layout", std::string());
  if (layout == "hexagonal") {
    def.layout = CircleLayout::kHexagonal;
  } else if (layout == "rect_grid_origin_dot") {
    def.layout = CircleLayout::kRectGridOriginDot;
  } else {
    return fields.Error("layout", "\"hexagonal\" or \"rect_grid_origin_dot\"");
  }
  double spacing_mm, diameter_mm, width_mm, height_mm;
  ROBOCAL_RETURN_IF_ERROR(fields.PositiveInt("marks_per_row", &def.cols));
  ROBOCAL_RETURN_IF_ERROR(fields.PositiveInt("rows", &def.rows));
  ROBOCAL_RETURN_IF_ERROR(fields.PositiveNumber("spacing_mm", &spacing_mm));
  ROBOCAL_RETURN_IF_ERROR(fields.PositiveNumber("mark_diameter_mm", &diameter_mm));
  ROBOCAL_RETURN_IF_ERROR(fields.PositiveNumber("plate_width_mm", &width_mm));
  ROBOCAL_RETURN_IF_ERROR(fields.PositiveNumber("plate_height_mm", &height_mm));
  def.spacing = spacing_mm * 1e-3;
  def.mark_radius = diameter_mm * 0.5e-3;
  if (def.cols < 2 || def.rows < 2) return fields.Error("rows", "at least 2 rows of 2 marks");
  const std::string front = j.value("front", std::string("+z"));
  if (front != "+z" && front != "-z") return fields.Error("front", "\"+z\" or \"-z\"");
  def.front_is_positive_z = front == "+z";

  double max_radius = def.spacing / 2.0;
  if (def.layout == CircleLayout::kHexagonal) {
    double hole_mm;
    ROBOCAL_RETURN_IF_ERROR(fields.PositiveNumber("hole_diameter_mm", &hole_mm));
    def.hole_radius = hole_mm * 0.5e-3;
    if (def.hole_radius >= 0.8 * def.mark_radius) {
      return fields.Error("hole_diameter_mm", "at most 0.8 * mark_diameter_mm");
    }
    ROBOCAL_RETURN_IF_ERROR(ParseFinders(j, source, &def));
  } else {
    double origin_mm;
    ROBOCAL_RETURN_IF_ERROR(fields.PositiveNumber("origin_dot_diameter_mm", &origin_mm));
    def.origin_dot_radius = origin_mm * 0.5e-3;
    if (def.origin_dot_radius < 1.2 * def.mark_radius) {
      return fields.Error("origin_dot_diameter_mm", "at least 1.2 * mark_diameter_mm");
    }
    max_radius = std::max(def.mark_radius, def.origin_dot_radius);
  }
  if (def.mark_radius >= def.spacing / 2.0 || max_radius >= 0.9 * def.spacing) {
    return fields.Error("mark_diameter_mm", "marks smaller than spacing_mm (they must not touch)");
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
  if (j.contains("plate_corner_mm")) {
    const json& c = j["plate_corner_mm"];
    if (!c.is_array() || c.size() != 2 || !c[0].is_number() || !c[1].is_number()) {
      return fields.Error("plate_corner_mm", "[x0, y0], the lower-left plate corner in w");
    }
    corner = Eigen::Vector2d(c[0].get<double>(), c[1].get<double>()) * 1e-3;
  }
  def.plate_extent << corner.x(), corner.x() + size.x(), corner.y(), corner.y() + size.y();
  const double margin = max_radius;
  if (low.x() - margin < def.plate_extent(0) || high.x() + margin > def.plate_extent(1) ||
      low.y() - margin < def.plate_extent(2) || high.y() + margin > def.plate_extent(3)) {
    return fields.Error("plate_width_mm", "a plate that holds all marks (" +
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
