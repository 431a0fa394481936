#include "hand_eye_import.h"

#include <cmath>
#include <filesystem>
#include <sstream>

namespace robocal::interop_import {

namespace fs = std::filesystem;

std::string RelativeTo(const std::string& path, const std::string& folder) {
  std::error_code error;
  const fs::path absolute = fs::weakly_canonical(fs::absolute(path, error), error);
  const fs::path base = fs::weakly_canonical(fs::absolute(folder, error), error);
  const fs::path relative = absolute.lexically_relative(base);
  return relative.empty() ? absolute.string() : relative.string();
}

std::string Resolve(const std::string& from_file, const std::string& name) {
  const fs::path path(name);
  if (path.is_absolute()) return path.lexically_normal().string();
  return (fs::path(from_file).parent_path() / path).lexically_normal().string();
}

nlohmann::json FlangePoseJson(const Rigid3d& T_b_t) {
  const Pose6d p = PoseFromRigid(T_b_t);
  return {{"tx", p[0]},
          {"ty", p[1]},
          {"tz", p[2]},
          {"alpha_deg", p[3] * 180.0 / M_PI},
          {"beta_deg", p[4] * 180.0 / M_PI},
          {"gamma_deg", p[5] * 180.0 / M_PI}};
}

std::string PoseText(const Rigid3d& pose) {
  const Pose6d p = PoseFromRigid(pose);
  std::ostringstream text;
  text.precision(6);
  text << "(" << p[0] << ", " << p[1] << ", " << p[2] << ") m, (" << p[3] * 180.0 / M_PI << ", "
       << p[4] * 180.0 / M_PI << ", " << p[5] * 180.0 / M_PI << ") deg";
  return text.str();
}

nlohmann::ordered_json CameraStartJson(double fx, double fy, double cx, double cy,
                                       double pixel_pitch) {
  const double sy = pixel_pitch;
  const double c = fy * sy;
  nlohmann::ordered_json start;
  start["c"] = c;
  start["sx"] = c / fx;
  start["sy"] = sy;
  start["cx"] = cx;
  start["cy"] = cy;
  return start;
}

}  // namespace robocal::interop_import
