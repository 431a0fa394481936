// industrial_calibration data set -> hand-eye-only robocal dataset and the
// halcon_circles definition of its modified circle grid
// (robocal/industrial_calibration_import.h, docs/interop.md).
#include "robocal/industrial_calibration_import.h"

#include <cmath>
#include <filesystem>
#include <utility>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "robocal/file_io.h"
#include "hand_eye_import.h"
#include "yaml_field.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;
using interop_yaml::LoadYamlFile;
using interop_yaml::ReadBool;
using interop_yaml::ReadInteger;
using interop_yaml::ReadNumber;
using interop_yaml::ReadPose;
using interop_yaml::ReadString;
using interop_yaml::YamlField;
using interop_import::CameraStartJson;
using interop_import::FlangePoseJson;
using interop_import::PoseText;
using interop_import::RelativeTo;
using interop_import::Resolve;

constexpr int kMaxGridSide = 1000;  // marks per side (docs/targets.md kMaxTargetMarks = 1e6)

Status CheckRegularFile(const YamlField& field, const std::string& name,
                        const std::string& resolved, const std::string& what) {
  std::error_code error;
  if (fs::is_regular_file(resolved, error)) return Status::Ok();
  const std::string reason = fs::exists(resolved, error) ? "not a regular file"
                                                         : "No such file or directory";
  return field.Error("expected an existing " + what + ", got \"" + name + "\" (" + resolved +
                     ": " + reason + ")");
}

// The configuration sections, looked up in CAL_DATA.yaml and then in the
// configuration files; the first file holding a key wins.
class ConfigSources {
 public:
  void Add(YamlField root, std::string path) {
    roots_.push_back(std::move(root));
    paths_.push_back(std::move(path));
  }
  // The first present field among `keys` (aliases of one section), with the
  // path of the file it is in.
  std::pair<YamlField, std::string> Find(std::initializer_list<const char*> keys) const {
    for (std::size_t k = 0; k < roots_.size(); ++k) {
      for (const char* key : keys) {
        YamlField field = roots_[k].Child(key);
        if (field.Present()) return {field, paths_[k]};
      }
    }
    YamlField missing = roots_.empty() ? YamlField{} : roots_.front().Child(*keys.begin());
    return {missing, ""};
  }
  // A configuration file that is a target finder section by itself
  // (industrial_calibration's target_finder.yaml: `type:` at the top).
  std::pair<YamlField, std::string> BareTargetFinder() const {
    for (std::size_t k = 1; k < roots_.size(); ++k) {
      if (roots_[k].Child("type").Present()) return {roots_[k], paths_[k]};
    }
    return {YamlField{}, ""};
  }
  std::string SearchedFiles() const {
    std::string text;
    for (const YamlField& root : roots_) text += (text.empty() ? "" : ", ") + root.file;
    return text;
  }

 private:
  std::vector<YamlField> roots_;
  std::vector<std::string> paths_;
};

struct GridFinder {
  int rows = 0;
  int cols = 0;
  double spacing = 0.0;
  std::vector<std::string> ignored;
};

