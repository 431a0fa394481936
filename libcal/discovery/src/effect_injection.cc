#include "robocal/effect_injection.h"

#include <cmath>

#include "robocal/effect_library.h"
#include "robocal/nominal_model.h"
#include "robocal/parameter_blocks.h"
#include "robocal/reprojection_cost.h"

namespace robocal {
namespace {

// Predicted pixels of one capture at `state` with every extension enabled there.
std::vector<Eigen::Vector2d> Predict(const SystemState& state, const ProjectiveSensor& sensor,
                                     const CaptureObservations& capture,
                                     const std::map<int, Eigen::Vector3d>& p_w, int index) {
  std::vector<Eigen::Vector3d> points;
  for (const ImagePoint& point : capture.points) points.push_back(p_w.at(point.id));
  const std::vector<Eigen::Vector2d> zero(points.size(), Eigen::Vector2d::Zero());
  const std::vector<double> ones(points.size(), 1.0);
  std::unique_ptr<CaptureReprojectionCost> cost =
      capture.joints ? std::make_unique<CaptureReprojectionCost>(&sensor, &state.robot,
                                                                 *capture.joints, points, zero, ones)
                     : std::make_unique<CaptureReprojectionCost>(&sensor, *capture.T_b_t, points,
                                                                 zero, ones);
  cost->SetContext(capture.station, index, capture.time_s.value_or(static_cast<double>(index)));
  std::vector<std::vector<double>> blocks;
  blocks.emplace_back(state.hand_eye.data(), state.hand_eye.data() + kPoseSize);
  const Pose6d& world_base = state.world_base.at(static_cast<size_t>(capture.station));
  blocks.emplace_back(world_base.data(), world_base.data() + kPoseSize);
  if (capture.joints) blocks.push_back(state.offsets);
  blocks.push_back(state.intrinsics);
  for (const auto& kind : ParameterBlockRegistry::Global().Kinds()) {
    const auto values = state.extensions.find(kind->Name());
    if (values == state.extensions.end()) continue;
    const CaptureReprojectionCost::Effect effect =
        CaptureReprojectionCost::Effect::Of(*kind, static_cast<int>(values->second.size()));
    if (!effect.HasHook() || (!capture.joints && effect.OnChain())) continue;
    cost->AddEffect(effect);
    blocks.push_back(values->second);
  }
  std::vector<const double*> pointers;
  for (const std::vector<double>& block : blocks) pointers.push_back(block.data());
  std::vector<double> residuals(2 * points.size());
  cost->Evaluate(pointers.data(), residuals.data(), nullptr);
  std::vector<Eigen::Vector2d> pixels;
  for (size_t k = 0; k < points.size(); ++k) pixels.emplace_back(residuals[2 * k], residuals[2 * k + 1]);
  return pixels;
}

}  // namespace

std::vector<double> InjectedEffects::EffectiveJoints(const std::vector<double>& q,
                                                     double time_s) const {
  std::vector<double> moved = q;
  // The robot stands at q + a sin(5 q) when it reports q.
  for (const auto& [joint, amplitude] : cyclic5_rad) {
    double& q_i = moved[static_cast<size_t>(joint - 1)];
    q_i += amplitude * std::sin(5.0 * q_i);
  }
  // ... and at q + a (1 - exp(-t / T)) after its warm-up.
  for (const auto& [joint, amplitude] : warmup_rad) {
    moved[static_cast<size_t>(joint - 1)] +=
        amplitude * (1.0 - std::exp(-time_s / kWarmupTimeConstantS));
  }
  return moved;
}

Status ParseInjection(const std::string& item, const SystemState& state,
                      InjectedEffects* effects) {
  const size_t equals = item.find('=');
  if (equals == std::string::npos) {
    return Status::Error("--inject \"" + item + "\": expected NAME=VALUE, e.g. joint2.elastic=2e-4");
  }
  const std::string name = item.substr(0, equals);
  double value = 0.0;
  try {
    size_t used = 0;
    value = std::stod(item.substr(equals + 1), &used);
    if (used != item.size() - equals - 1 || !std::isfinite(value)) throw std::invalid_argument("");
  } catch (const std::exception&) {
    return Status::Error("--inject \"" + item + "\": expected a finite number after '='");
  }
  if (name == "lens_bump") {
    effects->lens_bump_px = value;
    return Status::Ok();
  }
  int joint = 0;
  char rest[32] = {0};
  std::string parameter = name;
  if (std::sscanf(name.c_str(), "joint%d.%31s", &joint, rest) == 2) {
    const std::string what = rest;
    const bool outside = what == "cyclic5" || what == "warmup";
    if ((outside || what.rfind("drift.", 0) == 0) &&
        (joint < 1 || joint > state.robot.NumJoints())) {
      return Status::Error("--inject \"" + item + "\": no joint " + std::to_string(joint));
    }
    if (what == "cyclic5") {
      effects->cyclic5_rad[joint] = value;
      return Status::Ok();
    }
    if (what == "warmup") {
      effects->warmup_rad[joint] = value;
      return Status::Ok();
    }
    // joint<i>.drift.<component>: every offset's drift, also those no candidate tests.
    if (what.rfind("drift.", 0) == 0) {
      parameter = "joint_drift.j" + std::to_string(joint) + what.substr(5);
    }
  }
  SystemState all = state;
  Status enabled = EnableEffectLibrary(Eigen::Vector2d::Zero(), &all);
  if (!enabled.ok()) return enabled;
  if (FindNamedValue(parameter, &all) == nullptr || state.extensions.count(name) != 0) {
    parameter.clear();
    for (const Candidate& candidate : LibraryCandidates(all, {})) {
      if (candidate.name == name && !candidate.kind.empty() && candidate.parameters.size() == 1) {
        parameter = candidate.parameters[0];
      }
    }
  }
  const size_t dot = parameter.find('.');
  bool library = false;
  for (const std::string& kind : EffectLibraryKinds()) {
    library |= dot != std::string::npos && parameter.substr(0, dot) == kind;
  }
  if (parameter.empty() || !library) {
    return Status::Error("--inject \"" + item +
                         "\": expected a library parameter (e.g. joint_elastic.j2, "
                         "camera_decentering.P1), a one-parameter candidate (joint2.elastic, "
                         "joint3.scale, camera.shear, joint3.drift.theta), lens_bump, "
                         "joint<i>.cyclic5 or joint<i>.warmup");
  }
  effects->parameters[parameter] = value;
  return Status::Ok();
}

Status InjectEffects(const InjectedEffects& effects, const SystemState& truth,
                     const ProjectiveSensor& sensor, const std::vector<ControlPoint>& points,
                     const Eigen::Vector2d& image_centre_px,
                     std::vector<CaptureObservations>* captures) {
  if (effects.Empty()) return Status::Ok();
  SystemState with = truth;
  Status enabled = EnableEffectLibrary(image_centre_px, &with);
  if (!enabled.ok()) return enabled;
  for (const auto& [name, value] : effects.parameters) {
    double* slot = FindNamedValue(name, &with);
    if (slot == nullptr) return Status::Error("inject: unknown parameter " + name);
    *slot += value;
  }
  SystemState without = truth;
  without.extensions.clear();
  std::map<int, Eigen::Vector3d> p_w;
  for (const ControlPoint& point : points) p_w[point.id] = point.p_w;
  for (size_t j = 0; j < captures->size(); ++j) {
    CaptureObservations& capture = (*captures)[j];
    CaptureObservations moved = capture;
    if (moved.joints) {
      moved.joints = effects.EffectiveJoints(
          *moved.joints, capture.time_s.value_or(static_cast<double>(j)));
    }
    const std::vector<Eigen::Vector2d> base = Predict(without, sensor, capture, p_w, static_cast<int>(j));
    const std::vector<Eigen::Vector2d> shifted = Predict(with, sensor, moved, p_w, static_cast<int>(j));
    for (size_t k = 0; k < capture.points.size(); ++k) {
      Eigen::Vector2d delta = shifted[k] - base[k];
      if (effects.lens_bump_px != 0.0) {
        const Eigen::Vector2d from = base[k] - effects.lens_bump_centre_px;
        const double r = from.norm();
        const double w = std::exp(-0.5 * r * r / (kLensBumpWidthPx * kLensBumpWidthPx));
        if (r > 0.0) delta += effects.lens_bump_px * w * (r / kLensBumpWidthPx) * from / r;
      }
      capture.points[k].p_i += delta;
    }
  }
  return Status::Ok();
}

Status InjectEffects(const InjectedEffects& effects, const ProjectiveSensor& sensor,
                     const std::vector<ControlPoint>& points,
                     const Eigen::Vector2d& image_centre_px, Simulation* simulation) {
  std::vector<CaptureObservations> captures;
  const std::vector<double> times = CaptureTimes(simulation->dataset);
  for (size_t l = 0; l < simulation->dataset.stations.size(); ++l) {
    for (const Capture& capture : simulation->dataset.stations[l].captures) {
      CaptureObservations observations;
      observations.time_s = times[captures.size()];
      observations.station = static_cast<int>(l);
      observations.joints = capture.joints;
      observations.T_b_t = capture.T_b_t;
      observations.points = capture.points;
      captures.push_back(std::move(observations));
    }
  }
  Status status = InjectEffects(effects, simulation->truth, sensor, points, image_centre_px, &captures);
  if (!status.ok()) return status;
  size_t j = 0;
  for (Station& station : simulation->dataset.stations) {
    for (Capture& capture : station.captures) capture.points = captures[j++].points;
  }
  if (!effects.parameters.empty()) {
    Status enabled = EnableEffectLibrary(image_centre_px, &simulation->truth);
    if (!enabled.ok()) return enabled;
    for (const auto& [name, value] : effects.parameters) {
      *FindNamedValue(name, &simulation->truth) += value;
    }
    // Keep only the injected kinds in truth.json.
    for (auto it = simulation->truth.extensions.begin(); it != simulation->truth.extensions.end();) {
      bool injected = false;
      for (const auto& [name, value] : effects.parameters) injected |= name.rfind(it->first + ".", 0) == 0;
      it = injected ? std::next(it) : simulation->truth.extensions.erase(it);
    }
  }
  return Status::Ok();
}

}  // namespace robocal
