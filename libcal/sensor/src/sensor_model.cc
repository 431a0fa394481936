#include "robocal/sensor_model.h"

#include "robocal/target_model.h"

namespace robocal {

bool SensorModel::StartValues(const std::map<std::string, double>& given,
                              std::vector<double>* values, std::string* /*error*/) const {
  values->clear();
  for (const ParameterInfo& info : Parameters()) {
    const auto found = given.find(info.name);
    values->push_back(found == given.end() ? 0.0 : found->second);
  }
  return true;
}

std::unique_ptr<ProjectiveSensor> TakeProjective(std::unique_ptr<SensorModel>* sensor) {
  const ProjectiveSensor* typed = *sensor ? (*sensor)->AsProjective() : nullptr;
  if (typed == nullptr) return nullptr;
  sensor->release();
  return std::unique_ptr<ProjectiveSensor>(const_cast<ProjectiveSensor*>(typed));
}

std::unique_ptr<PointSensor> TakePoint(std::unique_ptr<SensorModel>* sensor) {
  const PointSensor* typed = *sensor ? (*sensor)->AsPoint() : nullptr;
  if (typed == nullptr) return nullptr;
  sensor->release();
  return std::unique_ptr<PointSensor>(const_cast<PointSensor*>(typed));
}

std::unique_ptr<PointTarget> TakePointTarget(std::unique_ptr<TargetModel>* target) {
  const PointTarget* typed = *target ? (*target)->AsPointTarget() : nullptr;
  if (typed == nullptr) return nullptr;
  target->release();
  return std::unique_ptr<PointTarget>(const_cast<PointTarget*>(typed));
}

std::unique_ptr<SurfaceTarget> TakeSurfaceTarget(std::unique_ptr<TargetModel>* target) {
  const SurfaceTarget* typed = *target ? (*target)->AsSurfaceTarget() : nullptr;
  if (typed == nullptr) return nullptr;
  target->release();
  return std::unique_ptr<SurfaceTarget>(const_cast<SurfaceTarget*>(typed));
}

}  // namespace robocal
