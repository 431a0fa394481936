// The "sensor", "target" and "calibration" sections of a dataset
// (docs/dataset-format.md).
#include <map>

#include "dataset_internal.h"

namespace robocal::internal {

Status ReadSensorSection(const JsonNode& node, SensorConfig* sensor) {
  // Keys beyond these are the plugin's own settings: kept in config_json.
  if (!node.IsObject()) return node.Expected("an object");
  ROBOCAL_RETURN_IF_ERROR(node.Field("plugin").ReadString(&sensor->plugin));

  const JsonNode size = node.Field("image_size_px");
  if (size.Exists()) {
    if (!size.IsArray() || size.Size() != 2) return size.Expected("[width, height] in pixels");
    ROBOCAL_RETURN_IF_ERROR(size.Element(0).ReadPositiveInt(&sensor->image_width));
    ROBOCAL_RETURN_IF_ERROR(size.Element(1).ReadPositiveInt(&sensor->image_height));
    if (sensor->image_width > kMaxImageSidePx || sensor->image_height > kMaxImageSidePx) {
      return size.Expected("[width, height] of at most " + std::to_string(kMaxImageSidePx) +
                           " px each");
    }
  }
  const JsonNode distortion = node.Field("distortion");
  if (distortion.Exists()) ROBOCAL_RETURN_IF_ERROR(distortion.ReadString(&sensor->distortion));

  const JsonNode start = node.Field("start");
  if (start.Exists()) {
    if (!start.IsObject()) {
      return start.Expected("an object of start values by parameter name, e.g. {\"c\": 0.008}");
    }
    for (const auto& item : start.Value().items()) {
      double value = 0.0;
      ROBOCAL_RETURN_IF_ERROR(start.Field(item.key()).ReadNumber(&value));
      sensor->start[item.key()] = value;
    }
  }
  sensor->config_json = node.Value().dump();
  return Status::Ok();
}

namespace {

// [id, x, y, z] in metres, or {"id": .., "x": .., "y": .., "z": .., "radius": ..}.
Status ReadControlPoint(const JsonNode& node, ControlPoint* point) {
  if (node.IsArray()) {
    if (node.Size() != 4) return node.Expected("[id, x, y, z] (metres)");
    ROBOCAL_RETURN_IF_ERROR(node.Element(0).ReadInt(&point->id));
    for (int axis = 0; axis < 3; ++axis) {
      ROBOCAL_RETURN_IF_ERROR(node.Element(axis + 1).ReadNumber(&point->p_w[axis]));
    }
    return Status::Ok();
  }
  if (!node.IsObject()) {
    return node.Expected("[id, x, y, z] (metres) or {\"id\", \"x\", \"y\", \"z\", \"radius\"}");
  }
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"id", "x", "y", "z", "radius"}));
  ROBOCAL_RETURN_IF_ERROR(node.Field("id").ReadInt(&point->id));
  ROBOCAL_RETURN_IF_ERROR(node.Field("x").ReadNumber(&point->p_w.x()));
  ROBOCAL_RETURN_IF_ERROR(node.Field("y").ReadNumber(&point->p_w.y()));
  ROBOCAL_RETURN_IF_ERROR(node.Field("z").ReadNumber(&point->p_w.z()));
  const JsonNode radius = node.Field("radius");
  if (radius.Exists()) ROBOCAL_RETURN_IF_ERROR(radius.ReadPositiveNumber(&point->radius));
  return Status::Ok();
}

}  // namespace

Status ReadTargetSection(const JsonNode& node, const std::string& base_dir, TargetConfig* target) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"plugin", "definition", "control_points"}));
  const JsonNode plugin = node.Field("plugin");
  const JsonNode definition = node.Field("definition");
  const JsonNode points = node.Field("control_points");
  if (!definition.Exists() && !points.Exists()) {
    return definition.Expected(
        "a target definition file (or target.control_points: [[id, x, y, z], ...])");
  }
  if (plugin.Exists()) ROBOCAL_RETURN_IF_ERROR(plugin.ReadString(&target->plugin));
  if (definition.Exists()) {
    if (!plugin.Exists()) return plugin.Expected("the plugin that reads target.definition");
    ROBOCAL_RETURN_IF_ERROR(ReadExistingFile(definition, base_dir, &target->definition_file));
  }
  if (points.Exists()) {
    if (!points.IsArray() || points.Size() == 0) {
      return points.Expected("a non-empty array of control points [id, x, y, z] (metres)");
    }
    std::map<int, size_t> first_index;
    target->control_points.resize(points.Size());
    for (size_t i = 0; i < points.Size(); ++i) {
      ControlPoint& point = target->control_points[i];
      ROBOCAL_RETURN_IF_ERROR(ReadControlPoint(points.Element(i), &point));
      const auto [it, inserted] = first_index.emplace(point.id, i);
      if (!inserted) {
        const JsonNode id = points.Element(i).IsArray() ? points.Element(i).Element(0)
                                                        : points.Element(i).Field("id");
        return id.Expected("a control point id not used before (also at " + points.Path() + "[" +
                           std::to_string(it->second) + "])");
      }
    }
  }
  return Status::Ok();
}

Status ReadCalibrationSection(const JsonNode& node, JobOptions* options) {
  ROBOCAL_RETURN_IF_ERROR(node.ExpectObject({"fix", "free"}));
  const JsonNode fix = node.Field("fix");
  const JsonNode free = node.Field("free");
  if (fix.Exists()) ROBOCAL_RETURN_IF_ERROR(fix.ReadStringList(&options->fix));
  if (free.Exists()) ROBOCAL_RETURN_IF_ERROR(free.ReadStringList(&options->free));
  for (size_t i = 0; i < options->free.size(); ++i) {
    for (const std::string& fixed : options->fix) {
      if (fixed == options->free[i]) {
        return free.Element(i).Expected("a parameter name that is not also in calibration.fix");
      }
    }
  }
  return Status::Ok();
}

}  // namespace robocal::internal