StatusOr<GridFinder> ReadTargetFinder(const ConfigSources& sources,
                                      std::vector<std::string>* input_files) {
  std::pair<YamlField, std::string> found = sources.Find({"target_finder"});
  if (!found.first.Present()) found = sources.BareTargetFinder();
  YamlField field = found.first;
  const std::string file = found.second;
  if (!field.Present()) {
    field = sources.Find({"target_finder"}).first;
    return field.Expected("the target finder section (a map with type, rows, cols, "
                                "spacing, or the name of its YAML file; searched " +
                                sources.SearchedFiles() + "; add files with --config)");
  }
  if (field.node.IsScalar()) {
    // target_finder: target_finder.yaml, relative to the file that names it.
    const std::string name = field.node.Scalar();
    const std::string resolved = Resolve(file, name);
    if (Status status = CheckRegularFile(field, name, resolved, "target finder file");
        !status.ok()) {
      return status;
    }
    input_files->push_back(resolved);
    StatusOr<YamlField> loaded = LoadYamlFile(resolved, resolved);
    if (!loaded.ok()) return loaded.status();
    field = loaded.value().Child("target_finder").Present() ? loaded.value().Child("target_finder")
                                                              : loaded.value();
  }
  if (!field.node.IsMap()) {
    return field.Expected("a map with type, rows, cols and spacing");
  }
  StatusOr<std::string> type = ReadString(field.Child("type"));
  if (!type.ok()) return type.status();
  if (!IsModifiedCircleGridFinderType(type.value())) {
    return field.Child("type").Expected(
        "ModifiedCircleGridTargetFinder (or industrial_calibration::"
        "ModifiedCircleGridTargetFinderPlugin), the one industrial_calibration target robocal "
        "reads; ChArUco and ArUco boards have no robocal target plugin");
  }
  GridFinder finder;
  StatusOr<int> rows = ReadInteger(field.Child("rows"), 2, kMaxGridSide);
  if (!rows.ok()) return rows.status();
  StatusOr<int> cols = ReadInteger(field.Child("cols"), 2, kMaxGridSide);
  if (!cols.ok()) return cols.status();
  StatusOr<double> spacing = ReadNumber(field.Child("spacing"));
  if (!spacing.ok()) return spacing.status();
  if (spacing.value() <= 0.0 || spacing.value() > 10.0) {
    return field.Child("spacing").Expected("the distance of neighbouring dot centres in metres, "
                                           "in (0, 10]");
  }
  finder.rows = rows.value();
  finder.cols = cols.value();
  finder.spacing = spacing.value();
  for (auto it = field.node.begin(); it != field.node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key != "type" && key != "rows" && key != "cols" && key != "spacing") {
      finder.ignored.push_back("target_finder." + key);
    }
  }
  return finder;
}

struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

StatusOr<Intrinsics> ReadIntrinsics(const ConfigSources& sources) {
  const YamlField field = sources.Find({"intrinsics", "camera_intrinsics"}).first;
  if (!field.node.IsMap()) {
    return field.Expected("the camera intrinsics guess, a map with fx, fy, cx, cy in px "
                          "(searched " + sources.SearchedFiles() + "; add files with --config)");
  }
  Intrinsics intrinsics;
  double* values[4] = {&intrinsics.fx, &intrinsics.fy, &intrinsics.cx, &intrinsics.cy};
  const char* keys[4] = {"fx", "fy", "cx", "cy"};
  for (int k = 0; k < 4; ++k) {
    StatusOr<double> value = ReadNumber(field.Child(keys[k]));
    if (!value.ok()) return value.status();
    if (k < 2 && value.value() <= 0.0) {
      return field.Child(keys[k]).Expected("a positive focal length in px");
    }
    *values[k] = value.value();
  }
  return intrinsics;
}

// The halcon_circles definition of the grid in industrial_calibration's
// frame (docs/targets.md rect_grid_origin_dot): origin at the big dot,
// +x along its row, +y up the page, +z out of the page (the printed side);
// the plate reaches one spacing beyond the outer dot centres.
nlohmann::ordered_json TargetJson(const GridFinder& finder, double mark_diameter,
                                  double origin_dot_diameter, const std::string& source) {
  const double mm = 1000.0;
  nlohmann::ordered_json target;
  target["plugin"] = "halcon_circles";
  target["name"] = "industrial_calibration_circle_grid_" + std::to_string(finder.rows) + "x" +
                   std::to_string(finder.cols);
  target["description"] =
      "ROS-Industrial modified circle grid imported from " + source + " by robocal import "
      "industrial-calibration: " + std::to_string(finder.rows) + " rows x " +
      std::to_string(finder.cols) + " cols; origin at the big dot (bottom left), +x along its "
      "row, +y up the page, +z out of the page. robocal id = row * cols + col from the big dot "
      "(industrial_calibration numbers from the top-left dot: id_ic = (rows - 1 - row) * cols + "
      "col). Mark sizes are not in industrial_calibration's files (robocal import options).";
  target["layout"] = "rect_grid_origin_dot";
  target["front"] = "+z";
  target["marks_per_row"] = finder.cols;
  target["rows"] = finder.rows;
  target["spacing_mm"] = finder.spacing * mm;
  target["mark_diameter_mm"] = mark_diameter * mm;
  target["origin_dot_diameter_mm"] = origin_dot_diameter * mm;
  target["plate_width_mm"] = (finder.cols + 1) * finder.spacing * mm;
  target["plate_height_mm"] = (finder.rows + 1) * finder.spacing * mm;
  target["plate_corner_mm"] = {-finder.spacing * mm, -finder.spacing * mm};
  return target;
}

}  // namespace

