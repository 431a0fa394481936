// The rect grid with its origin dot cut by the image border or outside it
// (rect_grid_border.h, docs/targets.md "Origin dot at the image border").
#include "rect_grid_border.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>

#include "mark_index.h"
#include "packed_key.h"

namespace robocal::circles {

namespace {

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

long long LatticeKey(const Eigen::Vector2i& v) { return PackedKey(v.x(), v.y()); }

// The polygon's part on the side n . p <= c of a line.
std::vector<Eigen::Vector2d> ClipHalfPlane(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& n,
                                           double c) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& p = polygon[i];
    const Eigen::Vector2d& q = polygon[(i + 1) % polygon.size()];
    const double dp = n.dot(p) - c, dq = n.dot(q) - c;
    if (dp <= 0.0) out.push_back(p);
    if ((dp < 0.0) != (dq < 0.0) && dp != dq) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

// The size class of the dark region at a grid corner.
enum class CornerDot { kUnknown, kOrigin, kNotOrigin };

// A plate dot predicted in the image: the region of its boundary pixels
// (the circle through the homography, shrunk by the region offset).
struct PredictedDot {
  std::vector<Eigen::Vector2d> polygon;  // not shrunk
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double area_px = 0.0;  // shrunk, unclipped
};

// The lattice over the complete dots, in the coordinates of a virtual grid
// 3 n x 3 n (n = max(cols, rows)) with the same spacing.
class VirtualLattice {
 public:
  VirtualLattice(const CirclePlate& plate, const std::vector<ImageMark>& marks)
      : plate_(plate), marks_(marks), virtual_plate_(VirtualDefinition(plate.definition())) {
    centres_ = MarkCentres(marks);
    std::vector<double> areas;
    for (const ImageMark& m : marks) areas.push_back(m.area_px);
    typical_area_ = Median(areas);
  }

  const CirclePlate& virtual_plate() const { return virtual_plate_; }
  const Growth& growth() const { return growth_; }
  double typical_area() const { return typical_area_; }
  int centre() const { return 3 * std::max(plate_.definition().cols, plate_.definition().rows) / 2; }

  // Grows from the first dots (nearest the centroid of all) with a '+' of
  // four neighbours; keeps the largest growth.
  void Grow() {
    const MarkIndex index(centres_, MarkIndexCellSize(marks_));
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const Eigen::Vector2d& c : centres_) mean += c;
    mean /= std::max<size_t>(1, centres_.size());
    std::vector<std::pair<double, int>> order;
    for (int i = 0; i < static_cast<int>(marks_.size()); ++i) order.emplace_back((centres_[i] - mean).norm(), i);
    std::sort(order.begin(), order.end());
    int dot_like = 0;
    for (const ImageMark& m : marks_) dot_like += IsSmallDot(m) ? 1 : 0;
    int tries = 0;
    for (const auto& [distance, i] : order) {
      if (tries == 8 || static_cast<int>(growth_.assigned.size()) * 5 >= dot_like * 4) break;
      const std::optional<Seeds> seeds = PlusSeeds(index, i);
      if (!seeds) continue;
      ++tries;
      Growth growth = GrowLattice(virtual_plate_, marks_, *seeds, /*check=*/true);
      if (growth.assigned.size() > growth_.assigned.size()) growth_ = std::move(growth);
    }
    for (const auto& [mark, v] : growth_.assigned) {
      mark_at_[LatticeKey(v)] = mark;
      assigned_.emplace_back(v, mark);
    }
  }

  int MarkAt(const Eigen::Vector2i& v) const {
    const auto it = mark_at_.find(LatticeKey(v));
    return it == mark_at_.end() ? -1 : it->second;
  }

  bool IsSmallDot(const ImageMark& m) const {
    const double ratio = m.area_px / std::max(typical_area_, 1.0);
    return ratio > 0.4 && ratio < 2.5;
  }

