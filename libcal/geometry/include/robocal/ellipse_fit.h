// Ellipses in the image: the direct least-squares fit of Fitzgibbon, Pilu and
// Fisher (1999) in the numerically stable form of Halir and Flusser (1998),
// used for circular marks (docs/targets.md) and for the perspective bias of
// their centres (robocal/circle_bias.h).
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace robocal {

// An ellipse: centre, semi-axes a >= b > 0, and the angle of the a axis
// against the image x axis (radians). Its boundary is
//   p(t) = centre + a cos(t) u + b sin(t) v,  u = (cos phi, sin phi), v = (-sin phi, cos phi).
struct Ellipse {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double a = 0.0;
  double b = 0.0;
  double phi = 0.0;

  Eigen::Vector2d PointAt(double t) const;
  // Unit outward normal at PointAt(t).
  Eigen::Vector2d NormalAt(double t) const;
  // The parameter t of the boundary point in the direction of `p` seen from the centre
  // (exact for the ellipse's own points, a good start for nearby points).
  double ParameterOf(const Eigen::Vector2d& p) const;
  // Samples n boundary points at equal parameter steps (for outlines).
  std::vector<Eigen::Vector2d> Sample(int n) const;
};

// Fits the conic A x^2 + B xy + C y^2 + D x + E y + F = 0 under the ellipse
// constraint 4AC - B^2 = 1 (Fitzgibbon's direct fit). Needs >= 6 points;
// returns nullopt when they do not determine an ellipse.
std::optional<Ellipse> FitEllipse(const std::vector<Eigen::Vector2d>& points);

// RMS of the algebraic-to-geometric distance approximation |Q(p)| / |grad Q(p)|
// of the points to the ellipse (pixels); a shape check for candidate marks.
double EllipseFitRms(const Ellipse& ellipse, const std::vector<Eigen::Vector2d>& points);

}  // namespace robocal
