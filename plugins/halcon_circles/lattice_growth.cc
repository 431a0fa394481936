// Growth of an identification over the mark lattice (identification.h).
#include <algorithm>
#include <cmath>
#include <deque>
#include <memory>
#include <optional>
#include <unordered_map>
#include <unordered_set>

#include "identification.h"
#include "mark_index.h"
#include "packed_key.h"

namespace robocal::circles {

namespace {

long long LatticeKey(const Eigen::Vector2i& ab) { return PackedKey(ab.x(), ab.y()); }

class Grower {
 public:
  Grower(const CirclePlate& plate, const std::vector<ImageMark>& marks)
      : plate_(plate), marks_(marks) {
    centres_ = MarkCentres(marks);
    index_ = std::make_unique<MarkIndex>(centres_, MarkIndexCellSize(marks));
  }

  void Assign(int mark, const Eigen::Vector2i& ab) {
    mark_at_[LatticeKey(ab)] = mark;
    lattice_of_[mark] = ab;
  }

  // The assigned marks (lattice position q, mark index) in the window
  // |a - a0| <= WindowA, |b - b0| <= WindowB around ab = (a0, b0), ab itself
  // excluded; row by row (b, then a ascending).
  std::vector<std::pair<Eigen::Vector2i, int>> WindowNeighbours(const Eigen::Vector2i& ab) const {
    std::vector<std::pair<Eigen::Vector2i, int>> neighbours;
    for (int db = -plate_.WindowB(); db <= plate_.WindowB(); ++db) {
      for (int da = -plate_.WindowA(); da <= plate_.WindowA(); ++da) {
        if (da == 0 && db == 0) continue;
        const Eigen::Vector2i q = ab + Eigen::Vector2i(da, db);
        const auto it = mark_at_.find(LatticeKey(q));
        if (it != mark_at_.end()) neighbours.emplace_back(q, it->second);
      }
    }
    return neighbours;
  }

  // Local affine (a, b) -> image from the assigned marks in the window around
  // ab (ab itself excluded).
  std::optional<Eigen::Matrix<double, 2, 3>> LocalAffine(const Eigen::Vector2i& ab,
                                                         std::vector<int>* used = nullptr) const {
    std::vector<Eigen::Vector2d> from, to;
    for (const auto& [q, mark] : WindowNeighbours(ab)) {
      from.emplace_back(q.x(), q.y());
      to.push_back(centres_[mark]);
      if (used) used->push_back(mark);
    }
    return FitAffine(from, to);
  }

  // Smallest image step of one lattice neighbour under the affine map.
  double MinStep(const Eigen::Matrix<double, 2, 3>& affine) const {
    double step = 1e300;
    for (const Eigen::Vector2i& o : plate_.NeighbourOffsets()) {
      step = std::min(step, (affine.leftCols<2>() * o.cast<double>()).norm());
    }
    return step;
  }

  void Grow(const Seeds& seeds, Growth* growth) {
    std::deque<Eigen::Vector2i> queue;
    std::vector<double> seed_areas;
    for (const auto& [mark, ab] : seeds) {
      Assign(mark, ab);
      queue.push_back(ab);
      seed_areas.push_back(marks_[mark].area_px);
    }
    const double typical_area = Median(seed_areas);
    std::unordered_set<long long> conflict_positions;
    while (!queue.empty()) {
      const Eigen::Vector2i ab = queue.front();
      queue.pop_front();
      for (const Eigen::Vector2i& o : plate_.NeighbourOffsets()) {
        const Eigen::Vector2i target = ab + o;
        const long long key = LatticeKey(target);
        if (mark_at_.count(key) || conflict_positions.count(key)) continue;
        const auto affine = LocalAffine(target);
        if (!affine) continue;
        const Eigen::Vector2d predicted = (*affine) * Eigen::Vector3d(target.x(), target.y(), 1.0);
        const int found = index_->Nearest(predicted, 0.3 * MinStep(*affine));
        if (found < 0) continue;
        const double area_ratio = marks_[found].area_px / std::max(typical_area, 1.0);
        const bool mark_like = area_ratio > 0.4 && area_ratio < 2.5;
        if (plate_.IdAt(target) < 0 || lattice_of_.count(found)) {
          if (mark_like && !lattice_of_.count(found)) {
            conflict_positions.insert(key);
            ++growth->conflicts;
          }
          continue;
        }
        Assign(found, target);
        queue.push_back(target);
      }
    }
  }

