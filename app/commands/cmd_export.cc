// robocal export FORMAT RESULT.json -o FILE: the calibration in the files
// other tools read (docs/interop.md). The text is computed completely, then
// written atomically: a failure leaves no file behind.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/interop.h"
#include "robocal/result_io.h"

namespace robocal::cli {
namespace {

constexpr const char* kFormats[] = {"hand-eye", "urdf", "ur-kinematics", "opencv-camera",
                                    "ros-camera-info"};

bool SamePath(const std::string& a, const std::string& b) {
  std::error_code error;
  const auto canonical_a = std::filesystem::weakly_canonical(a, error);
  if (error) return a == b;
  const auto canonical_b = std::filesystem::weakly_canonical(b, error);
  if (error) return a == b;
  return canonical_a == canonical_b;
}

// Image size: the options, else the dataset that result.json names.
void ImageSize(const std::string& result_path, int* width, int* height) {
  if (*width > 0 && *height > 0) return;
  const std::string text = ValueOrThrow(ReadTextFile(result_path));
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  const std::string dataset_path =
      json.is_object() && json.contains("dataset") && json["dataset"].is_string()
          ? json["dataset"].get<std::string>()
          : "";
  if (dataset_path.empty()) {
    throw CommandError(kExitBadInput, result_path +
                                          ": dataset: expected the dataset path to read the "
                                          "image size from (or give --image-width/--image-height)");
  }
  const Dataset dataset = ValueOrThrow(LoadDataset(dataset_path));
  if (dataset.sensor.image_width <= 0 || dataset.sensor.image_height <= 0) {
    throw CommandError(kExitBadInput, dataset_path +
                                          ": sensor.image_width/image_height: expected the image "
                                          "size (or give --image-width/--image-height)");
  }
  *width = dataset.sensor.image_width;
  *height = dataset.sensor.image_height;
}

struct ExportOptions {
  std::string format;
  std::string result_path;
  std::string output_path;
  std::string name;
  int image_width = 0;
  int image_height = 0;
  bool allow_flange_rest = false;
};

std::string ExportText(const ExportOptions& options, std::string* note) {
  const SystemState state = ValueOrThrow(ReadResultState(options.result_path));
  const auto with_file = [&](StatusOr<std::string> text) {
    if (!text.ok()) throw CommandError(kExitBadInput, options.result_path + ": " + text.status().message());
    return std::move(text).value();
  };
  if (options.format == "hand-eye") return HandEyeYaml(state);
  if (options.format == "urdf") {
    return with_file(RobotUrdf(state, options.name.empty() ? state.robot.name : options.name));
  }
  if (options.format == "ur-kinematics") return with_file(UrKinematicsYaml(state, options.allow_flange_rest));
  int width = options.image_width, height = options.image_height;
  ImageSize(options.result_path, &width, &height);
  StatusOr<OpenCvCamera> camera = FitOpenCvCamera(state, width, height);
  if (!camera.ok()) {
    throw CommandError(kExitBadInput, options.result_path + ": " + camera.status().message());
  }
  *note = "OpenCV plumb_bob fitted to the " + camera.value().source_model + " model over " +
          std::to_string(camera.value().grid_points) + " grid points: max error " +
          std::to_string(camera.value().max_error_px) + " px, rms " +
          std::to_string(camera.value().rms_error_px) + " px";
  if (options.format == "opencv-camera") return OpenCvCameraYaml(camera.value());
  return RosCameraInfoYaml(camera.value(), options.name.empty() ? "camera" : options.name);
}

}  // namespace

void AddExportCommand(CLI::App& app) {
  CLI::App* command = app.add_subcommand(
      "export", "Write a result in the format of another tool (URDF, UR kinematics, OpenCV, ROS)");
  command->footer(
      "Formats:\n"
      "  hand-eye         T_t_s (sensor in the flange frame): x y z qx qy qz qw and 4 x 4, YAML\n"
      "  urdf             the calibrated arm as URDF, plus flange and the hand-eye as fixed joints\n"
      "  ur-kinematics    the kinematics YAML of the Universal Robots ROS driver / ur_description\n"
      "  opencv-camera    cv::FileStorage YAML: camera_matrix, distortion_coefficients k1 k2 p1 p2 k3\n"
      "  ros-camera-info  ROS camera_info YAML (plumb_bob)\n"
      "The camera formats fit OpenCV's model to robocal's and print and store the largest error\n"
      "in px. Example: robocal export urdf out/result.json -o out/robot.urdf (docs/interop.md).");
  auto options = std::make_shared<ExportOptions>();
  command->add_option("FORMAT", options->format, "hand-eye | urdf | ur-kinematics | "
                                                 "opencv-camera | ros-camera-info")
      ->required()
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(kFormats), std::end(kFormats))));
  command->add_option("RESULT", options->result_path, "result.json of robocal calibrate")
      ->required();
  command->add_option("-o,--output", options->output_path, "file to write")->required();
  command->add_option("--name", options->name,
                      "robot name (urdf) or camera_name (ros-camera-info)");
  command->add_option("--image-width", options->image_width,
                      "image width in px (camera formats; default: from the result's dataset)")
      ->check(kFinitePositiveNumber);
  command->add_option("--image-height", options->image_height,
                      "image height in px (camera formats; default: from the result's dataset)")
      ->check(kFinitePositiveNumber);
  command->add_flag("--allow-flange-rest", options->allow_flange_rest,
                   "ur-kinematics: write the file although a6, alpha6, beta6 are not 0 (the rest "
                   "after wrist_3 and the sensor in wrist_3_link go into a comment)");
  command->callback([options] {
    if (SamePath(options->output_path, options->result_path)) {
      throw CommandError(kExitBadInput, options->output_path +
                                            ": -o: expected an output file other than the input "
                                            "result");
    }
    std::string note;
    const std::string text = ExportText(*options, &note);
    ThrowIfError(WriteFileAtomically(options->output_path, text));
    if (!note.empty()) std::cout << note << "\n";
    std::cout << "wrote " << options->format << " to " << options->output_path << "\n";
  });
}

}  // namespace robocal::cli
