// Entry point of the apriltag_board target plugin (docs/targets-apriltag.md).
#include <exception>

#include "aprilgrid_definition.h"
#include "apriltag_board_target.h"
#include "robocal/plugin_abi.h"

namespace {

robocal::TargetModel* CreateAprilTagBoard(const std::string& config_json, const std::string& base_dir,
                                          std::string* error) {
  auto definition = robocal::apriltag_board::ParseAprilGridDefinition(
      config_json, "apriltag_board definition", base_dir);
  if (!definition.ok()) {
    if (error) *error = definition.message();
    return nullptr;
  }
  try {
    return new robocal::apriltag_board::AprilTagBoardTarget(*definition);
  } catch (const std::exception& e) {
    if (error) *error = std::string("apriltag_board: ") + e.what();
    return nullptr;
  }
}

}  // namespace

ROBOCAL_DEFINE_TARGET_PLUGIN("apriltag_board", "1.0.0",
                             "AprilGrid of tag36h11 tags (Kalibr YAML/JSON), libapriltag + edge-fit corners",
                             &CreateAprilTagBoard)