  // Every assigned mark against a homography through its window neighbours:
  // residual above 10 % of the local step rejects the mark.
  void Check(Growth* growth) {
    std::vector<int> rejected;
    for (const auto& [mark, ab] : lattice_of_) {
      std::vector<Eigen::Vector2d> from, to;
      for (const auto& [q, neighbour] : WindowNeighbours(ab)) {
        from.push_back(plate_.PlanePosition(q));
        to.push_back(centres_[neighbour]);
      }
      if (from.size() < 5) continue;  // too few neighbours to judge (corners of partial views)
      const auto h = FitHomography(from, to);
      const auto affine = LocalAffine(ab);
      if (!h || !affine) continue;
      const double residual = (ApplyHomography(*h, plate_.PlanePosition(ab)) - centres_[mark]).norm();
      if (residual > 0.1 * MinStep(*affine)) rejected.push_back(mark);
    }
    for (int mark : rejected) {
      mark_at_.erase(LatticeKey(lattice_of_[mark]));
      lattice_of_.erase(mark);
    }
    growth->rejected_by_check = static_cast<int>(rejected.size());
  }

  void Finish(Growth* growth) const {
    std::vector<Eigen::Vector2d> from, to;
    for (const auto& [mark, ab] : lattice_of_) {
      growth->assigned.emplace_back(mark, ab);
      const int id = plate_.IdAt(ab);
      if (marks_[mark].has_hole != plate_.HasHole(id)) ++growth->hole_mismatches;
      from.push_back(plate_.PlanePosition(ab));
      to.push_back(centres_[mark]);
    }
    std::sort(growth->assigned.begin(), growth->assigned.end(),
              [](const auto& x, const auto& y) { return x.first < y.first; });
    if (const auto h = FitHomography(from, to)) {
      double sum = 0.0;
      for (size_t i = 0; i < from.size(); ++i) sum += (ApplyHomography(*h, from[i]) - to[i]).squaredNorm();
      growth->homography_rms_px = std::sqrt(sum / from.size());
    }
  }

 private:
  const CirclePlate& plate_;
  const std::vector<ImageMark>& marks_;
  std::vector<Eigen::Vector2d> centres_;
  std::unique_ptr<MarkIndex> index_;
  std::unordered_map<long long, int> mark_at_;
  std::unordered_map<int, Eigen::Vector2i> lattice_of_;
};

}  // namespace

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

std::vector<Eigen::Vector2d> MarkCentres(const std::vector<ImageMark>& marks) {
  std::vector<Eigen::Vector2d> centres;
  centres.reserve(marks.size());
  for (const ImageMark& m : marks) centres.push_back(m.ellipse.centre);
  return centres;
}

double MarkIndexCellSize(const std::vector<ImageMark>& marks) {
  std::vector<double> sizes;
  sizes.reserve(marks.size());
  for (const ImageMark& m : marks) sizes.push_back(m.ellipse.a);
  return 4.0 * std::max(1.0, Median(sizes));
}

Growth GrowLattice(const CirclePlate& plate, const std::vector<ImageMark>& marks, const Seeds& seeds,
                   bool check) {
  Growth growth;
  Grower grower(plate, marks);
  grower.Grow(seeds, &growth);
  if (check) grower.Check(&growth);
  grower.Finish(&growth);
  return growth;
}

}  // namespace robocal::circles
