// Identification of the hexagonal plate through its finder patterns
// (identification.h, docs/targets.md "Identification").
#include <algorithm>
#include <array>
#include <optional>
#include <cmath>
#include <set>
#include <string>
#include <unordered_map>

#include "identification.h"
#include "mark_index.h"

namespace robocal::circles {

namespace {

// A finder seen in the image: its centre mark and the six ring marks in
// increasing image angle atan2(dy, dx) (clockwise on screen, y down).
struct SeenFinder {
  int centre = -1;
  std::array<int, 6> ring{};
  double perimeter_px = 0.0;  // sum of the six ring vector lengths
};

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

// Tries to complete the hexagonal ring of `centre` from two hole vectors d1,
// d2 (60 or 120 degrees apart on the plate); the ring needs six marks at the
// predicted places and >= 4 holes among them.
std::optional<SeenFinder> RingFrom(const std::vector<ImageMark>& marks, const MarkIndex& index,
                                   int centre, const Eigen::Vector2d& d1, const Eigen::Vector2d& d2,
                                   bool d2_at_60) {
  std::array<Eigen::Vector2d, 6> ring_vectors;
  if (d2_at_60) {
    ring_vectors = {d1, d2, d2 - d1, -d1, -d2, d1 - d2};
  } else {
    ring_vectors = {d1, d1 + d2, d2, -d1, -d1 - d2, -d2};
  }
  double min_length = 1e300;
  for (const auto& v : ring_vectors) min_length = std::min(min_length, v.norm());
  const Eigen::Vector2d c = marks[centre].ellipse.centre;
  std::array<std::pair<double, int>, 6> by_angle;
  int holes = 0;
  std::set<int> distinct;
  for (int k = 0; k < 6; ++k) {
    const int m = index.Nearest(c + ring_vectors[k], 0.25 * min_length, centre);
    if (m < 0) return std::nullopt;
    holes += marks[m].has_hole ? 1 : 0;
    distinct.insert(m);
    by_angle[k] = {std::atan2(ring_vectors[k].y(), ring_vectors[k].x()), m};
  }
  if (holes < 4 || distinct.size() != 6) return std::nullopt;
  std::sort(by_angle.begin(), by_angle.end());
  SeenFinder seen;
  seen.centre = centre;
  for (int k = 0; k < 6; ++k) {
    seen.ring[k] = by_angle[k].second;
    seen.perimeter_px += (marks[seen.ring[k]].ellipse.centre - c).norm();
  }
  return seen;
}

std::vector<SeenFinder> FindFinders(const CirclePlate& plate, const std::vector<ImageMark>& marks,
                                    const MarkIndex& index) {
  const double spacing_over_radius = plate.definition().spacing / plate.definition().mark_radius;
  std::vector<SeenFinder> found;
  for (int c = 0; c < static_cast<int>(marks.size()); ++c) {
    // Hole marks around c, within the unforeshortened neighbour distance.
    const double reach = 1.35 * spacing_over_radius * marks[c].ellipse.a;
    std::vector<int> holes;
    for (int m : index.Within(marks[c].ellipse.centre, reach)) {
      if (m != c && marks[m].has_hole) holes.push_back(m);
    }
    if (holes.size() < 4) continue;
    // Every pair of hole vectors in both readings; the true first ring is the
    // most compact one. (A wrong reading, e.g. two holes 120 deg apart taken
    // as 60 deg apart, brings two second-ring marks at sqrt(3) x the spacing
    // and, around a finder with six holes, still four holes.)
    std::optional<SeenFinder> seen;
    auto keep_compact = [&](const std::optional<SeenFinder>& candidate) {
      if (candidate && (!seen || candidate->perimeter_px < seen->perimeter_px)) seen = candidate;
    };
    for (size_t i = 0; i < holes.size(); ++i) {
      for (size_t j = i + 1; j < holes.size(); ++j) {
        const Eigen::Vector2d d1 = marks[holes[i]].ellipse.centre - marks[c].ellipse.centre;
        const Eigen::Vector2d d2 = marks[holes[j]].ellipse.centre - marks[c].ellipse.centre;
        if (std::abs(Cross(d1, d2)) < 0.2 * d1.norm() * d2.norm()) continue;  // (anti)parallel
        keep_compact(RingFrom(marks, index, c, d1, d2, true));
        keep_compact(RingFrom(marks, index, c, d1, d2, false));
      }
    }
    if (seen) found.push_back(*seen);
  }
  return found;
}

struct Hypothesis {
  int finder = 0;
  int rotation = 0;
  int centre_mark = -1;
  Seeds seeds;
  Growth growth;
  // Disagreements with the plate over all identified marks: a hole where the
  // plate has none (or none where it has one), a mark where it has none.
  int Disagreements() const { return growth.hole_mismatches + growth.conflicts; }
  // Fewer disagreements first, then more marks.
  bool BetterThan(const Hypothesis& other) const {
    if (Disagreements() != other.Disagreements()) return Disagreements() < other.Disagreements();
    return growth.assigned.size() > other.growth.assigned.size();
  }
  // Holes are rare and decisive: at most one missed or spurious hole; marks
  // where the plate has none: at most max(2, 2 %).
  bool Consistent() const {
    return growth.assigned.size() >= 7 && growth.hole_mismatches <= 1 &&
           growth.conflicts <= std::max<int>(2, growth.assigned.size() / 50);
  }
};

}  // namespace

Identification IdentifyHexagonal(const CirclePlate& plate, const std::vector<ImageMark>& marks) {
  Identification result;
  if (marks.size() < 7) {
    result.message = "only " + std::to_string(marks.size()) + " marks found";
    return result;
  }
  const std::vector<Eigen::Vector2d> centres = MarkCentres(marks);
  const MarkIndex index(centres, MarkIndexCellSize(marks));
  const std::vector<SeenFinder> seen = FindFinders(plate, marks, index);
  if (seen.empty()) {
    result.message = std::to_string(marks.size()) + " marks but no finder pattern (a mark whose "
                     "six neighbours include 4 or 6 with holes)";
    return result;
  }

  const CircleTargetDefinition& def = plate.definition();
  std::vector<Hypothesis> hypotheses;
  for (const SeenFinder& s : seen) {
    for (size_t f = 0; f < def.finders.size(); ++f) {
      const Finder& finder = def.finders[f];
      if (marks[s.centre].has_hole != finder.centre_hole) continue;
      for (int rotation = 0; rotation < 6; ++rotation) {
        // Plate direction k (atan2(y_w, x_w) = 60 k deg) is ring index
        // (rotation - k) mod 6 when the camera looks from +z_w (the x-y
        // plane appears counter-clockwise on screen, i.e. with decreasing
        // image angle, y down), (rotation + k) mod 6 when it looks from -z_w.
        auto ring_index = [&](int k) {
          return def.front_is_positive_z ? ((rotation - k) % 6 + 6) % 6 : (rotation + k) % 6;
        };
        bool match = true;
        for (int k = 0; k < 6 && match; ++k) {
          match = marks[s.ring[ring_index(k)]].has_hole == finder.hole_at[k];
        }
        if (!match) continue;
        const Eigen::Vector2i centre_ab(2 * finder.col + (finder.row & 1), finder.row);
        Seeds seeds{{s.centre, centre_ab}};
        for (int k = 0; k < 6; ++k) {
          seeds.emplace_back(s.ring[ring_index(k)], centre_ab + plate.NeighbourOffsets()[k]);
        }
        Hypothesis h;
        h.finder = static_cast<int>(f);
        h.rotation = rotation;
        h.centre_mark = s.centre;
        h.seeds = seeds;
        h.growth = GrowLattice(plate, marks, seeds, /*check=*/false);
        hypotheses.push_back(std::move(h));
      }
    }
  }
  // Credible: consistent, and holding at least half of the detected marks of
  // its finder's size (a wrong hypothesis may stall after a few marks with
  // too few conflicts to be caught otherwise).
  auto credible = [&](const Hypothesis& h) {
    if (!h.Consistent()) return false;
    int mark_like = 0;
    for (const ImageMark& m : marks) {
      const double ratio = m.area_px / marks[h.centre_mark].area_px;
      mark_like += (ratio > 0.4 && ratio < 2.5) ? 1 : 0;
    }
    return 2 * static_cast<int>(h.growth.assigned.size()) >= mark_like;
  };
  const Hypothesis* best = nullptr;
  for (const Hypothesis& h : hypotheses) {
    if (credible(h) && (!best || h.BetterThan(*best))) best = &h;
  }
  if (!best) {
    result.message = std::to_string(seen.size()) + " finder pattern(s) seen, but no identification "
                     "is consistent with the plate (holes or marks where the plate has none, or "
                     "most marks left out)";
    return result;
  }
  // Another credible hypothesis that gives any shared mark another id (a
  // second finder, or the same finder in another rotation) and agrees with
  // the plate's holes and extent as well as the best one makes it ambiguous;
  // one with more disagreements is refuted by them.
  std::unordered_map<int, int> best_ids;
  for (const auto& [mark, ab] : best->growth.assigned) best_ids[mark] = plate.IdAt(ab);
  for (const Hypothesis& h : hypotheses) {
    if (&h == best || !credible(h) || h.Disagreements() > best->Disagreements()) continue;
    for (const auto& [mark, ab] : h.growth.assigned) {
      const auto it = best_ids.find(mark);
      if (it == best_ids.end() || it->second == plate.IdAt(ab)) continue;
      result.message = "ambiguous identification: finder " + std::to_string(best->finder) + " (rotation " +
                       std::to_string(best->rotation) + ") and finder " + std::to_string(h.finder) +
                       " (rotation " + std::to_string(h.rotation) + ") both fit (" +
                       std::to_string(best->Disagreements()) + " hole/extent disagreements each)";
      return result;
    }
  }
  // The chosen hypothesis again, now with every mark checked.
  const Growth checked = GrowLattice(plate, marks, best->seeds, /*check=*/true);
  for (const auto& [mark, ab] : checked.assigned) result.marks.emplace_back(mark, plate.IdAt(ab));
  result.ok = true;
  result.message = std::to_string(result.marks.size()) + " of " + std::to_string(marks.size()) +
                   " marks identified through " + std::to_string(seen.size()) +
                   " finder(s); homography RMS " + std::to_string(checked.homography_rms_px) + " px";
  return result;
}

}  // namespace robocal::circles
