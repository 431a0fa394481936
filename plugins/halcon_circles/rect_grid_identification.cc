// Identification of the rectangular grid with one larger origin dot
// (identification.h, docs/targets.md "Identification").
#include <algorithm>
#include <cmath>
#include <string>

#include "identification.h"
#include "mark_index.h"
#include "rect_grid_border.h"

namespace robocal::circles {

namespace {

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

}  // namespace

Identification IdentifyRectGrid(const CirclePlate& plate, const std::vector<ImageMark>& marks,
                                const std::vector<BorderRegion>& border_regions, int image_width,
                                int image_height) {
  Identification result;
  if (marks.size() < 4) {
    result.message = "only " + std::to_string(marks.size()) + " dots found";
    return result;
  }
  const std::vector<Eigen::Vector2d> centres = MarkCentres(marks);
  const MarkIndex index(centres, MarkIndexCellSize(marks));
  const CircleTargetDefinition& def = plate.definition();
  const double expected_ratio = std::pow(def.origin_dot_radius / def.mark_radius, 2);
  const double reach_factor = 2.0 * def.spacing / def.mark_radius;

  // The `count` marks nearest to mark i within `radius` that have its shape:
  // under the local perspective every dot of the grid images as nearly the
  // same ellipse, printed text and other blobs beside the grid do not (axis
  // ratios a/b within 1.5 x + 0.2 of each other).
  const auto neighbours = [&](int i, double radius, size_t count) {
    const auto axis_ratio = [&](int m) { return marks[m].ellipse.a / std::max(marks[m].ellipse.b, 1e-9); };
    std::vector<std::pair<double, int>> by_distance;
    for (int m : index.Within(centres[i], radius)) {
      const double ri = axis_ratio(i), rm = axis_ratio(m);
      if (m != i && rm <= 1.5 * ri + 0.2 && ri <= 1.5 * rm + 0.2) {
        by_distance.emplace_back((centres[m] - centres[i]).squaredNorm(), m);
      }
    }
    std::sort(by_distance.begin(), by_distance.end());
    std::vector<int> nearest;
    for (size_t k = 0; k < by_distance.size() && k < count; ++k) nearest.push_back(by_distance[k].second);
    return nearest;
  };

  // The origin dot: area against the median of its nearest dots; it must
  // stand out by at least halfway (in log) towards the expected ratio.
  std::vector<int> origin_candidates;
  for (int i = 0; i < static_cast<int>(marks.size()); ++i) {
    std::vector<double> near_areas;
    for (int m : neighbours(i, reach_factor * marks[i].ellipse.a, 4)) near_areas.push_back(marks[m].area_px);
    if (near_areas.size() < 2) continue;
    const double ratio = marks[i].area_px / Median(near_areas);
    if (ratio > std::sqrt(expected_ratio) && ratio < 2.0 * expected_ratio) origin_candidates.push_back(i);
  }
  if (origin_candidates.empty()) {
    return IdentifyRectGridAtBorder(plate, marks, border_regions, image_width, image_height);
  }
  if (origin_candidates.size() > 1) {
    result.message = std::to_string(origin_candidates.size()) + " candidates for the origin dot (ambiguous)";
    return result;
  }
  const int origin = origin_candidates.front();

  // The grid's two edges leave the origin corner: the neighbours all lie in a
  // sector < 180 degrees; its bounding directions are the axes.
  std::vector<std::pair<double, int>> around;
  for (int m : neighbours(origin, 1.5 * reach_factor * marks[origin].ellipse.a, 8)) {
    const Eigen::Vector2d d = centres[m] - centres[origin];
    around.emplace_back(std::atan2(d.y(), d.x()), m);
  }
  if (around.size() < 3) {
    result.message = "fewer than 3 dots next to the origin dot";
    return result;
  }
  std::sort(around.begin(), around.end());
  int gap_after = 0;
  double largest_gap = 0.0;
  for (size_t k = 0; k < around.size(); ++k) {
    const double next = k + 1 < around.size() ? around[k + 1].first : around[0].first + 2.0 * M_PI;
    if (next - around[k].first > largest_gap) {
      largest_gap = next - around[k].first;
      gap_after = static_cast<int>(k);
    }
  }
  if (largest_gap < M_PI) {
    result.message = "the origin dot is not at a corner of the dot grid";
    return result;
  }
  // Nearest dot along each bounding direction (within 8 degrees of it).
  auto nearest_along = [&](double angle) {
    int best = -1;
    double best_distance = 1e300;
    for (const auto& [a, m] : around) {
      if (std::abs(std::remainder(a - angle, 2.0 * M_PI)) > 8.0 * M_PI / 180.0) continue;
      const double d = (centres[m] - centres[origin]).norm();
      if (d < best_distance) best_distance = d, best = m;
    }
    return best;
  };
  const int end_a = nearest_along(around[(gap_after + 1) % around.size()].first);
  const int end_b = nearest_along(around[gap_after].first);
  if (end_a < 0 || end_b < 0 || end_a == end_b) {
    result.message = "no grid axes found at the origin dot";
    return result;
  }
  // Handedness: seen from the front, +y is counter-clockwise from +x, i.e.
  // cross(x_i, y_i) < 0 in image coordinates (y down).
  const Eigen::Vector2d u = centres[end_a] - centres[origin], v = centres[end_b] - centres[origin];
  const bool u_is_x = (Cross(u, v) < 0.0) == def.front_is_positive_z;
  const Seeds seeds{{origin, {0, 0}}, {u_is_x ? end_a : end_b, {1, 0}}, {u_is_x ? end_b : end_a, {0, 1}}};
  const Growth growth = GrowLattice(plate, marks, seeds, /*check=*/true);
  const int bad = growth.conflicts;
  if (bad > std::max<int>(2, growth.assigned.size() / 20)) {
    result.message = "dot grid inconsistent with the target (" + std::to_string(bad) +
                     " dots outside the grid next to it)";
    return result;
  }
  // Most dots of the origin dot's size must belong to the grid; a growth that
  // stalls after a few dots started from a wrong origin or wrong axes.
  int dot_like = 0;
  for (const ImageMark& m : marks) {
    const double ratio = m.area_px / marks[seeds[1].first].area_px;
    dot_like += (ratio > 0.4 && ratio < 2.5) ? 1 : 0;
  }
  if (growth.assigned.size() < 6 || 2 * static_cast<int>(growth.assigned.size()) < dot_like) {
    result.message = "only " + std::to_string(growth.assigned.size()) + " of " + std::to_string(dot_like) +
                     " dots identified (origin dot or axes not recognised)";
    return result;
  }
  for (const auto& [mark, ab] : growth.assigned) result.marks.emplace_back(mark, plate.IdAt(ab));
  result.ok = true;
  result.message = std::to_string(result.marks.size()) + " of " + std::to_string(marks.size()) +
                   " dots identified; homography RMS " + std::to_string(growth.homography_rms_px) + " px";
  return result;
}

}  // namespace robocal::circles
