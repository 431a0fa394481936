// Rendering injected effects (effect_rendering.h; docs/discovery.md
// "Simulator injection").
#include "robocal/effect_rendering.h"

#include <cmath>
#include <set>

#include <Eigen/LU>

#include "robocal/effect_library.h"
#include "robocal/parameter_blocks.h"
#include "robocal/reprojection_cost.h"

namespace robocal {
namespace {

constexpr int kMaxNewtonSteps = 20;
constexpr double kNewtonTolerancePx = 1e-9;
constexpr double kDifferenceStepPx = 1e-3;

// The kinds whose parameters `effects` sets.
std::set<std::string> InjectedKinds(const InjectedEffects& effects) {
  std::set<std::string> kinds;
  for (const auto& [name, value] : effects.parameters) kinds.insert(name.substr(0, name.find('.')));
  return kinds;
}

}  // namespace

InjectedPixelSensor::InjectedPixelSensor(const ProjectiveSensor* inner, PixelDisplacement delta)
    : inner_(inner), delta_(std::move(delta)) {}

Eigen::Matrix2d InjectedPixelSensor::DisplacedJacobian(const Eigen::Vector2d& x) const {
  Eigen::Matrix2d J = Eigen::Matrix2d::Identity();
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    step[c] = kDifferenceStepPx;
    J.col(c) += (delta_(x + step) - delta_(x - step)) / (2.0 * kDifferenceStepPx);
  }
  return J;
}

bool InjectedPixelSensor::Project(const double* intrinsics, const Eigen::Vector3d& p_s,
                                  Eigen::Vector2d* pixel, Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
                                  Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const {
  Eigen::Vector2d x;
  if (!inner_->Project(intrinsics, p_s, &x, d_pixel_d_point, d_pixel_d_intrinsics)) return false;
  if (d_pixel_d_point != nullptr || d_pixel_d_intrinsics != nullptr) {
    const Eigen::Matrix2d J = DisplacedJacobian(x);
    if (d_pixel_d_point != nullptr) *d_pixel_d_point = J * *d_pixel_d_point;
    if (d_pixel_d_intrinsics != nullptr) *d_pixel_d_intrinsics = J * *d_pixel_d_intrinsics;
  }
  *pixel = x + delta_(x);
  return true;
}

bool InjectedPixelSensor::Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                                    Eigen::Vector3d* ray_s) const {
  // Newton on f(x) = x + delta(x) - u, from x = u - delta(u).
  Eigen::Vector2d x = pixel - delta_(pixel);
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    const Eigen::Vector2d f = x + delta_(x) - pixel;
    if (f.norm() < kNewtonTolerancePx) break;
    const Eigen::Matrix2d J = DisplacedJacobian(x);
    if (std::abs(J.determinant()) < 1e-6) return false;
    x -= J.inverse() * f;
  }
  if (!x.allFinite() || (x + delta_(x) - pixel).norm() > 1e-6) return false;
  return inner_->Unproject(intrinsics, x, ray_s);
}

DeformedTarget::DeformedTarget(const PointTarget* inner, Deformation delta)
    : inner_(inner), delta_(std::move(delta)) {}

double DeformedTarget::Reflectance(double x, double y) const {
  // The undeformed plate point xy with xy + delta(xy) = (x, y): fixed point
  // iteration, a contraction for |d delta / d xy| < 1 (scales of 1e-2).
  const Eigen::Vector2d target(x, y);
  Eigen::Vector2d xy = target;
  for (int step = 0; step < kMaxNewtonSteps; ++step) {
    const Eigen::Vector2d next = target - delta_(xy);
    const bool done = (next - xy).norm() < 1e-12;
    xy = next;
    if (done) break;
  }
  return inner_->Reflectance(xy.x(), xy.y());
}

