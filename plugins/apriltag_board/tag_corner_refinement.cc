// Edge-fit corner refinement (method in tag_corner_refinement.h).
#include "tag_corner_refinement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

namespace robocal::apriltag_board {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Shortest sampled edge span fitted with a quadratic curve [px].
constexpr double kMinCurvedSpanPx = 40.0;

// Bilinear interpolation; NaN outside the pixel centres' hull.
double Sample(const GrayImage& image, const Eigen::Vector2d& p) {
  if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= image.width - 1 && p.y() <= image.height - 1))
    return kNaN;
  const int x = std::min(static_cast<int>(p.x()), image.width - 2);
  const int y = std::min(static_cast<int>(p.y()), image.height - 2);
  const double fx = p.x() - x, fy = p.y() - y;
  return (1 - fy) * ((1 - fx) * image.at(x, y) + fx * image.at(x + 1, y)) +
         fy * ((1 - fx) * image.at(x, y + 1) + fx * image.at(x + 1, y + 1));
}

double Median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// An edge curve: p(s) = o + s d + t(s) n, t(s) = a + b s + c s^2, with n the
// outward normal (away from the tag's centre).
struct EdgeCurve {
  Eigen::Vector2d o, d, n;
  double length = 0.0;
  // cot of the tag's image angle at the start / end corner (0 for 90 deg).
  double cot_start = 0.0, cot_end = 0.0;
  Eigen::Vector3d coeffs = Eigen::Vector3d::Zero();  // a, b, c

  Eigen::Vector2d At(double s) const {
    return o + s * d + (coeffs[0] + coeffs[1] * s + coeffs[2] * s * s) * n;
  }
  Eigen::Vector2d Tangent(double s) const { return d + (coeffs[1] + 2.0 * coeffs[2] * s) * n; }
};

EdgeCurve StraightEdge(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                       const Eigen::Vector2d& centre) {
  EdgeCurve e;
  e.o = from;
  e.length = (to - from).norm();
  e.d = (to - from) / e.length;
  e.n = Eigen::Vector2d(-e.d.y(), e.d.x());
  if (e.n.dot(0.5 * (from + to) - centre) < 0.0) e.n = -e.n;
  return e;
}

// Least-squares fit of t = a + b s + c s^2 (or a line) to (s, t), dropping
// points beyond 3 robust sigmas (at least 0.15 px) once. False if too few.
bool FitEdge(const std::vector<Eigen::Vector2d>& st, bool quadratic, Eigen::Vector3d* coeffs) {
  std::vector<Eigen::Vector2d> points = st;
  for (int round = 0; round < 2; ++round) {
    // A curve only on long edges: the sag of a straight edge's image grows
    // with its length squared (~0.1 px at 100 px), while extrapolating a
    // short edge's curvature to the corners amplifies the sampling error.
    const double span = points.empty() ? 0.0 : points.back().x() - points.front().x();
    const int terms = (quadratic && points.size() >= 12 && span >= kMinCurvedSpanPx) ? 3 : 2;
    if (points.size() < 6) return false;
    Eigen::MatrixXd A(points.size(), terms);
    Eigen::VectorXd b(points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      const double s = points[i].x();
      A(i, 0) = 1.0;
      A(i, 1) = s;
      if (terms == 3) A(i, 2) = s * s;
      b(i) = points[i].y();
    }
    const Eigen::VectorXd x = A.colPivHouseholderQr().solve(b);
    coeffs->setZero();
    coeffs->head(terms) = x;
    if (round == 1) break;
    const Eigen::VectorXd residuals = A * x - b;
    std::vector<double> abs_res(points.size());
    for (size_t i = 0; i < points.size(); ++i) abs_res[i] = std::abs(residuals(i));
    const double limit = std::max(0.15, 3.0 * 1.4826 * Median(abs_res));
    std::vector<Eigen::Vector2d> kept;
    for (size_t i = 0; i < points.size(); ++i)
      if (abs_res[i] <= limit) kept.push_back(points[i]);
    points.swap(kept);
  }
  return true;
}

