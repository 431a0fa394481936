// LoadDataset: reads the file, checks format and version, and hands each
// section to its reader (dataset_sections.cc, dataset_stations.cc,
// dataset_robot.cc); then checks what spans sections. docs/dataset-format.md.
#include "robocal/dataset.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "dataset_internal.h"
#include "json_node.h"
#include "robocal/file_io.h"

namespace robocal {

using internal::JsonNode;

bool Dataset::HasUndetectedImages() const {
  for (const Station& station : stations) {
    for (const Capture& capture : station.captures) {
      if (capture.source == ObservationSource::kImage && capture.points.empty()) return true;
    }
  }
  return false;
}

bool Dataset::HandEyeOnly() const {
  for (const Station& station : stations) {
    for (const Capture& capture : station.captures) {
      if (capture.T_b_t) return true;
    }
  }
  return false;
}

int Dataset::NumCaptures() const {
  int count = 0;
  for (const Station& station : stations) count += static_cast<int>(station.captures.size());
  return count;
}

int Dataset::NumPoints() const {
  int count = 0;
  for (const Station& station : stations) {
    for (const Capture& capture : station.captures) {
      count += static_cast<int>(capture.points.size());
    }
  }
  return count;
}

const std::vector<std::string>& DatasetTopLevelKeys() {
  static const std::vector<std::string> keys = {"format", "version", "description", "robot",
                                                "sensor", "target",  "stations",    "calibration",
                                                "derived_from"};
  return keys;
}

const std::vector<std::string>& DatasetRequiredTopLevelKeys() {
  // "robot" may be left out in hand-eye-only mode (flange poses).
  static const std::vector<std::string> keys = {"format", "version", "sensor", "target",
                                                "stations"};
  return keys;
}

namespace internal {

std::string ResolvePath(const std::string& base_dir, const std::string& text) {
  std::filesystem::path path(text);
  if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
  return path.lexically_normal().string();
}

Status ReadExistingFile(const JsonNode& node, const std::string& base_dir, std::string* path) {
  std::string text;
  ROBOCAL_RETURN_IF_ERROR(node.ReadString(&text));
  const std::string resolved = ResolvePath(base_dir, text);
  std::error_code ec;
  const auto status = std::filesystem::status(resolved, ec);
  if (!std::filesystem::exists(status)) {
    return node.Error("expected an existing file, got \"" + text + "\" (" + resolved +
                      ": No such file or directory)");
  }
  if (!std::filesystem::is_regular_file(status)) {
    return node.Error("expected a regular file, got \"" + text + "\" (" + resolved +
                      " is not a regular file)");
  }
  *path = resolved;
  return Status::Ok();
}

}  // namespace internal

namespace {

Status CheckFormatAndVersion(const JsonNode& root) {
  const JsonNode format = root.Field("format");
  if (!format.IsString() || format.Value().get<std::string>() != kDatasetFormatName) {
    return format.Expected(std::string("the string \"") + kDatasetFormatName + "\"");
  }
  const JsonNode version = root.Field("version");
  int number = 0;
  if (!version.ReadInt(&number).ok() || number != kDatasetFormatVersion) {
    return version.Expected("the number " + std::to_string(kDatasetFormatVersion) +
                            " (this robocal reads dataset format version " +
                            std::to_string(kDatasetFormatVersion) + ")");
  }
  return Status::Ok();
}

Status CheckObservationsFitTheImage(const JsonNode& root, const Dataset& dataset);

// What spans sections: pixel observations need a camera description, image
// captures a target plugin to detect with, point ids must be control points.
Status CheckAcrossSections(const JsonNode& root, const Dataset& dataset) {
  bool has_pixels = false, has_images = false;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) {
      has_pixels = has_pixels || capture.source != ObservationSource::kCloud;
      has_images = has_images || capture.source == ObservationSource::kImage;
    }
  }
  const JsonNode sensor = root.Field("sensor");
  if (has_pixels && dataset.sensor.image_width == 0) {
    return sensor.Field("image_size_px")
        .Expected("[width, height] in pixels (the captures hold image observations)");
  }
  if (has_pixels && dataset.sensor.distortion.empty()) {
    return sensor.Field("distortion")
        .Expected("the distortion model, e.g. \"division\" (the captures hold image observations)");
  }
  const JsonNode target = root.Field("target");
  if (has_images && dataset.target.plugin.empty()) {
    return target.Field("plugin").Expected(
        "the target plugin that detects the control points (the captures hold images)");
  }
  if (has_pixels) ROBOCAL_RETURN_IF_ERROR(CheckObservationsFitTheImage(root, dataset));
  if (dataset.target.control_points.empty()) return Status::Ok();
  std::map<int, bool> known;
  for (const ControlPoint& point : dataset.target.control_points) known[point.id] = true;
  const JsonNode stations = root.Field("stations");
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    const std::vector<Capture>& captures = dataset.stations[l].captures;
    for (size_t k = 0; k < captures.size(); ++k) {
      for (size_t j = 0; j < captures[k].points.size(); ++j) {
        if (known.count(captures[k].points[j].id)) continue;
        const JsonNode id = stations.Element(l).Field("captures").Element(k).Field("points")
                                .Element(j).Element(0);
        return id.Expected("the id of a control point in target.control_points");
      }
    }
  }
  return Status::Ok();
}

