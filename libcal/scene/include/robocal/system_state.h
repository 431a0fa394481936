// The full state of a calibrated (or simulated) system: every parameter of
// the paper's vector of unknowns x (eq. 21), estimated or fixed, with the
// names used in result.json and truth.json (docs/conventions.md "Parameter names"):
//
//   joint<i>.theta|d|a|alpha|beta   offsets Delta of eqs. (9)-(13), i from 1
//   hand_eye.tx|ty|tz|alpha|beta|gamma       pose of T_s_t (tool -> sensor)
//   world_base[<l>].tx|ty|tz|alpha|beta|gamma pose of T_b_w for station l, from 0
//   camera.<name>                    interior orientation, names from the sensor plugin
//   <extension>.<component>          model extensions (parameter_blocks.h), when enabled
//
// Values are SI (m, rad, m^-2 ...). The names, units and order come from the
// parameter-block registry (parameter_blocks.h); the grammar is
// parameter_name.h.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"

namespace robocal {

struct SystemState {
  RobotModel robot;                  // nominal model
  std::vector<double> offsets;       // kParametersPerJoint * NumJoints()
  Pose6d hand_eye = Pose6d::Zero();  // T_s_t
  std::vector<Pose6d> world_base;    // T_b_w, one per station
  std::string sensor_plugin;         // e.g. "camera"
  std::string distortion;            // e.g. "division"
  std::vector<std::string> intrinsic_names;  // from SensorModel::Parameters()
  std::vector<std::string> intrinsic_units;  // same order; "" when unknown
  std::vector<double> intrinsics;
  // Same order; true where the sensor keeps the parameter fixed by default.
  // Empty: every parameter is free by default.
  std::vector<bool> intrinsic_fixed_by_default;
  // Values of enabled model-extension blocks, by kind name (parameter_blocks.h).
  std::map<std::string, std::vector<double>> extensions;

  Rigid3d T_s_t() const { return RigidFromPose(hand_eye); }
  Rigid3d T_b_w(int station) const { return RigidFromPose(world_base.at(station)); }
  // T_b_t from the forward kinematics with this state's offsets.
  Rigid3d T_b_t(const std::vector<double>& joints) const;
};

// One named scalar: the unit of an SI value ("m", "rad", "m^-2", "px", ...).
struct NamedValue {
  std::string name;
  double value = 0.0;
  std::string unit;
};

// Flattens a state into named values in the canonical order: joints (1..n,
// theta d a alpha beta), hand_eye, world_base[0..], camera, then the enabled
// extensions in registry order.
std::vector<NamedValue> FlattenState(const SystemState& state);

// Sets the value of `name` in `state`; error names the unknown parameter.
Status SetNamedValue(const std::string& name, double value, SystemState* state);

// Pointer to the scalar named `name` inside `state`, or null. Resizes empty
// offsets to kParametersPerJoint * NumJoints() zeros first.
double* FindNamedValue(const std::string& name, SystemState* state);

// Value of `name`, or an error naming the unknown parameter.
StatusOr<double> GetNamedValue(const std::string& name, const SystemState& state);

// SI unit of a parameter name: "m" or "rad" for joints and poses, the sensor's
// unit (intrinsic_units) for camera.<name>, the extension's unit; "" when unknown.
std::string UnitOfParameter(const std::string& name, const SystemState& state);

// Fills intrinsic_names / intrinsic_units / intrinsic_fixed_by_default from a sensor's parameter list and
// resizes intrinsics (keeping values already there).
void SetIntrinsicLayout(const SensorModel& sensor, SystemState* state);

}  // namespace robocal
