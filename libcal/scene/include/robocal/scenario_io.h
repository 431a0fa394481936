// A simulation scenario: the description of one robot cell that `robocal
// simulate` turns into a dataset plus its ground truth (docs/simulation.md).
// Files live in share/scenarios/; paper_camera.json is the default (the camera
// cell of the paper, Section 7.3).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robocal/plugin_registry.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

// How random calibration poses are drawn (docs/simulation.md "Poses").
struct PoseSampling {
  int per_station = 15;
  double min_visible_fraction = 0.6;  // of all control points, inside the image
  double max_tilt = 50.0 * M_PI / 180.0;  // angle between optical axis and plate normal, rad
  double min_distance = 0.6;          // camera centre to aim point, m
  double max_distance = 1.0;
  double aim_jitter = 0.08;           // aim point: plate centre + uniform +-jitter in x, y (m)
  int printed_side = -1;              // PointTarget::PrintedSide(): cameras at z_w < 0 (-1) or > 0 (+1)
};

// Maximum amplitudes of the uniform joint errors (paper Table 1), SI.
struct JointErrorAmplitudes {
  double theta = 0.05 * M_PI / 180.0;
  double d = 0.2e-3;
  double a = 0.2e-3;
  double alpha = 0.05 * M_PI / 180.0;
  double beta = 0.05 * M_PI / 180.0;
  double Of(int joint_parameter) const;  // by JointParameter
};

// How a 3D sensor's scans are simulated (the scenario's "scan" object,
// docs/simulation.md "Scans"); the scan simulator's ProjectorCameraGeometry
// and TablePlane are made from it. SI.
struct ScanSettings {
  double focal_px = 1820.0;
  Eigen::Vector3d projector_s = Eigen::Vector3d(0.135, 0.0, 0.0);  // m
  double max_incidence = 75.0 * M_PI / 180.0;                      // rad
  int pixel_stride = 1;
  double outlier_fraction = 0.0;
  double outlier_range = 0.05;      // m
  bool table = true;
  std::optional<double> table_z_w;  // m; default: the lowest vertex of the target
  double table_size_x = 0.5;        // m, centred under the target
  double table_size_y = 0.4;
};

struct ScenarioStation {
  std::string name;
  Pose6d world_base = Pose6d::Zero();  // true T_b_w
};

struct Scenario {
  std::string path;          // absolute path of the scenario file
  std::string name;
  std::string description;
  std::string robot_file;    // the "robot" field when it names a model or file
  RobotModel robot;          // nominal

  std::string sensor_plugin;  // "camera"
  std::string distortion;     // "division" | "polynomial"
  int image_width = 0;
  int image_height = 0;
  std::map<std::string, double> camera_truth;  // by parameter name, SI
  std::map<std::string, double> camera_start;
  // Further keys of the scenario's "sensor" object handed to the plugin as
  // they are (a 3D sensor's "precision", "working_range_m"), JSON text.
  std::string sensor_extra_json = "{}";

  Pose6d hand_eye = Pose6d::Zero();  // true T_s_t
  std::vector<ScenarioStation> stations;

  // The target: a plugin definition file when the plugin is installed, else
  // the generated fallback grid (target_plugin empty, control points given).
  std::string target_plugin;
  std::string target_definition_file;  // absolute; empty for the fallback grid
  std::vector<ControlPoint> control_points;
  bool target_from_plugin = false;
  // The target is a SurfaceTarget (a 3D object such as cad_frustum): the
  // scenario is simulated with scans (3D sensor), not images.
  bool surface_target = false;
  ScanSettings scan;

  PoseSampling poses;
  // The true joint offsets: drawn uniformly within +-joint_errors x the error
  // factor (the paper's simulations), or, when the file gives
  // "joint_offsets", exactly those values x the error factor (a replica of a
  // measured robot, e.g. paper Table 3). kParametersPerJoint per joint in the
  // order of JointParameter, SI; empty when drawn.
  JointErrorAmplitudes joint_errors;
  std::vector<double> joint_offsets;
  double noise_px = 1.0;
  // 3D scenarios: sigma of the point noise (the sensor's "precision"
  // "sigma_mm" in SensorConfigJson()); 0 = no noise. The file gives
  // "noise_px" (cameras) or "noise_mm" (3D sensors).
  double noise_m = 0.0;
  double evaluation_distance = 0.5;  // m
  int evaluation_poses = 10;

  // The "sensor" object of the dataset this scenario produces (JSON text,
  // with the start values and the extra keys; a 3D scenario with noise_m > 0
  // sets "precision"."sigma_mm" to it); also the config the sensor plugin is
  // created from.
  std::string SensorConfigJson() const;
};

// Loads a scenario. `path` may be a file or a name under share/scenarios/
// ("paper_camera" or "paper_camera.json"). The target comes from `plugins`
// when it holds the scenario's target plugin, else from the fallback grid.
// Errors name file and field. LoadScenario(path) in robocal/plugin_context.h
// uses the process-wide registry.
StatusOr<Scenario> LoadScenario(const std::string& path, const PluginRegistry& plugins);

// The default scenario, share/scenarios/paper_camera.json.
StatusOr<Scenario> LoadDefaultScenario(const PluginRegistry& plugins);

// Control points of a planar hexagonal lattice centred on the origin of w
// (z = 0): rows `spacing * sqrt(3)/2` apart, every other row shifted by
// spacing/2, all marks inside width x height. Ids row-major from 0.
std::vector<ControlPoint> HexagonalGrid(double width, double height, double spacing,
                                        double radius);

}  // namespace robocal
