#include "robocal/serial_chain.h"

#include <Eigen/Geometry>

#include "robocal/status.h"

namespace robocal {

// M(q) = Rot(axis, q) for a revolute joint, Trans(q * axis) for a prismatic one.
Rigid3d ChainJointMotion(const ChainJoint& joint, double reading) {
  if (joint.type == JointType::kPrismatic) {
    return Rigid3d(Eigen::Matrix3d::Identity(), reading * joint.axis);
  }
  return Rigid3d(Eigen::AngleAxisd(reading, joint.axis).toRotationMatrix(), Eigen::Vector3d::Zero());
}

// T_root_tip(q) = prod_k (T_previous_joint_k * M_k(q_k)) * T_last_tip.
Rigid3d ChainForwardKinematics(const SerialChain& chain, const std::vector<double>& readings) {
  ROBOCAL_CHECK(readings.size() == chain.joints.size(),
                "expected " << chain.joints.size() << " readings, got " << readings.size());
  Rigid3d T = Rigid3d::Identity();
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    T = T * chain.joints[k].T_previous_joint * ChainJointMotion(chain.joints[k], readings[k]);
  }
  return T * chain.T_last_tip;
}

std::vector<Rigid3d> ChainJointFramesAtZero(const SerialChain& chain) {
  std::vector<Rigid3d> frames;
  Rigid3d T = Rigid3d::Identity();
  for (const ChainJoint& joint : chain.joints) {
    T = T * joint.T_previous_joint;
    frames.push_back(T);
  }
  return frames;
}

}  // namespace robocal