  // The dot of plate radius `radius` [m] at virtual lattice position v in
  // the image, through a homography fitted to the 12 identified dots
  // nearest to v in the lattice; nullopt if they do not span the plane.
  std::optional<PredictedDot> Predict(const Eigen::Vector2i& v, double radius, double shrink_px) const {
    std::vector<std::pair<int, int>> by_distance;  // squared lattice distance, index into assigned_
    by_distance.reserve(assigned_.size());
    for (size_t i = 0; i < assigned_.size(); ++i) {
      by_distance.emplace_back((assigned_[i].first - v).squaredNorm(), static_cast<int>(i));
    }
    const size_t k = std::min<size_t>(12, by_distance.size());
    std::partial_sort(by_distance.begin(), by_distance.begin() + k, by_distance.end());
    std::vector<Eigen::Vector2d> from, to;
    for (size_t i = 0; i < k; ++i) {
      const auto& [q, mark] = assigned_[by_distance[i].second];
      if (q == v) continue;  // the dot itself does not predict its own area
      from.push_back(virtual_plate_.PlanePosition(q));
      to.push_back(centres_[mark]);
    }
    if (from.size() < 6 || !FitAffine(from, to)) return std::nullopt;
    const std::optional<Eigen::Matrix3d> h = FitHomography(from, to);
    if (!h) return std::nullopt;
    PredictedDot dot;
    const Eigen::Vector2d p = virtual_plate_.PlanePosition(v);
    dot.centre = ApplyHomography(*h, p);
    constexpr int kVertices = 96;
    for (int i = 0; i < kVertices; ++i) {
      const double t = 2.0 * M_PI * i / kVertices;
      dot.polygon.push_back(ApplyHomography(*h, p + radius * Eigen::Vector2d(std::cos(t), std::sin(t))));
    }
    const double inf = std::numeric_limits<double>::infinity();
    const double full = ClippedPolygonArea(dot.polygon, -inf, -inf, inf, inf);
    const double r = std::sqrt(full / M_PI);
    const double scale = r > shrink_px ? (r - shrink_px) / r : 0.0;
    dot.area_px = full * scale * scale;
    for (Eigen::Vector2d& q : dot.polygon) q = dot.centre + scale * (q - dot.centre);
    // The polygon is returned shrunk: it models the region of boundary pixels.
    return dot;
  }

  // The offset between the predicted circles and the regions of the
  // complete small dots: median of sqrt(A_pred / pi) - sqrt(A_region / pi).
  double RegionShrink() const {
    std::vector<double> offsets;
    for (const auto& [v, mark] : assigned_) {
      if (!IsSmallDot(marks_[mark])) continue;
      const std::optional<PredictedDot> dot = Predict(v, plate_.definition().mark_radius, 0.0);
      if (!dot) continue;
      offsets.push_back(std::sqrt(dot->area_px / M_PI) - std::sqrt(marks_[mark].area_px / M_PI));
    }
    return Median(offsets);
  }

  const std::vector<std::pair<Eigen::Vector2i, int>>& assigned() const { return assigned_; }

 private:
  static CircleTargetDefinition VirtualDefinition(const CircleTargetDefinition& def) {
    CircleTargetDefinition v = def;
    v.cols = v.rows = 3 * std::max(def.cols, def.rows);
    v.finders.clear();
    return v;
  }

  // Seeds at a dot whose four nearest neighbours are two opposite pairs
  // (a '+'), all of the size of small dots; the handedness of `front` says
  // which pair is +x.
  std::optional<Seeds> PlusSeeds(const MarkIndex& index, int i) const {
    if (!IsSmallDot(marks_[i])) return std::nullopt;
    const double spacing_px = plate_.definition().spacing / plate_.definition().mark_radius * marks_[i].ellipse.a;
    std::vector<int> near;
    for (int m : index.Within(centres_[i], 1.5 * spacing_px)) {
      if (m != i) near.push_back(m);
      if (near.size() == 4) break;
    }
    if (near.size() < 4) return std::nullopt;
    for (int m : near) {
      if (!IsSmallDot(marks_[m])) return std::nullopt;
    }
    auto d = [&](int m) { return Eigen::Vector2d(centres_[m] - centres_[i]); };
    // Partner of near[0]: the most nearly opposite one.
    int partner = 1;
    for (int k = 2; k < 4; ++k) {
      if ((d(near[k]) + d(near[0])).norm() < (d(near[partner]) + d(near[0])).norm()) partner = k;
    }
    std::vector<int> rest;
    for (int k = 1; k < 4; ++k) {
      if (k != partner) rest.push_back(k);
    }
    const Eigen::Vector2d u = d(near[0]), u_back = d(near[partner]);
    const Eigen::Vector2d w = d(near[rest[0]]), w_back = d(near[rest[1]]);
    if ((u + u_back).norm() > 0.25 * u.norm() || (w + w_back).norm() > 0.25 * w.norm()) return std::nullopt;
    if (std::abs(Cross(u, w)) < 0.5 * u.norm() * w.norm()) return std::nullopt;
    // Seen from the front, +y is counter-clockwise from +x: cross(x_i, y_i) < 0
    // in image coordinates (y down); mirrored for a plate printed on -z.
    const bool u_is_x = (Cross(u, w) < 0.0) == plate_.definition().front_is_positive_z;
    const int x_plus = u_is_x ? near[0] : near[rest[0]], x_minus = u_is_x ? near[partner] : near[rest[1]];
    const int y_plus = u_is_x ? near[rest[0]] : near[0], y_minus = u_is_x ? near[rest[1]] : near[partner];
    const Eigen::Vector2i c(centre(), centre());
    return Seeds{{i, c},
                 {x_plus, c + Eigen::Vector2i(1, 0)},
                 {x_minus, c + Eigen::Vector2i(-1, 0)},
                 {y_plus, c + Eigen::Vector2i(0, 1)},
                 {y_minus, c + Eigen::Vector2i(0, -1)}};
  }