// Fits one edge. At each sample s the profile u(t) = (I(t) - dark) / (light
// - dark) across the edge, t in [-w, w], locates the edge by its area:
//   t_e = w - integral_{-w}^{w} u(t) dt,
// exact for a step blurred by any kernel narrower than the window (for
// pixel-area sampling the sum of the samples equals the integral, which the
// mid-level crossing of interpolated pixels is not: up to 0.08 px off).
// `cell_across` = a cell's extent across the edge [px]: on a foreshortened
// tag it differs from the cell along the edge (length / cells), and the
// across-edge samples (dark level, window, light level) must stay inside the
// one-cell black border and the white gap.
bool RefineEdge(const GrayImage& image, const CornerRefinementOptions& options, double cell_across,
                EdgeCurve* edge) {
  const double cell_along = edge->length / options.cells_across;
  const double cell = cell_across;
  const double inner = 0.5 * cell;
  const double half_window = std::clamp(0.6 * cell, 1.5, 5.0);
  const double outer = std::max(half_window + 1.0, std::min(1.0 * cell, 0.5 * options.gap_cells * cell));
  // Samples stop a margin before each corner. On a sheared (steep) view the
  // normal through a sample at s from a corner of angle theta crosses the
  // adjacent edge's line (obtuse: into the diagonal Kalibr corner square
  // outside; acute: out of the black border inside) at |t| = s / |cot theta|:
  // s > reach |cot theta| + 1 px keeps the reach of the samples (outward
  // `outer`, inward max(inner, w)) short of that line.
  const double reach_in = std::max(inner, half_window);
  auto corner_margin = [&](double cot) {
    return std::max({0.8 * cell_along, 2.0, std::max(outer * -cot, reach_in * cot) + 1.0});
  };
  const double margin_start = corner_margin(edge->cot_start);
  const double margin_end = corner_margin(edge->cot_end);
  const double span = edge->length - margin_start - margin_end;
  if (span < 4.0 || cell < 2.5 || cell_along < 2.5) return false;
  const double step_s = std::max(1.0, span / 200.0);
  constexpr double kStepT = 0.25;
  const int steps = static_cast<int>(std::ceil(2.0 * half_window / kStepT));
  const double h = 2.0 * half_window / steps;

  // Local dark and light levels, smoothed along the edge (uneven lighting).
  std::vector<double> along, darks, lights;
  int planned = 0, off_image = 0;
  for (double s = margin_start; s <= edge->length - margin_end; s += step_s) {
    const Eigen::Vector2d base = edge->At(s);
    const double dark = Sample(image, base - inner * edge->n);
    double light = Sample(image, base + outer * edge->n);
    // Next to the image border: just beyond the integration window instead.
    if (std::isnan(light)) light = Sample(image, base + (half_window + 1.0) * edge->n);
    ++planned;
    if (std::isnan(dark) || std::isnan(light)) {
      ++off_image;
      continue;
    }
    along.push_back(s);
    darks.push_back(dark);
    lights.push_back(light);
  }
  if (along.size() < 6) return false;
  if (Median(lights) - Median(darks) < 10.0) return false;

  std::vector<Eigen::Vector2d> st;  // in the frame (o, d, n) of the edge
  constexpr int kSmooth = 4;
  const int count = static_cast<int>(along.size());
  for (int i = 0; i < count; ++i) {
    double dark = 0.0, light = 0.0;
    int used = 0;
    for (int j = std::max(0, i - kSmooth); j <= std::min(count - 1, i + kSmooth); ++j, ++used) {
      dark += darks[j];
      light += lights[j];
    }
    dark /= used;
    light /= used;
    if (light - dark < 10.0) continue;
    const Eigen::Vector2d base = edge->At(along[i]);
    double area = 0.0, u_first = 0.0, u_last = 0.0;
    bool inside = true;
    for (int j = 0; j <= steps && inside; ++j) {
      const double value = Sample(image, base + (-half_window + j * h) * edge->n);
      inside = !std::isnan(value);
      const double u = (value - dark) / (light - dark);
      area += (j == 0 || j == steps) ? 0.5 * h * u : h * u;
      if (j == 0) u_first = u;
      u_last = u;
    }
    if (!inside) {
      ++off_image;
      continue;
    }
    // The whole transition must lie inside the window.
    if ( std::abs(u_first) > 0.2 || std::abs(u_last - 1.0) > 0.2) continue;
    const double t_edge = half_window - area;
    if (std::abs(t_edge) > half_window - 0.5) continue;
    const Eigen::Vector2d p = base + t_edge * edge->n - edge->o;
    st.emplace_back(p.dot(edge->d), p.dot(edge->n));
  }
  // An edge running out of the image would extrapolate its corners from a
  // short piece: at most a tenth of the samples may be lost there.
  if (10 * off_image > planned) return false;
  return FitEdge(st, options.quadratic_edges, &edge->coeffs);
}

