// The "robot" section of a dataset: a model name from share/robots/ ("ur5e"),
// a robot file (a string with a '/' or ending in ".json" or ".urdf", relative
// to the dataset), a URDF with its tip {"urdf": "arm.urdf", "tip_link": "tool0"},
// or an inline robot object in the robot file format (docs/kinematics.md
// "Robot file format", "Robots from URDF"). Reading and validation are
// robot_io's and urdf_robot's; this file only picks the form and adds the
// dataset context.
#include "dataset_internal.h"
#include "robocal/robot_io.h"
#include "robocal/urdf_robot.h"
#include "robot_io_json.h"

namespace robocal::internal {
namespace {

bool LooksLikePath(const std::string& text) {
  const std::string suffix = ".json";
  return text.find('/') != std::string::npos || IsUrdfPath(text) ||
         (text.size() >= suffix.size() &&
          text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0);
}

// {"urdf": "arm.urdf", "tip_link": "tool0"} (tip_link optional: the one leaf).
Status ReadUrdfRobot(const JsonNode& node, const std::string& base_dir, RobotModel* robot) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"urdf", "tip_link"}));
  std::string file, tip_link;
  ROBOCAL_RETURN_IF_ERROR(ReadExistingFile(node.Field("urdf"), base_dir, &file));
  const JsonNode tip = node.Field("tip_link");
  if (tip.Exists()) {
    ROBOCAL_RETURN_IF_ERROR(tip.ReadString(&tip_link));
    if (tip_link.empty()) return tip.Expected("a link name of the URDF");
  }
  StatusOr<RobotModel> loaded = LoadUrdfRobot(file, tip_link);
  if (!loaded.ok()) return loaded.status().WithPrefix(node.File() + ": " + node.Path() + ": ");
  *robot = std::move(loaded).value();
  return Status::Ok();
}

}  // namespace

Status ReadRobotSection(const JsonNode& node, const std::string& base_dir, RobotModel* robot) {
  if (node.IsObject() && node.Field("urdf").Exists()) return ReadUrdfRobot(node, base_dir, robot);
  if (node.IsObject()) {
    StatusOr<RobotModel> inline_robot = RobotModelFromJson(node.Value(), node.File(), "robot");
    if (!inline_robot.ok()) return inline_robot.status();
    *robot = std::move(inline_robot).value();
    return Status::Ok();
  }
  if (!node.IsString()) {
    return node.Expected("a model name of share/robots/ (e.g. \"ur5e\"), a robot file (.json or "
                         ".urdf), {\"urdf\": file, \"tip_link\": link} or an inline robot object");
  }
  const std::string text = node.Value().get<std::string>();
  StatusOr<RobotModel> loaded = Status::Error("unset");
  if (LooksLikePath(text)) {
    std::string file;
    ROBOCAL_RETURN_IF_ERROR(ReadExistingFile(node, base_dir, &file));
    loaded = LoadRobotModel(file);
  } else {
    loaded = LoadRobotModelByName(text);
  }
  if (!loaded.ok()) return loaded.status().WithPrefix(node.File() + ": " + node.Path() + ": ");
  *robot = std::move(loaded).value();
  return Status::Ok();
}

nlohmann::json RobotToJson(const RobotModel& robot) { return RobotModelToJsonValue(robot); }

}  // namespace robocal::internal