  const CirclePlate& plate_;
  const std::vector<ImageMark>& marks_;
  CirclePlate virtual_plate_;
  std::vector<Eigen::Vector2d> centres_;
  double typical_area_ = 0.0;
  Growth growth_;
  std::unordered_map<long long, int> mark_at_;
  std::vector<std::pair<Eigen::Vector2i, int>> assigned_;  // virtual position, mark
};

// g = R_k v + t, rotations by k * 90 deg in the plane (proper: the
// handedness is already fixed).
Eigen::Matrix2i Rotation(int k) {
  static const Eigen::Matrix2i r[4] = {(Eigen::Matrix2i() << 1, 0, 0, 1).finished(),
                                       (Eigen::Matrix2i() << 0, -1, 1, 0).finished(),
                                       (Eigen::Matrix2i() << -1, 0, 0, -1).finished(),
                                       (Eigen::Matrix2i() << 0, 1, -1, 0).finished()};
  return r[k];
}

struct Placement {
  int k = 0;
  Eigen::Vector2i t = Eigen::Vector2i::Zero();
  int inside = 0;   // dots predicted completely inside the image
  int missing = 0;  // ... of them without a complete dot there
  CornerDot origin_corner = CornerDot::kUnknown;
  bool origin_elsewhere = false;  // an origin-sized dot at another corner
  std::string evidence;           // the areas at the origin corner, for the message
  Eigen::Vector2i Virtual(const Eigen::Vector2i& g) const { return Rotation(k).transpose() * (g - t); }
};

}  // namespace

double ClippedPolygonArea(const std::vector<Eigen::Vector2d>& polygon, double x0, double y0, double x1, double y1,
                          Eigen::Vector2d* centroid) {
  std::vector<Eigen::Vector2d> p = polygon;
  if (std::isfinite(x0)) p = ClipHalfPlane(p, {-1.0, 0.0}, -x0);
  if (std::isfinite(x1)) p = ClipHalfPlane(p, {1.0, 0.0}, x1);
  if (std::isfinite(y0)) p = ClipHalfPlane(p, {0.0, -1.0}, -y0);
  if (std::isfinite(y1)) p = ClipHalfPlane(p, {0.0, 1.0}, y1);
  double twice_area = 0.0;
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& a = p[i];
    const Eigen::Vector2d& b = p[(i + 1) % p.size()];
    const double c = Cross(a, b);
    twice_area += c;
    weighted += c * (a + b);
  }
  if (centroid != nullptr) {
    *centroid = std::abs(twice_area) > 1e-12 ? Eigen::Vector2d(weighted / (3.0 * twice_area))
                                             : Eigen::Vector2d::Zero();
  }
  return 0.5 * std::abs(twice_area);
}

