// A serial chain as robot description formats give it (URDF): a fixed
// transform before each moving joint, the joint's axis in its own frame, and a
// fixed transform from the last joint to the tip. Fixed joints are folded into
// these transforms. This is the input of the DHHM conversion
// (dhhm_conversion.h; docs/kinematics.md "Robots from URDF").
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/rigid3.h"
#include "robocal/robot_model.h"

namespace robocal {

struct ChainJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  // From the frame of the previous moving joint (the root link for the first)
  // to this joint's frame at reading 0; fixed joints in between folded in.
  Rigid3d T_previous_joint = Rigid3d::Identity();
  // Unit axis in this joint's frame: the rotation axis (revolute) or the
  // sliding direction (prismatic); the reading turns / slides positively about it.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  bool has_limits = false;  // limits of the reading q (rad or m)
  double q_min = 0.0;
  double q_max = 0.0;
  // A URDF mimic joint (<mimic joint multiplier offset>) has no reading of
  // its own: q = mimic_multiplier * q_{mimic_of} + mimic_offset (rad or m),
  // mimic_of the index of the followed moving joint in SerialChain::joints;
  // -1 for a joint with its own reading.
  int mimic_of = -1;
  double mimic_multiplier = 1.0;
  double mimic_offset = 0.0;
};

struct SerialChain {
  std::string name;
  std::string root_link;
  std::string tip_link;
  std::vector<ChainJoint> joints;
  // From the last moving joint's frame to the tip link (fixed joints folded in).
  Rigid3d T_last_tip = Rigid3d::Identity();
};

// The motion of one joint in its own frame:
//   revolute:  M(q) = Rot(axis, q)   (Rodrigues)
//   prismatic: M(q) = Trans(q * axis)
Rigid3d ChainJointMotion(const ChainJoint& joint, double reading);

// Forward kinematics of the chain, root -> tip (the URDF semantics: each
// child link frame = parent frame * origin * M(q)):
//   T_root_tip(q) = prod_k ( T_previous_joint_k * M_k(q_k) ) * T_last_tip
Rigid3d ChainForwardKinematics(const SerialChain& chain, const std::vector<double>& readings);

// T_root_joint_k at reading 0 for every moving joint k (the joint frames of
// the zero configuration), root frame coordinates.
std::vector<Rigid3d> ChainJointFramesAtZero(const SerialChain& chain);

}  // namespace robocal
