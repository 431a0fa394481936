// Injecting model extensions into simulated data (docs/discovery.md
// "Simulator injection"), so that discovery can be tested on data with a
// hidden effect: the observed pixels of a Simulation are moved by what the
// effect changes in the functional model (reprojection_cost.h hooks),
//   l' = l + pi(x_true with effect) - pi(x_true)
// which keeps their noise and visibility, and truth.extensions records the
// injected values (truth.json lists them by name).
//
// Besides the library, three effects outside it (never candidates):
//   lens_bump:  a local bump of the lens, a Gaussian displacement of width
//               kLensBumpWidthPx around `centre_px`, radially outwards;
//   joint<i>.cyclic5: delta_i = a sin(5 q_i) (a periodic error of an order
//               the library does not hold);
//   joint<i>.warmup: delta_i = a (1 - exp(-t / kWarmupTimeConstantS)), a
//               thermal warm-up of the joint offset in capture time t (not
//               linear in t: joint<i>.drift.theta explains only part of it).
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/calibration.h"
#include "robocal/simulator.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

constexpr double kLensBumpWidthPx = 150.0;
constexpr double kWarmupTimeConstantS = 600.0;

struct InjectedEffects {
  // Library parameters by full name, e.g. {"joint_elastic.j2", 2e-4}.
  std::map<std::string, double> parameters;
  // Outside the library: lens bump amplitude (px) at a pixel; cyclic5 amplitudes (rad) by joint (1-based).
  double lens_bump_px = 0.0;
  Eigen::Vector2d lens_bump_centre_px = Eigen::Vector2d::Zero();
  std::map<int, double> cyclic5_rad;
  std::map<int, double> warmup_rad;  // joint<i>.warmup amplitudes (rad) by joint (1-based)

  bool Empty() const {
    return parameters.empty() && lens_bump_px == 0.0 && cyclic5_rad.empty() && warmup_rad.empty();
  }
  // q' = q + the joint-space effects outside the library (cyclic5, warmup) at capture time t.
  std::vector<double> EffectiveJoints(const std::vector<double>& q, double time_s) const;
};

// Parses "NAME=VALUE" with NAME a library parameter (joint_elastic.j2), a
// candidate with one parameter (joint2.elastic), joint<i>.drift.<theta|d|a|
// alpha|beta> (rad/s or m/s), lens_bump (px; centre at the image centre),
// joint<i>.cyclic5 or joint<i>.warmup (rad). Error names the item.
Status ParseInjection(const std::string& item, const SystemState& state,
                      InjectedEffects* effects);

// Moves the observed points of `captures` (observations of `simulation`'s
// dataset, e.g. CapturesFromDataset) by the effects, at the true state
// `truth`; image_centre_px is the pixel reference of the pixel effects.
Status InjectEffects(const InjectedEffects& effects, const SystemState& truth,
                     const ProjectiveSensor& sensor, const std::vector<ControlPoint>& points,
                     const Eigen::Vector2d& image_centre_px,
                     std::vector<CaptureObservations>* captures);

// The same on a Simulation: its dataset's points are moved and
// simulation->truth.extensions records the injected library values.
Status InjectEffects(const InjectedEffects& effects, const ProjectiveSensor& sensor,
                     const std::vector<ControlPoint>& points,
                     const Eigen::Vector2d& image_centre_px, Simulation* simulation);

}  // namespace robocal
