#include "robocal/sensor_model.h"

#include <algorithm>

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

bool SensorModel::StartValuesFrom(const std::map<std::string, double>& given,
                                  const std::map<std::string, double>& derived,
                                  const std::vector<std::string>& required,
                                  std::vector<double>* values, std::string* error) const {
  values->clear();
  for (const ParameterInfo& info : Parameters()) {
    if (const auto found = given.find(info.name); found != given.end()) {
      values->push_back(found->second);
    } else if (const auto made = derived.find(info.name); made != derived.end()) {
      values->push_back(made->second);
    } else if (std::find(required.begin(), required.end(), info.name) != required.end()) {
      if (error != nullptr) {
        *error = "sensor.start." + info.name + ": expected a start value (from the data sheet)";
      }
      return false;
    } else {
      values->push_back(0.0);
    }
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