StatusOr<std::unique_ptr<InjectedImageModel>> InjectedImageModel::Make(
    const InjectedEffects& effects, const SystemState& truth, const ProjectiveSensor& sensor,
    const Eigen::Vector2d& image_centre_px) {
  std::unique_ptr<InjectedImageModel> model(new InjectedImageModel());
  model->effects_ = effects;
  model->sensor_ = &sensor;
  model->with_ = truth;
  model->with_.extensions.clear();
  const std::set<std::string> kinds = InjectedKinds(effects);
  if (!kinds.empty()) {
    // Enable the library, inject, keep only the injected kinds.
    SystemState all = truth;
    all.extensions.clear();
    Status enabled = EnableEffectLibrary(image_centre_px, &all);
    if (!enabled.ok()) return enabled;
    for (const auto& [name, value] : effects.parameters) {
      double* slot = FindNamedValue(name, &all);
      if (slot == nullptr) return Status::Error("inject: unknown parameter " + name);
      *slot += value;
    }
    for (const std::string& kind : kinds) model->with_.extensions[kind] = all.extensions.at(kind);
  }
  std::vector<std::pair<const PixelSpaceEffect*, std::vector<double>>> pixel_effects;
  std::vector<std::pair<const TargetSpaceEffect*, std::vector<double>>> target_effects;
  for (const auto& [kind_name, values] : model->with_.extensions) {
    const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(kind_name);
    if (kind == nullptr) return Status::Error("inject: unknown effect kind " + kind_name);
    if (kind->PixelEffect() != nullptr) pixel_effects.push_back({kind->PixelEffect(), values});
    if (kind->TargetEffect() != nullptr) {
      // In-plane only: the renderer intersects rays with z_w = 0.
      Eigen::Vector3d delta;
      for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, 0.05, 0), Eigen::Vector3d(-0.07, 0.09, 0)}) {
        kind->TargetEffect()->Evaluate(values.data(), p, EffectContext(), &delta, nullptr);
        if (std::abs(delta.z()) > 0.0) {
          return Status::Error("simulate --images: the injected " + kind_name +
                               " moves the target out of its plane, which the renderer "
                               "(rays against the plane z_w = 0) cannot show; inject it "
                               "without --images");
        }
      }
      target_effects.push_back({kind->TargetEffect(), values});
    }
  }
  if (!pixel_effects.empty() || effects.lens_bump_px != 0.0) {
    const double bump = effects.lens_bump_px;
    const Eigen::Vector2d bump_centre = effects.lens_bump_centre_px;
    model->pixel_sensor_ = std::make_unique<InjectedPixelSensor>(
        &sensor, [pixel_effects, bump, bump_centre](const Eigen::Vector2d& pixel) {
          Eigen::Vector2d total = Eigen::Vector2d::Zero(), delta;
          for (const auto& [effect, values] : pixel_effects) {
            effect->Evaluate(values.data(), pixel, EffectContext(), &delta, nullptr, nullptr);
            total += delta;
          }
          if (bump != 0.0) {
            // The lens bump of effect_injection.h.
            const Eigen::Vector2d from = pixel - bump_centre;
            const double r = from.norm();
            const double w = std::exp(-0.5 * r * r / (kLensBumpWidthPx * kLensBumpWidthPx));
            if (r > 0.0) total += bump * w * (r / kLensBumpWidthPx) * from / r;
          }
          return total;
        });
  }
  if (!target_effects.empty()) {
    model->has_target_effect_ = true;
    model->target_deformation_ = [target_effects](const Eigen::Vector2d& xy) {
      Eigen::Vector3d total = Eigen::Vector3d::Zero(), delta;
      for (const auto& [effect, values] : target_effects) {
        effect->Evaluate(values.data(), Eigen::Vector3d(xy.x(), xy.y(), 0.0), EffectContext(),
                         &delta, nullptr);
        total += delta;
      }
      return Eigen::Vector2d(total.x(), total.y());
    };
  }
  return StatusOr<std::unique_ptr<InjectedImageModel>>(std::move(model));
}

StatusOr<Rigid3d> InjectedImageModel::SensorFromWorld(int station, const std::vector<double>& joints,
                                                      const Rigid3d& T_s_w_true,
                                                      double time_s) const {
  if (station < 0 || station >= static_cast<int>(with_.world_base.size())) {
    return Status::Error("inject: no station " + std::to_string(station));
  }
  const auto chain = [&](const std::vector<double>& q, bool with_effects) {
    const std::vector<Eigen::Vector3d> point = {Eigen::Vector3d::Zero()};
    CaptureReprojectionCost cost(sensor_, &with_.robot, q, point, {Eigen::Vector2d::Zero()}, {1.0});
    cost.SetContext(station, 0, time_s);
    std::vector<const double*> blocks = {with_.hand_eye.data(),
                                         with_.world_base[static_cast<size_t>(station)].data(),
                                         with_.offsets.data(), with_.intrinsics.data()};
    for (const auto& [kind_name, values] : with_.extensions) {
      const ParameterBlockKind* kind = ParameterBlockRegistry::Global().Find(kind_name);
      if (!with_effects || kind == nullptr) continue;
      const CaptureReprojectionCost::Effect effect =
          CaptureReprojectionCost::Effect::Of(*kind, static_cast<int>(values.size()));
      if (!effect.OnChain()) continue;  // pixel and target effects: Sensor(), Target()
      cost.AddEffect({effect.joint, nullptr, nullptr, effect.size, effect.kinematic});
      blocks.push_back(values.data());
    }
    return cost.SensorFromWorld(blocks.data());
  };
  // The robot stands at q' when it reports q (cyclic5, warmup; effect_injection.h).
  const std::vector<double> q = effects_.EffectiveJoints(joints, time_s);
  return chain(q, true) * chain(joints, false).Inverse() * T_s_w_true;
}

const ProjectiveSensor& InjectedImageModel::Sensor() const {
  return pixel_sensor_ != nullptr ? *pixel_sensor_ : *sensor_;
}

const PointTarget& InjectedImageModel::Target(const PointTarget& target) {
  if (!has_target_effect_) return target;
  target_ = std::make_unique<DeformedTarget>(&target, target_deformation_);
  return *target_;
}

}  // namespace robocal