// Width and height from a PNG file's IHDR chunk (the first 24 bytes; the
// pixels are not read). Returns false when the file is not a PNG file.
bool ReadPngSize(const std::string& file, int* width, int* height) {
  std::ifstream in(file, std::ios::binary);
  unsigned char header[24] = {};
  if (!in.read(reinterpret_cast<char*>(header), sizeof(header))) return false;
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(header, kSignature, 8) != 0 || std::memcmp(header + 12, "IHDR", 4) != 0) {
    return false;
  }
  const auto big_endian = [&header](int at) {
    return (static_cast<std::uint32_t>(header[at]) << 24) |
           (static_cast<std::uint32_t>(header[at + 1]) << 16) |
           (static_cast<std::uint32_t>(header[at + 2]) << 8) | header[at + 3];
  };
  *width = static_cast<int>(std::min<std::uint32_t>(big_endian(16), 1u << 30));
  *height = static_cast<int>(std::min<std::uint32_t>(big_endian(20), 1u << 30));
  return true;
}

// The physical checks of the observations (docs/dataset-format.md "Checks
// beyond the schema"): image points inside the image, up to a margin of
// kImageMarginFraction of its size on each side; PNG images of the sensor's
// image_size_px (read from the header only).
Status CheckObservationsFitTheImage(const JsonNode& root, const Dataset& dataset) {
  const int width = dataset.sensor.image_width, height = dataset.sensor.image_height;
  const double margin_x = kImageMarginFraction * width, margin_y = kImageMarginFraction * height;
  const JsonNode stations = root.Field("stations");
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    const std::vector<Capture>& captures = dataset.stations[l].captures;
    for (size_t k = 0; k < captures.size(); ++k) {
      const JsonNode capture = stations.Element(l).Field("captures").Element(k);
      if (captures[k].source == ObservationSource::kImage) {
        int image_width = 0, image_height = 0;
        const std::string extension = std::filesystem::path(captures[k].image_file).extension().string();
        const bool is_png = ReadPngSize(captures[k].image_file, &image_width, &image_height);
        if (!is_png && (extension == ".png" || extension == ".PNG")) {
          return capture.Field("image").Expected("a PNG image (" + captures[k].image_file +
                                                 " does not start with a PNG header)");
        }
        if (is_png && (image_width != width || image_height != height)) {
          return capture.Field("image").Expected(
              "an image of sensor.image_size_px " + std::to_string(width) + " x " +
              std::to_string(height) + " px (" + captures[k].image_file + " is " +
              std::to_string(image_width) + " x " + std::to_string(image_height) + " px)");
        }
      }
      for (size_t j = 0; j < captures[k].points.size(); ++j) {
        const Eigen::Vector2d& p = captures[k].points[j].p_i;
        if (p.x() < -0.5 - margin_x || p.x() > width - 0.5 + margin_x || p.y() < -0.5 - margin_y ||
            p.y() > height - 0.5 + margin_y) {
          std::ostringstream what;
          what << "a point inside the image of " << width << " x " << height << " px (x_px in ["
               << -0.5 - margin_x << ", " << width - 0.5 + margin_x << "], y_px in ["
               << -0.5 - margin_y << ", " << height - 0.5 + margin_y << "]), got point "
               << captures[k].points[j].id << " at (" << p.x() << ", " << p.y() << ") px";
          return capture.Field("points").Element(j).Error("expected " + what.str());
        }
      }
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<Dataset> LoadDataset(const std::string& path) {
  StatusOr<std::string> text = ReadTextFile(path);
  if (!text.ok()) return text.status();
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    // e.what() = "[json.exception.parse_error.101] parse error at line 3, column 5: ...",
    // or "[json.exception.out_of_range.406] number overflow parsing '1e400'".
    std::string message = e.what();
    const size_t bracket = message.find("] ");
    if (message.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
      message = message.substr(bracket + 2);
    }
    return Status::Error(internal::SingleLine(path + ": not valid JSON: " + message));
  }

  const JsonNode root = JsonNode::Root(document, path);
  ROBOCAL_RETURN_IF_ERROR(root.ExpectObject(DatasetTopLevelKeys()));
  ROBOCAL_RETURN_IF_ERROR(CheckFormatAndVersion(root));
  for (const std::string& key : DatasetRequiredTopLevelKeys()) {
    if (!root.Has(key)) return root.Field(key).Expected("the section \"" + key + "\"");
  }

  const JsonNode description = root.Field("description");
  if (description.Exists() && !description.IsString()) return description.Expected("a string");

  Dataset dataset;
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  dataset.path = (ec ? std::filesystem::path(path) : absolute).lexically_normal().string();
  dataset.base_dir = std::filesystem::path(dataset.path).parent_path().string();

  const bool has_robot = root.Has("robot");
  if (has_robot) {
    ROBOCAL_RETURN_IF_ERROR(
        internal::ReadRobotSection(root.Field("robot"), dataset.base_dir, &dataset.robot));
  }
  ROBOCAL_RETURN_IF_ERROR(internal::ReadSensorSection(root.Field("sensor"), &dataset.sensor));
  ROBOCAL_RETURN_IF_ERROR(
      internal::ReadTargetSection(root.Field("target"), dataset.base_dir, &dataset.target));
  ROBOCAL_RETURN_IF_ERROR(internal::ReadStationsSection(
      root.Field("stations"), dataset.base_dir, dataset.robot, has_robot, &dataset.stations));
  if (root.Has("calibration")) {
    ROBOCAL_RETURN_IF_ERROR(
        internal::ReadCalibrationSection(root.Field("calibration"), &dataset.options));
  }
  if (root.Has("derived_from")) {
    ROBOCAL_RETURN_IF_ERROR(root.Field("derived_from").ReadStringList(&dataset.derived_from));
  }
  ROBOCAL_RETURN_IF_ERROR(CheckAcrossSections(root, dataset));
  return dataset;
}

}  // namespace robocal