bool IsModifiedCircleGridFinderType(const std::string& type) {
  const std::size_t colons = type.rfind("::");
  const std::string name = colons == std::string::npos ? type : type.substr(colons + 2);
  return name == "ModifiedCircleGridTargetFinder" || name == "ModifiedCircleGridTargetFinderPlugin";
}

StatusOr<IndustrialCalibrationImport> ImportIndustrialCalibration(
    const std::string& cal_data_path, const IndustrialCalibrationImportOptions& options) {
  if (options.distortion.empty()) {
    return Status::Error("distortion: expected the name of a distortion model of the camera plugin");
  }
  if (!(options.pixel_pitch > 0.0) || !std::isfinite(options.pixel_pitch)) {
    return Status::Error("pixel pitch: expected a positive number of metres");
  }
  IndustrialCalibrationImport imported;
  imported.input_files.push_back(cal_data_path);

  StatusOr<YamlField> cal_data = LoadYamlFile(cal_data_path, cal_data_path);
  if (!cal_data.ok()) return cal_data.status();
  const YamlField& root = cal_data.value();
  // Newer files: a map with `data` and (optionally) the configuration;
  // older ones: the bare list of observations.
  YamlField data = root;
  ConfigSources sources;
  sources.Add(root, cal_data_path);
  if (root.node.IsMap()) {
    data = root.Child("data");
  } else if (!root.node.IsSequence()) {
    return root.Expected("a map with the list data: [{pose, image}, ...] or that list itself");
  }
  for (const std::string& config : options.config_files) {
    StatusOr<YamlField> loaded = LoadYamlFile(config, config);
    if (!loaded.ok()) return loaded.status();
    if (!loaded.value().node.IsMap()) return loaded.value().Expected("a map of configuration sections");
    sources.Add(loaded.value(), config);
    imported.input_files.push_back(config);
  }
  if (!data.node.IsSequence() || data.node.size() == 0) {
    return data.Expected("a non-empty list of observations [{pose: FILE, image: FILE}, ...]");
  }

  // The configuration.
  if (const YamlField field = sources.Find({"static_camera"}).first; field.Present()) {
    StatusOr<bool> static_camera = ReadBool(field);
    if (!static_camera.ok()) return static_camera.status();
    if (static_camera.value()) {
      return field.Expected("false (robocal calibrates a camera carried by the robot; a static "
                            "camera with the target on the robot is not supported)");
    }
  }
  StatusOr<Intrinsics> intrinsics = ReadIntrinsics(sources);
  if (!intrinsics.ok()) return intrinsics.status();
  StatusOr<GridFinder> finder = ReadTargetFinder(sources, &imported.input_files);
  if (!finder.ok()) return finder.status();
  imported.ignored = finder.value().ignored;
  if (const YamlField field =
          sources.Find({"camera_mount_to_camera_guess", "wrist_to_camera_guess"}).first;
      field.Present()) {
    StatusOr<Rigid3d> guess = ReadPose(field);
    if (!guess.ok()) return guess.status();
    imported.T_t_s_guess = guess.value();
  }
  if (const YamlField field =
          sources.Find({"target_mount_to_target_guess", "base_to_target_guess"}).first;
      field.Present()) {
    StatusOr<Rigid3d> guess = ReadPose(field);
    if (!guess.ok()) return guess.status();
    imported.T_b_w_guess = guess.value();
  }
  if (sources.Find({"homography_threshold"}).first.Present()) {
    imported.ignored.push_back("homography_threshold");
  }

  // Mark sizes and the target definition.
  const double spacing = finder.value().spacing;
  const double mark_diameter = options.mark_diameter.value_or(0.5 * spacing);
  const double origin_dot_diameter = options.origin_dot_diameter.value_or(spacing);
  if (!(mark_diameter > 0.0) || mark_diameter >= spacing) {
    return Status::Error("mark diameter: expected a diameter in (0, spacing = " +
                         std::to_string(spacing * 1000.0) + " mm)");
  }
  if (!(origin_dot_diameter >= 1.2 * mark_diameter) || origin_dot_diameter >= 2.0 * spacing) {
    return Status::Error("origin dot diameter: expected at least 1.2 x the mark diameter and "
                         "less than 2 x the spacing");
  }

  // The observations.
  const std::string dataset_folder = fs::path(options.dataset_path).parent_path().string();
  nlohmann::ordered_json captures = nlohmann::ordered_json::array();
  std::string first_image;
  for (std::size_t k = 0; k < data.node.size(); ++k) {
    const YamlField entry = data.Element(k);
    if (!entry.node.IsMap()) return entry.Expected("a map with pose and image");
    const YamlField pose_field = entry.Child("pose");
    const YamlField image_field = entry.Child("image");
    StatusOr<std::string> pose_name = ReadString(pose_field);
    if (!pose_name.ok()) return pose_name.status();
    StatusOr<std::string> image_name = ReadString(image_field);
    if (!image_name.ok()) return image_name.status();
    const std::string pose_file = Resolve(cal_data_path, pose_name.value());
    const std::string image_file = Resolve(cal_data_path, image_name.value());
    if (Status status = CheckRegularFile(pose_field, pose_name.value(), pose_file, "pose file");
        !status.ok()) {
      return status;
    }
    if (Status status = CheckRegularFile(image_field, image_name.value(), image_file, "image file");
        !status.ok()) {
      return status;
    }
    StatusOr<YamlField> pose_root = LoadYamlFile(pose_file, pose_file);
    if (!pose_root.ok()) return pose_root.status();
    StatusOr<Rigid3d> T_b_t = ReadPose(pose_root.value());
    if (!T_b_t.ok()) return T_b_t.status();
    imported.input_files.push_back(pose_file);
    imported.input_files.push_back(image_file);
    if (first_image.empty()) first_image = image_file;
    nlohmann::ordered_json capture;
    capture["flange_pose"] = FlangePoseJson(T_b_t.value());
    capture["image"] = RelativeTo(image_file, dataset_folder);
    captures.push_back(std::move(capture));
  }
  const cv::Mat image = cv::imread(first_image, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    return data.Element(0).Child("image").Error("expected an image OpenCV can read, got \"" +
                                                first_image + "\"");
  }
  imported.image_width = image.cols;
  imported.image_height = image.rows;

  const Intrinsics& guess = intrinsics.value();
  const nlohmann::ordered_json start =
      CameraStartJson(guess.fx, guess.fy, guess.cx, guess.cy, options.pixel_pitch);

  std::string description = "Imported from the industrial_calibration data set " + cal_data_path +
                            " (" + std::to_string(captures.size()) + " observations) by robocal "
                            "import industrial-calibration. Pose guesses, not used (robocal "
                            "initialises the poses from the images):";
  description += imported.T_t_s_guess
                     ? " camera_mount_to_camera_guess T_t_s = " + PoseText(*imported.T_t_s_guess)
                     : " no camera_mount_to_camera_guess";
  description += imported.T_b_w_guess
                     ? "; target_mount_to_target_guess T_b_w = " + PoseText(*imported.T_b_w_guess)
                     : "; no target_mount_to_target_guess";
  description += ".";

  nlohmann::ordered_json dataset;
  dataset["format"] = "robocal-dataset";
  dataset["version"] = 1;
  dataset["description"] = description;
  dataset["sensor"] = {{"plugin", "camera"},
                       {"image_size_px", {imported.image_width, imported.image_height}},
                       {"distortion", options.distortion},
                       {"start", start}};
  dataset["target"] = {{"plugin", "halcon_circles"},
                       {"definition", RelativeTo(options.target_path, dataset_folder)}};
  dataset["stations"] = nlohmann::ordered_json::array(
      {nlohmann::ordered_json{{"name", "target"}, {"captures", captures}}});

  imported.dataset_json = dataset.dump(2) + "\n";
  imported.target_json =
      TargetJson(finder.value(), mark_diameter, origin_dot_diameter, cal_data_path).dump(2) + "\n";
  imported.observations = static_cast<int>(captures.size());
  imported.rows = finder.value().rows;
  imported.cols = finder.value().cols;
  imported.spacing = spacing;
  return imported;
}

}  // namespace robocal
