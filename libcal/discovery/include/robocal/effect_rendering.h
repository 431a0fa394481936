// Rendering images that show injected effects (docs/discovery.md "Simulator
// injection", "In rendered images"): the renderer (image_renderer.h) draws
// the target from a pose through a sensor model; an injected effect enters
// at the hook it belongs to (parameter_blocks.h):
//   joint space   the robot stands at q' = q + delta(q, t) when it reports q:
//                 the image is rendered from T_s_w(q') = T_s_t * T_t_b(q', Delta) * T_b_w
//                 (eq. 19; joint<i>.elastic, .cyclic, .scale, .drift, cyclic5, warmup);
//   sensor space  pixel l = pi(p_s) + delta(pi(p_s)): the renderer's sensor is
//                 InjectedPixelSensor, whose Unproject inverts u = x + delta(x)
//                 by Newton's method before the model's own Unproject
//                 (camera.*, lens_bump);
//   target space  in-plane deformations p_w' = p_w + delta(p_w) (target.scale):
//                 DeformedTarget::Reflectance(x', y') = Reflectance(x, y) of
//                 the undeformed plate, (x, y) solving x' = x + delta(x).
// Out-of-plane target effects (target.bow) cannot be rendered by a renderer
// that intersects rays with the plane z_w = 0: MakeInjectedImageModel refuses
// them with a message.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/effect_injection.h"
#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal {

// The total pixel displacement delta(x) of the sensor-space effects.
using PixelDisplacement = std::function<Eigen::Vector2d(const Eigen::Vector2d& pixel)>;

// A projective sensor whose images carry a pixel displacement:
//   Project(p_s)   = pi(p_s) + delta(pi(p_s))
//   Unproject(u)   = pi^-1(x),  x + delta(x) = u  (Newton, |delta'| < 1 assumed)
// `inner` is not owned and must outlive it.
class InjectedPixelSensor : public ProjectiveSensor {
 public:
  InjectedPixelSensor(const ProjectiveSensor* inner, PixelDisplacement delta);
  std::string Name() const override { return inner_->Name() + "+injected"; }
  std::string DistortionModel() const override { return inner_->DistortionModel(); }
  const std::vector<ParameterInfo>& Parameters() const override { return inner_->Parameters(); }
  int ImageWidth() const override { return inner_->ImageWidth(); }
  int ImageHeight() const override { return inner_->ImageHeight(); }
  bool Project(const double* intrinsics, const Eigen::Vector3d& p_s, Eigen::Vector2d* pixel,
               Eigen::Matrix<double, 2, 3>* d_pixel_d_point,
               Eigen::Matrix<double, 2, Eigen::Dynamic>* d_pixel_d_intrinsics) const override;
  bool Unproject(const double* intrinsics, const Eigen::Vector2d& pixel,
                 Eigen::Vector3d* ray_s) const override;

 private:
  // I + d delta / d x, by central differences (h = 1e-3 px).
  Eigen::Matrix2d DisplacedJacobian(const Eigen::Vector2d& x) const;
  const ProjectiveSensor* inner_;
  PixelDisplacement delta_;
};

// A planar point target whose plate is deformed in its plane by
//   (x', y') = (x, y) + delta(x, y)
// (linear in p: target.scale). Control points and detection are the inner
// target's (the detector reports ids; the moved marks are what it finds).
class DeformedTarget : public PointTarget {
 public:
  using Deformation = std::function<Eigen::Vector2d(const Eigen::Vector2d& xy)>;
  DeformedTarget(const PointTarget* inner, Deformation delta);
  std::string Name() const override { return inner_->Name(); }
  const std::vector<ControlPoint>& ControlPoints() const override { return inner_->ControlPoints(); }
  int PrintedSide() const override { return inner_->PrintedSide(); }
  Eigen::Vector4d PlateExtent() const override { return inner_->PlateExtent(); }
  double Reflectance(double x, double y) const override;
  Detection Detect(const GrayImage& image) const override { return inner_->Detect(image); }

 private:
  const PointTarget* inner_;
  Deformation delta_;
};

// Everything the renderer needs to show `effects` on the true system `truth`.
class InjectedImageModel {
 public:
  // Errors: an effect that cannot be rendered (target.bow), or a library
  // kind that cannot be enabled.
  static StatusOr<std::unique_ptr<InjectedImageModel>> Make(const InjectedEffects& effects,
                                                            const SystemState& truth,
                                                            const ProjectiveSensor& sensor,
                                                            const Eigen::Vector2d& image_centre_px);

  // T_s_w the image is rendered from: the chain at the effective joints q'
  // (joint-space and drift effects at capture time t; cyclic5, warmup) of station `station`,
  // relative to the capture's true pose T_s_w(q) (the simulator's, which may fold fixed
  // parameters into its robot), so that only the effect's change enters:
  //   T_s_w' = T^(q') * T^(q)^-1 * T_s_w(q),  T^ the chain at `truth`
  // (like InjectEffects, which moves the points by pi(with) - pi(without)).
  StatusOr<Rigid3d> SensorFromWorld(int station, const std::vector<double>& joints,
                                    const Rigid3d& T_s_w_true, double time_s) const;
  // The sensor to render through (the given one when no pixel effect is injected).
  const ProjectiveSensor& Sensor() const;
  // The target to render (`target` itself when no target effect is injected);
  // a DeformedTarget owned by this model otherwise. `target` must outlive it.
  const PointTarget& Target(const PointTarget& target);

  bool HasPixelEffect() const { return pixel_sensor_ != nullptr; }
  bool HasTargetEffect() const { return has_target_effect_; }

 private:
  InjectedImageModel() = default;
  InjectedEffects effects_;
  SystemState with_;  // the truth with the library values injected
  const ProjectiveSensor* sensor_ = nullptr;
  std::unique_ptr<InjectedPixelSensor> pixel_sensor_;
  bool has_target_effect_ = false;
  DeformedTarget::Deformation target_deformation_;
  std::unique_ptr<DeformedTarget> target_;
};

}  // namespace robocal
