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

namespace {

// Moves ownership out of `owner` into a pointer of the derived interface that
// `as` (AsProjective, AsPointTarget, ...) names; leaves `owner` untouched and
// returns null when the object is not of that kind.
template <typename Typed, typename Base>
std::unique_ptr<Typed> TakeAs(std::unique_ptr<Base>* owner, const Typed* (Base::*as)() const) {
  const Typed* typed = *owner ? ((**owner).*as)() : nullptr;
  if (typed == nullptr) return nullptr;
  owner->release();
  return std::unique_ptr<Typed>(const_cast<Typed*>(typed));
}

}  // namespace

std::unique_ptr<ProjectiveSensor> TakeProjective(std::unique_ptr<SensorModel>* sensor) {
  return TakeAs(sensor, &SensorModel::AsProjective);
}

std::unique_ptr<PointSensor> TakePoint(std::unique_ptr<SensorModel>* sensor) {
  return TakeAs(sensor, &SensorModel::AsPoint);
}

std::unique_ptr<PointTarget> TakePointTarget(std::unique_ptr<TargetModel>* target) {
  return TakeAs(target, &TargetModel::AsPointTarget);
}

std::unique_ptr<SurfaceTarget> TakeSurfaceTarget(std::unique_ptr<TargetModel>* target) {
  return TakeAs(target, &TargetModel::AsSurfaceTarget);
}

}  // namespace robocal