// Intersection of the end of `a` with the start of `b` by Newton's method on
// a(sa) - b(sb) = 0, started at sa = length of a, sb = 0.
bool IntersectEdges(const EdgeCurve& a, const EdgeCurve& b, Eigen::Vector2d* corner) {
  double sa = a.length, sb = 0.0;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Vector2d f = a.At(sa) - b.At(sb);
    Eigen::Matrix2d J;
    J.col(0) = a.Tangent(sa);
    J.col(1) = -b.Tangent(sb);
    if (std::abs(J.determinant()) < 1e-6) return false;
    const Eigen::Vector2d delta = J.inverse() * f;
    sa -= delta.x();
    sb -= delta.y();
    if (delta.norm() < 1e-10) break;
  }
  *corner = 0.5 * (a.At(sa) + b.At(sb));
  return corner->allFinite();
}

}  // namespace

std::optional<std::array<Eigen::Vector2d, 4>> RefineTagCorners(
    const GrayImage& image, const std::array<Eigen::Vector2d, 4>& corners,
    const CornerRefinementOptions& options) {
  std::array<Eigen::Vector2d, 4> current = corners;
  for (int pass = 0; pass < std::max(1, options.passes); ++pass) {
    const Eigen::Vector2d centre = 0.25 * (current[0] + current[1] + current[2] + current[3]);
    std::array<EdgeCurve, 4> edges;
    for (int k = 0; k < 4; ++k) {
      edges[k] = StraightEdge(current[k], current[(k + 1) % 4], centre);
      if (!(edges[k].length > 0.0)) return std::nullopt;
      auto cot = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        const double sine = std::abs(a.x() * b.y() - a.y() * b.x());
        return sine > 1e-9 ? a.dot(b) / sine : 0.0;
      };
      edges[k].cot_start = cot(edges[k].d, (current[(k + 3) % 4] - current[k]).normalized());
      edges[k].cot_end = cot(-edges[k].d, (current[(k + 2) % 4] - current[(k + 1) % 4]).normalized());
      // Extent across edge k: the adjacent edges projected on its normal.
      const double across = std::min(std::abs((current[(k + 3) % 4] - current[k]).dot(edges[k].n)),
                                     std::abs((current[(k + 2) % 4] - current[(k + 1) % 4]).dot(edges[k].n)));
      if (!RefineEdge(image, options, across / options.cells_across, &edges[k])) return std::nullopt;
    }
    std::array<Eigen::Vector2d, 4> refined;
    for (int k = 0; k < 4; ++k) {
      if (!IntersectEdges(edges[(k + 3) % 4], edges[k], &refined[k])) return std::nullopt;
    }
    current = refined;
  }
  // A corner that moved more than max(3 px, half a cell) from libapriltag's
  // (found on the dilated image, up to ~3 px off on steep views) has locked
  // onto a wrong edge: the tag is dropped.
  // A corner outside the image is extrapolated, not measured: dropped too.
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d& p = current[k];
    if (!(p.x() >= 0.0 && p.y() >= 0.0 && p.x() <= image.width - 1 && p.y() <= image.height - 1))
      return std::nullopt;
    const double side = std::min((corners[k] - corners[(k + 1) % 4]).norm(),
                                 (corners[k] - corners[(k + 3) % 4]).norm());
    if ((current[k] - corners[k]).norm() > std::max(3.0, 0.5 * side / options.cells_across))
      return std::nullopt;
  }
  return current;
}

}  // namespace robocal::apriltag_board
