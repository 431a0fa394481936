// Robots from URDF (docs/kinematics.md "Robots from URDF"; the format is ROS's
// http://wiki.ros.org/urdf/XML). Read: <robot name>, <link name>, and
// <joint name type> with <parent link>, <child link>, <origin xyz rpy>,
// <axis xyz>, <limit lower upper> and <mimic>; inertia, visuals, collisions,
// transmissions and other elements are ignored.
//
// The serial chain runs from the root link (the one link that is no joint's
// child) to the tip link (given, or the tree's one leaf). Fixed joints are
// folded into their neighbours; revolute, continuous and prismatic joints
// become the robot's joints (1 to kMaxJoints), revolute and prismatic with
// their <limit>. A floating or planar joint on the chain is refused. A mimic
// joint <mimic joint="j" multiplier="m" offset="o"/> of the chain has no
// reading: q = m q_j + o (o in rad or m), the robot's joint coupling
// (robot_model.h JointCoupling, docs/kinematics.md "Coupled joints"); it must
// follow a moving joint of the chain that is no mimic joint itself.
// The chain is then converted to the nominal DHHM model (dhhm_conversion.h).
// Every error is one line naming the file, the line, the element and the
// expectation, e.g.
//   "arm.urdf: line 12: joint \"elbow\": <origin xyz>: expected three numbers, got \"0 0\"".
#pragma once

#include <string>

#include "robocal/robot_model.h"
#include "robocal/serial_chain.h"
#include "robocal/status.h"

namespace robocal {

// True for a path ending in ".urdf".
bool IsUrdfPath(const std::string& path);

// The chain root -> tip of a URDF document; `tip_link` "" = the one leaf.
StatusOr<SerialChain> SerialChainFromUrdfText(const std::string& text,
                                              const std::string& file_for_messages,
                                              const std::string& tip_link = "");

// The nominal DHHM model of that chain, named after <robot name>.
StatusOr<RobotModel> RobotModelFromUrdfText(const std::string& text,
                                            const std::string& file_for_messages,
                                            const std::string& tip_link = "");

// Reads `path` and converts it (RobotModelFromUrdfText).
StatusOr<RobotModel> LoadUrdfRobot(const std::string& path, const std::string& tip_link = "");

}  // namespace robocal
