// robocal export FORMAT RESULT.json -o FILE: the calibration in the files
// other tools read (docs/interop.md). The text is computed completely, then
// written atomically (or to standard output with -o -): a failure leaves no
// file behind. A hand-eye-only result (flange poses, no robot) exports
// everything it has: hand-eye, world-base, the camera, a URDF of the sensor
// on the flange; ur-kinematics needs the arm.
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/interop.h"
#include "robocal/plugin_context.h"
#include "robocal/result_io.h"

namespace robocal::cli {
namespace {

constexpr const char* kFormats[] = {"hand-eye", "world-base",    "urdf",
                                    "ur-kinematics", "opencv-camera", "ros-camera-info"};

// The dataset result.json names ("" when it names none).
std::string ResultDataset(const std::string& result_path) {
  const StatusOr<std::string> text = ReadTextFile(result_path);
  if (!text.ok()) return "";
  const nlohmann::json json = nlohmann::json::parse(*text, nullptr, false);
  return json.is_object() && json.contains("dataset") && json["dataset"].is_string()
             ? json["dataset"].get<std::string>()
             : "";
}

// Image size: the options, else the dataset that result.json names.
void ImageSize(const std::string& result_path, int* width, int* height) {
  if (*width > 0 && *height > 0) return;
  ValueOrThrow(ReadTextFile(result_path));
  const std::string dataset_path = ResultDataset(result_path);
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
  std::string parent_frame;  // "" = the format's default
  std::string child_frame;
  int station = 0;           // world-base
  bool ros2 = false;         // hand-eye, world-base: the ROS 2 command line instead of YAML
};

// --parent-frame / --child-frame, or the defaults of the format.
ExportFrames Frames(const ExportOptions& options, const char* parent, const char* child) {
  ExportFrames frames{options.parent_frame.empty() ? parent : options.parent_frame,
                      options.child_frame.empty() ? child : options.child_frame};
  ThrowIfError(CheckFrameName(frames.parent, "--parent-frame"));
  ThrowIfError(CheckFrameName(frames.child, "--child-frame"));
  if (frames.parent == frames.child) {
    throw CommandError(kExitBadInput, "--parent-frame, --child-frame: expected two different "
                                      "frames, got \"" + frames.parent + "\" for both");
  }
  return frames;
}

// Options that a format does not take are refused, not ignored.
void CheckOptionsOfFormat(const ExportOptions& options) {
  const std::string& f = options.format;
  const bool transform = f == "hand-eye" || f == "world-base";
  const auto refuse = [&](const char* option, const char* formats) {
    throw CommandError(kExitBadInput, std::string(option) + ": expected with " + formats +
                                          " only, got it with " + f);
  };
  if (options.ros2 && !transform) refuse("--ros2", "hand-eye and world-base");
  if ((!options.parent_frame.empty() || !options.child_frame.empty()) && !transform &&
      f != "urdf") {
    refuse("--parent-frame/--child-frame", "hand-eye, world-base and urdf");
  }
  if (options.station != 0 && f != "world-base") refuse("--station", "world-base");
}

std::string ExportText(const ExportOptions& options, std::string* note) {
  const SystemState state = ValueOrThrow(ReadResultState(options.result_path));
  const auto with_file = [&](StatusOr<std::string> text) {
    if (!text.ok()) throw CommandError(kExitBadInput, options.result_path + ": " + text.status().message());
    return std::move(text).value();
  };
  if (options.format == "hand-eye") {
    const ExportFrames frames = Frames(options, kDefaultFlangeFrame, kDefaultSensorFrame);
    if (options.ros2) return Ros2StaticTransformCommand(HandEyeTransform(state), frames) + "\n";
    return HandEyeYaml(state, frames);
  }
  if (options.format == "world-base") {
    const ExportFrames frames = Frames(options, kDefaultBaseFrame, kDefaultWorldFrame);
    const std::string yaml = with_file(WorldBaseYaml(state, options.station, frames));
    if (options.ros2) return Ros2StaticTransformCommand(state.T_b_w(options.station), frames) + "\n";
    return yaml;
  }
  if (options.format == "urdf") {
    const ExportFrames frames = Frames(options, kDefaultFlangeFrame, kDefaultSensorFrame);
    return with_file(RobotUrdf(state, options.name.empty() ? state.robot.name : options.name, frames));
  }
  if (options.format == "ur-kinematics") return with_file(UrKinematicsYaml(state, options.allow_flange_rest));
  int width = options.image_width, height = options.image_height;
  ImageSize(options.result_path, &width, &height);
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = ResultCamera(state, width, height);
  if (!sensor.ok()) {
    throw CommandError(kExitBadInput, options.result_path + ": " + sensor.status().message());
  }
  StatusOr<OpenCvCamera> camera = FitOpenCvCamera(**sensor, state.intrinsics, width, height);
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
      "  hand-eye         T_t_s (sensor in the flange frame): x y z qx qy qz qw, the ROS 2\n"
      "                   static_transform_publisher command and 4 x 4, YAML (--ros2: the command)\n"
      "  world-base       T_b_w (the calibration object in the robot base frame) of --station,\n"
      "                   in the YAML of hand-eye (--ros2: the command)\n"
      "  urdf             the calibrated arm as URDF, plus flange and the hand-eye as fixed joints\n"
      "                   (a hand-eye-only result: the flange and sensor links and the hand-eye)\n"
      "  ur-kinematics    the kinematics YAML of the Universal Robots ROS driver / ur_description\n"
      "  opencv-camera    cv::FileStorage YAML: camera_matrix, distortion_coefficients k1 k2 p1 p2 k3\n"
      "  ros-camera-info  ROS camera_info YAML (plumb_bob)\n"
      "The camera formats fit OpenCV's model to robocal's and print and store the largest error\n"
      "in px. A hand-eye-only result (robocal import, flange poses) has every format but\n"
      "ur-kinematics. -o - writes the file to standard output (messages then go to stderr).\n"
      "Examples: robocal export urdf out/result.json -o out/robot.urdf\n"
      "  robocal export hand-eye cell/result.json -o - --ros2 --parent-frame tool0 --child-frame "
      "camera_optical\n(docs/interop.md).");
  auto options = std::make_shared<ExportOptions>();
  command->add_option("FORMAT", options->format, "hand-eye | world-base | urdf | ur-kinematics | "
                                                 "opencv-camera | ros-camera-info")
      ->required()
      ->check(CLI::IsMember(std::vector<std::string>(std::begin(kFormats), std::end(kFormats))));
  command->add_option("RESULT", options->result_path, "result.json of robocal calibrate")
      ->required();
  command->add_option("-o,--output", options->output_path,
                      "file to write (- for standard output)")
      ->required();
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
  command->add_option("--parent-frame", options->parent_frame,
                      "hand-eye, world-base, urdf: the parent frame / link (default flange for "
                      "hand-eye and urdf, e.g. tool0; base for world-base, e.g. base_link)");
  command->add_option("--child-frame", options->child_frame,
                      "hand-eye, world-base, urdf: the child frame / link (default sensor, e.g. "
                      "camera_optical; world for world-base)");
  command->add_option("--station", options->station,
                      "world-base: the station (object placement) whose T_b_w to write, from 0")
      ->check(CLI::NonNegativeNumber);
  command->add_flag("--ros2", options->ros2,
                    "hand-eye, world-base: write the one-line ROS 2 command `ros2 run tf2_ros "
                    "static_transform_publisher --x .. --qw .. --frame-id P --child-frame-id C` "
                    "instead of the YAML");
  command->callback([options] {
    CheckOptionsOfFormat(*options);
    // An output is never an input: the result, nor the dataset it names
    // (read for the image size).
    CheckOutput(options->output_path, {options->result_path, ResultDataset(options->result_path)});
    std::string note;
    const std::string text = ExportText(*options, &note);
    ThrowIfError(WriteFileAtomically(options->output_path, text));
    if (!note.empty()) std::cout << note << "\n";
    std::cout << "wrote " << options->format << " to "
              << (IsStandardOutput(options->output_path) ? "standard output"
                                                         : options->output_path)
              << "\n";
  });
}

}  // namespace robocal::cli
