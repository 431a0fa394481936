// Robot model files (share/robots/*.json; format in docs/kinematics.md):
//
//   {"name": "ur5e", "description": "...",
//    "joints": [{"type": "revolute", "theta_deg": 0, "d": 0.1625, "a": 0,
//                "alpha_deg": 90, "beta_deg": 0}, ...]}
//
// Lengths in m; angles in degrees under "<x>_deg" or in rad under "<x>"
// (one of the two, theta and alpha required, beta optional = 0).
// Optional "joint_coupling": {"matrix", "reading_joints", "offset_deg"}, the
// coupled joints q = C r + q0 (robot_model.h JointCoupling).
// Every error names the file, the JSON path and what was expected, e.g.
//   "ur5e.json: joints[2].alpha_deg: expected a number, got the string \"90\"".
// (The nlohmann-json overload for inline robots lives in src/robot_io_json.h.)
#pragma once

#include <string>

#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal {

// Reads and validates a robot model file; a path ending in ".urdf" is read
// as URDF (urdf_robot.h, the tip being the tree's one leaf).
StatusOr<RobotModel> LoadRobotModel(const std::string& path);

// Parses robot JSON text; `file_for_messages` prefixes every error.
StatusOr<RobotModel> RobotModelFromJsonText(const std::string& text,
                                            const std::string& file_for_messages);

// A built-in model by name, e.g. "ur5e" -> FindShareFile("robots/ur5e.json"),
// else "robots/<name>.urdf" ("panda" -> robots/panda.urdf).
StatusOr<RobotModel> LoadRobotModelByName(const std::string& name);

// The model as JSON text in the file format (degrees for angles), such that
// RobotModelFromJsonText(RobotModelToJson(m)) gives m back (to 1e-15 rad).
std::string RobotModelToJson(const RobotModel& robot);

}  // namespace robocal
