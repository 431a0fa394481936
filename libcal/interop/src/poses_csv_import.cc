// CSV of flange poses -> hand-eye-only robocal dataset
// (robocal/poses_csv_import.h, docs/interop.md "Import: poses-csv").
#include "robocal/poses_csv_import.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "hand_eye_import.h"
#include "robocal/file_io.h"
#include "robocal/rigid3.h"

namespace robocal {
namespace {

namespace fs = std::filesystem;
using interop_import::CameraStartJson;
using interop_import::FlangePoseJson;
using interop_import::RelativeTo;
using interop_import::Resolve;

constexpr double kQuaternionNormTolerance = 1e-3;
constexpr int kMaxCaptures = 100000;

std::string Trim(const std::string& text) {
  const size_t first = text.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const size_t last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream stream(line);
  std::string cell;
  while (std::getline(stream, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// The settings, the column header and the data rows, with their line numbers.
struct CsvTable {
  std::map<std::string, std::string> settings;
  std::map<std::string, int> column;  // name -> index
  std::vector<std::string> names;
  std::vector<std::pair<int, std::vector<std::string>>> rows;
};

StatusOr<CsvTable> ReadTable(const std::string& path, const std::string& text) {
  CsvTable table;
  std::stringstream stream(text);
  std::string line;
  int number = 0;
  bool header = false;
  while (std::getline(stream, line)) {
    ++number;
    const std::string trimmed = Trim(line);
    if (trimmed.empty()) continue;
    if (trimmed[0] == '#') {
      if (header) continue;
      const size_t colon = trimmed.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = Trim(trimmed.substr(1, colon - 1));
      table.settings[key] = Trim(trimmed.substr(colon + 1));
      continue;
    }
    std::vector<std::string> cells = SplitCells(trimmed);
    if (!header) {
      header = true;
      table.names = cells;
      for (size_t k = 0; k < cells.size(); ++k) {
        if (cells[k].empty() || table.column.count(cells[k])) {
          return Status::Error(path + ":" + std::to_string(number) +
                               ": column header: expected distinct column names, got \"" +
                               cells[k] + "\" twice or empty");
        }
        table.column[cells[k]] = static_cast<int>(k);
      }
      continue;
    }
    if (cells.size() != table.names.size()) {
      return Status::Error(path + ":" + std::to_string(number) + ": expected " +
                           std::to_string(table.names.size()) + " cells as in the column header, got " +
                           std::to_string(cells.size()));
    }
    if (table.rows.size() >= static_cast<size_t>(kMaxCaptures)) {
      return Status::Error(path + ": expected at most " + std::to_string(kMaxCaptures) + " captures");
    }
    table.rows.emplace_back(number, std::move(cells));
  }
  if (!header) return Status::Error(path + ": expected a column header (image,x,y,z,...), got none");
  if (table.rows.empty()) return Status::Error(path + ": expected at least one capture row, got none");
  return table;
}

StatusOr<std::string> Setting(const std::string& path, const CsvTable& table, const std::string& key,
                              const std::vector<std::string>& allowed) {
  std::string list;
  for (const std::string& value : allowed) list += (list.empty() ? "" : " | ") + value;
  const auto it = table.settings.find(key);
  if (it == table.settings.end()) {
    return Status::Error(path + ": header \"# " + key + ": ...\": missing; expected " + list);
  }
  for (const std::string& value : allowed) {
    if (it->second == value) return value;
  }
  return Status::Error(path + ": header " + key + ": expected " + list + ", got \"" + it->second + "\"");
}

// A column cell as a finite number.
StatusOr<double> Number(const std::string& path, const CsvTable& table, int line,
                        const std::vector<std::string>& cells, const std::string& name) {
  const std::string& cell = cells[static_cast<size_t>(table.column.at(name))];
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(cell.c_str(), &end);
  if (cell.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(value)) {
    return Status::Error(path + ":" + std::to_string(line) + ": " + name +
                         ": expected a finite number, got \"" + cell + "\"");
  }
  return value;
}

bool HasAll(const CsvTable& table, const std::vector<std::string>& names) {
  for (const std::string& name : names) {
    if (!table.column.count(name)) return false;
  }
  return true;
}

}  // namespace

StatusOr<PosesCsvImport> ImportPosesCsv(const std::string& csv_path,
                                        const PosesCsvImportOptions& options) {
  StatusOr<std::string> text = ReadTextFile(csv_path);
  if (!text.ok()) return text.status();
  StatusOr<CsvTable> table = ReadTable(csv_path, *text);
  if (!table.ok()) return table.status();
  PosesCsvImport imported;
  imported.input_files.push_back(csv_path);

  StatusOr<std::string> translation = Setting(csv_path, *table, "translation", {"m", "mm"});
  if (!translation.ok()) return translation.status();
  StatusOr<std::string> pose = Setting(csv_path, *table, "pose", {"flange_in_base", "base_in_flange"});
  if (!pose.ok()) return pose.status();
  const double metres = *translation == "mm" ? 1e-3 : 1.0;
  if (!HasAll(*table, {"image", "x", "y", "z"})) {
    return Status::Error(csv_path + ": column header: expected the columns image, x, y, z and a "
                         "rotation (qw, qx, qy, qz or rx, ry, rz)");
  }
  const bool quaternion = HasAll(*table, {"qw", "qx", "qy", "qz"});
  const bool rotation_vector = HasAll(*table, {"rx", "ry", "rz"});
  if (quaternion == rotation_vector) {
    return Status::Error(csv_path + ": column header: expected one rotation, qw, qx, qy, qz (a unit "
                         "quaternion) or rx, ry, rz (a rotation vector), got " +
                         std::string(quaternion ? "both" : "neither"));
  }
  double radians = 1.0;
  if (rotation_vector) {
    StatusOr<std::string> angles = Setting(csv_path, *table, "angles", {"rad", "deg"});
    if (!angles.ok()) return angles.status();
    radians = *angles == "deg" ? M_PI / 180.0 : 1.0;
  }
  imported.rotation = quaternion ? "quaternion" : "rotation vector";
  for (const std::string& name : table->names) {
    static const std::vector<std::string> kUsed = {"image", "x", "y", "z", "qw", "qx", "qy", "qz", "rx", "ry", "rz"};
    if (std::find(kUsed.begin(), kUsed.end(), name) == kUsed.end()) imported.ignored_columns.push_back(name);
  }

  const std::string dataset_folder = fs::path(options.dataset_path).parent_path().string();
  nlohmann::ordered_json captures = nlohmann::ordered_json::array();
  std::string first_image;
  for (const auto& [line, cells] : table->rows) {
    const std::string where = csv_path + ":" + std::to_string(line) + ": ";
    std::vector<double> values;
    for (const char* name : {"x", "y", "z"}) {
      StatusOr<double> value = Number(csv_path, *table, line, cells, name);
      if (!value.ok()) return value.status();
      values.push_back(*value * metres);
    }
    Eigen::Matrix3d R;
    if (quaternion) {
      double q[4];
      int k = 0;
      for (const char* name : {"qw", "qx", "qy", "qz"}) {
        StatusOr<double> value = Number(csv_path, *table, line, cells, name);
        if (!value.ok()) return value.status();
        q[k++] = *value;
      }
      const Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
      if (std::abs(rotation.norm() - 1.0) > kQuaternionNormTolerance) {
        return Status::Error(where + "qw, qx, qy, qz: expected a unit quaternion, got norm " +
                             std::to_string(rotation.norm()));
      }
      R = rotation.normalized().toRotationMatrix();
    } else {
      Eigen::Vector3d r;
      int k = 0;
      for (const char* name : {"rx", "ry", "rz"}) {
        StatusOr<double> value = Number(csv_path, *table, line, cells, name);
        if (!value.ok()) return value.status();
        r[k++] = *value * radians;
      }
      R = r.norm() > 0.0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix()
                         : Eigen::Matrix3d::Identity();
    }
    Rigid3d T(R, Eigen::Vector3d(values[0], values[1], values[2]));
    if (*pose == "base_in_flange") T = T.Inverse();
    const std::string& image_name = cells[static_cast<size_t>(table->column.at("image"))];
    const std::string image_file = Resolve(csv_path, image_name);
    std::error_code error;
    if (image_name.empty() || !fs::is_regular_file(image_file, error)) {
      return Status::Error(where + "image: expected an existing image file, got \"" + image_name +
                           "\" (" + image_file + ")");
    }
    imported.input_files.push_back(image_file);
    if (first_image.empty()) first_image = image_file;
    nlohmann::ordered_json capture;
    capture["flange_pose"] = FlangePoseJson(T);
    capture["image"] = RelativeTo(image_file, dataset_folder);
    captures.push_back(std::move(capture));
  }
  const cv::Mat image = cv::imread(first_image, cv::IMREAD_UNCHANGED);
  if (image.empty()) {
    return Status::Error(csv_path + ":" + std::to_string(table->rows.front().first) +
                         ": image: expected an image OpenCV can read, got \"" + first_image + "\"");
  }
  imported.image_width = image.cols;
  imported.image_height = image.rows;
  imported.focal_px = options.focal_px.value_or(static_cast<double>(image.cols));
  if (!(imported.focal_px > 0.0) || !std::isfinite(imported.focal_px)) {
    return Status::Error("--focal-px: expected a positive focal length in pixels");
  }
  std::error_code error;
  if (!fs::is_regular_file(options.target_definition, error)) {
    return Status::Error("--target-definition: expected an existing target definition file, got \"" +
                         options.target_definition + "\"");
  }
  imported.input_files.push_back(options.target_definition);

  nlohmann::ordered_json dataset;
  dataset["format"] = "robocal-dataset";
  dataset["version"] = 1;
  dataset["description"] = "Imported from the flange poses of " + csv_path + " (" +
                           std::to_string(captures.size()) + " captures, " + *pose + ", " +
                           imported.rotation + ") by robocal import poses-csv; focal length guess " +
                           std::to_string(imported.focal_px) + " px.";
  dataset["sensor"] = {
      {"plugin", "camera"},
      {"image_size_px", {imported.image_width, imported.image_height}},
      {"distortion", options.distortion},
      {"start", CameraStartJson(imported.focal_px, imported.focal_px, 0.5 * (image.cols - 1),
                                0.5 * (image.rows - 1), options.pixel_pitch)}};
  dataset["target"] = {{"plugin", options.target_plugin},
                       {"definition", RelativeTo(options.target_definition, dataset_folder)}};
  dataset["stations"] = nlohmann::ordered_json::array(
      {nlohmann::ordered_json{{"name", "target"}, {"captures", captures}}});
  imported.dataset_json = dataset.dump(2) + "\n";
  imported.observations = static_cast<int>(captures.size());
  return imported;
}

}  // namespace robocal