Identification IdentifyRectGridAtBorder(const CirclePlate& plate, const std::vector<ImageMark>& marks,
                                        const std::vector<BorderRegion>& border_regions, int image_width,
                                        int image_height) {
  Identification result;
  const CircleTargetDefinition& def = plate.definition();
  const std::string grid = std::to_string(def.cols) + " x " + std::to_string(def.rows) + " grid";
  VirtualLattice lattice(plate, marks);
  lattice.Grow();
  const int grown = static_cast<int>(lattice.assigned().size());
  if (grown < 6) {
    result.message = std::to_string(marks.size()) + " dots but no larger origin dot among them, and no dot " +
                     "lattice around which to look for it at the image border";
    return result;
  }
  const double shrink_px = lattice.RegionShrink();
  const double expected_ratio = std::pow(def.origin_dot_radius / def.mark_radius, 2);
  const double x_max = image_width - 1.0, y_max = image_height - 1.0;

  // Predictions per virtual position, once: the small dot and, at corners,
  // the origin dot.
  std::unordered_map<long long, std::optional<PredictedDot>> small_cache;
  auto predict_small = [&](const Eigen::Vector2i& v) -> const std::optional<PredictedDot>& {
    const long long key = LatticeKey(v);
    auto it = small_cache.find(key);
    if (it == small_cache.end()) it = small_cache.emplace(key, lattice.Predict(v, def.mark_radius, shrink_px)).first;
    return it->second;
  };
  auto completely_inside = [&](const PredictedDot& dot) {
    // The unshrunk region with 1.5 px to spare for the prediction error
    // beyond the 2 px within which extraction counts a region as cut.
    for (const Eigen::Vector2d& q : dot.polygon) {
      const Eigen::Vector2d outer = q + (q - dot.centre).normalized() * (shrink_px + 1.5);
      if (outer.x() < 2.0 || outer.y() < 2.0 || outer.x() > x_max - 2.0 || outer.y() > y_max - 2.0) return false;
    }
    return true;
  };
  std::unordered_map<long long, std::pair<CornerDot, std::string>> corner_cache;
  auto classify_corner = [&](const Eigen::Vector2i& v) -> std::pair<CornerDot, std::string> {
    const long long key = LatticeKey(v);
    if (const auto it = corner_cache.find(key); it != corner_cache.end()) return it->second;
    std::pair<CornerDot, std::string> verdict{CornerDot::kUnknown, "no prediction"};
    const int mark = lattice.MarkAt(v);
    if (mark >= 0) {
      const double ratio = marks[mark].area_px / std::max(lattice.typical_area(), 1.0);
      verdict = {ratio > std::sqrt(expected_ratio) && ratio < 2.0 * expected_ratio ? CornerDot::kOrigin
                                                                                    : CornerDot::kNotOrigin,
                 "complete dot of " + std::to_string(ratio) + " x the small dots' area"};
    } else {
      const std::optional<PredictedDot>& small = predict_small(v);
      const std::optional<PredictedDot> origin = lattice.Predict(v, def.origin_dot_radius, shrink_px);
      if (small && origin) {
        Eigen::Vector2d small_centroid, origin_centroid;
        const double a_s = ClippedPolygonArea(small->polygon, 0.0, 0.0, x_max, y_max, &small_centroid);
        const double a_o = ClippedPolygonArea(origin->polygon, 0.0, 0.0, x_max, y_max, &origin_centroid);
        Eigen::Vector2d low = origin->polygon.front(), high = low;
        for (const Eigen::Vector2d& q : origin->polygon) low = low.cwiseMin(q), high = high.cwiseMax(q);
        const double step_px = std::sqrt(small->area_px / M_PI) * def.spacing / def.mark_radius;
        const BorderRegion* found = nullptr;
        double best = 0.5 * step_px;
        for (const BorderRegion& r : border_regions) {
          if ((r.box_min.array() < low.array() - 3.0).any() || (r.box_max.array() > high.array() + 3.0).any()) continue;
          const double d = std::min((r.centroid - small_centroid).norm(), (r.centroid - origin_centroid).norm());
          if (d < best) best = d, found = &r;
        }
        const std::string areas = "A_o " + std::to_string(a_o) + ", A_s " + std::to_string(a_s) + " px^2";
        constexpr double kMinVisibleArea = 12.0;  // px^2: a region this large is found
        if (a_o < kMinVisibleArea) {
          verdict = {CornerDot::kUnknown, "outside the image"};
        } else if (found != nullptr) {
          const double a_m = found->area_px;
          const std::string text = "region of " + std::to_string(a_m) + " px^2 at the border (" + areas + ")";
          const double d_o = std::abs(std::log(a_m / a_o));
          const double d_s = a_s >= 1.0 ? std::abs(std::log(a_m / a_s)) : std::numeric_limits<double>::infinity();
          if (a_o < 1.5 * a_s) {
            verdict = {CornerDot::kUnknown, text + ", too far cut to tell"};
          } else if (d_o < d_s && a_m > 0.6 * a_o && a_m < 1.6 * a_o) {
            verdict = {CornerDot::kOrigin, text};
          } else if (d_s < d_o && a_m > 0.6 * a_s && a_m < 1.6 * a_s) {
            verdict = {CornerDot::kNotOrigin, text};
          } else {
            verdict = {CornerDot::kUnknown, text + ", neither"};
          }
        } else {
          // Nothing there: an origin dot with this much inside would have
          // been found.
          verdict = {CornerDot::kNotOrigin, "no region at the border (" + areas + ")"};
        }
      }
    }
    corner_cache[key] = verdict;
    return verdict;
  };

  // Every placement of the grid over the lattice.
  std::vector<Placement> placements;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector2i low = Eigen::Vector2i::Constant(std::numeric_limits<int>::max()), high = -low;
    for (const auto& [v, mark] : lattice.assigned()) {
      const Eigen::Vector2i g = Rotation(k) * v;
      low = low.cwiseMin(g);
      high = high.cwiseMax(g);
    }
    for (int tx = -low.x(); tx <= def.cols - 1 - high.x(); ++tx) {
      for (int ty = -low.y(); ty <= def.rows - 1 - high.y(); ++ty) {
        Placement p;
        p.k = k;
        p.t = Eigen::Vector2i(tx, ty);
        for (int row = 0; row < def.rows; ++row) {
          for (int col = 0; col < def.cols; ++col) {
            const Eigen::Vector2i v = p.Virtual({col, row});
            const std::optional<PredictedDot>& dot = predict_small(v);
            if (!dot || !completely_inside(*dot)) continue;
            ++p.inside;
            if (lattice.MarkAt(v) < 0) ++p.missing;
          }
        }
        const std::pair<CornerDot, std::string> origin = classify_corner(p.Virtual({0, 0}));
        p.origin_corner = origin.first;
        p.evidence = origin.second;
        for (const Eigen::Vector2i& g : {Eigen::Vector2i(def.cols - 1, 0), Eigen::Vector2i(0, def.rows - 1),
                                         Eigen::Vector2i(def.cols - 1, def.rows - 1)}) {
          if (classify_corner(p.Virtual(g)).first == CornerDot::kOrigin) p.origin_elsewhere = true;
        }
        placements.push_back(p);
      }
    }
  }
  // A wrong shift leaves a row or column of predicted dots empty; a few
  // dots may be missed by the extraction.
  std::vector<const Placement*> supported, open;
  for (const Placement& p : placements) {
    const bool refuted = p.missing > 1 + p.inside / 50 || p.origin_corner == CornerDot::kNotOrigin ||
                         p.origin_elsewhere;
    if (refuted) continue;
    (p.origin_corner == CornerDot::kOrigin ? supported : open).push_back(&p);
  }
  const Placement* chosen = nullptr;
  std::string how;
  if (supported.size() == 1 && open.empty()) {
    chosen = supported.front();
    how = "origin dot cut by the image border, recognised by its area inside the image (" + chosen->evidence + ")";
  } else if (supported.empty() && open.size() == 1) {
    chosen = open.front();
    how = "origin dot not recognised at its corner (" + chosen->evidence + "), but the only placement of the " +
          grid + " that the visible dots and corners allow puts it there";
  } else if (supported.empty() && open.empty()) {
    result.message = std::to_string(marks.size()) + " dots but no larger origin dot among them, and no placement " +
                     "of the " + grid + " fits the " + std::to_string(grown) + " dots of the lattice";
    return result;
  } else {
    result.message = "origin dot not visible: " + std::to_string(supported.size() + open.size()) +
                     " placements of the " + grid + " fit the " + std::to_string(grown) +
                     " visible dots (ambiguous, not identified)";
    return result;
  }
  for (const auto& [v, mark] : lattice.assigned()) {
    const int id = plate.IdAt(Rotation(chosen->k) * v + chosen->t);
    if (id >= 0) result.marks.emplace_back(mark, id);
  }
  result.ok = true;
  result.message = std::to_string(result.marks.size()) + " of " + std::to_string(marks.size()) +
                   " dots identified; " + how;
  return result;
}

}  // namespace robocal::circles
