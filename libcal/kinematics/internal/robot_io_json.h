// Internal (not installed): robot models from/to nlohmann::json, so that the
// dataset loader can read an inline "robot" object with the same validation
// and messages as a robot file (docs/kinematics.md "Robot file format").
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal {

// `json_path` is the path of `value` inside its document ("" for the top
// level, "robot" for an inline dataset robot); errors read
// "<file_for_messages>: <json_path>.joints[1].d: expected a number, got ...".
StatusOr<RobotModel> RobotModelFromJson(const nlohmann::json& value,
                                        const std::string& file_for_messages,
                                        const std::string& json_path);

nlohmann::json RobotModelToJsonValue(const RobotModel& robot);

}  // namespace robocal
