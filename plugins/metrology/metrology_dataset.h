// The external-metrology dataset (format "robocal-metrology", version 1;
// docs/dataset-format.md "External metrology", schema
// plugins/metrology/metrology-dataset.schema.json) in memory. SI inside.
//
//   {"format": "robocal-metrology", "version": 1,
//    "robot": "ur5e" | "arm.json" | "arm.urdf" | {...},   (as in robocal-dataset)
//    "sensor": {"plugin": "metrology", "kind": ..., "reflectors": [...], "sigma": {...}},
//    "start": {"world_base[0].tx": 2.0, ...},              (optional, SI by name)
//    "calibration": {"fix": [...], "free": [...]},         (optional)
//    "stations": [{"name": "A", "captures": [
//        {"joints_deg": [...], "time_s": 1.0, "reflectors_mm": {"r1": [x, y, z]}},   tracker_points
//        {"joints_deg": [...], "pose": {"t_mm": [x, y, z], "q_wxyz": [w, x, y, z]}}  tracker_6dof
//    ]}]}
// `robocal import metrology-csv` writes one from a plain CSV (metrology_csv.h).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "metrology_sensor.h"
#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"

namespace robocal::metrology {

constexpr const char* kMetrologyFormatName = "robocal-metrology";
constexpr int kMetrologyFormatVersion = 1;

// One robot pose and what the tracker measured there.
struct MetrologyCapture {
  int station = 0;
  std::vector<double> joints;        // rad or m per joint
  std::optional<double> time_s;
  // tracker_points: the measured reflectors (indices into the config's
  // reflectors) and their positions p^_w in the tracker frame, m.
  std::vector<int> reflectors;
  std::vector<Eigen::Vector3d> p_w;
  // tracker_6dof: the measured body pose T^_w_s.
  std::optional<Rigid3d> T_w_s;
  std::string label;                 // "stations[0].captures[3]" or "measurements.csv:12"
};

struct MetrologyDataset {
  std::string path;                  // absolute path of the file ("" when built in memory)
  std::string base_dir;
  RobotModel robot;
  MetrologyConfig sensor;
  std::vector<std::string> station_names;  // one per station (at least one)
  std::map<std::string, double> start;     // start values by parameter name, SI
  std::vector<std::string> fix, free;      // the "calibration" object
  std::vector<MetrologyCapture> captures;  // in file order

  int NumStations() const { return static_cast<int>(station_names.size()); }
  int NumObservations() const;       // reflector positions or poses
};

// Loads and validates a metrology dataset. Every failure is one line naming
// the file, the field (JSON path) and what was expected.
StatusOr<MetrologyDataset> LoadMetrologyDataset(const std::string& path);

// The document, for a dataset built in memory (messages name `path`).
StatusOr<MetrologyDataset> MetrologyDatasetFromJsonText(const std::string& text,
                                                        const std::string& path);

// Writes the dataset (captures inline, joints in SI, positions in mm, the
// robot inline) atomically; LoadMetrologyDataset gives it back.
Status SaveMetrologyDataset(const MetrologyDataset& dataset, const std::string& path);
// The text SaveMetrologyDataset writes.
std::string MetrologyDatasetJson(const MetrologyDataset& dataset);

// Joint i of `robot` in SI from the unit of robot controllers (and of the
// "joints_deg" keys): revolute joints in degrees, prismatic joints in mm.
double JointFromDegreesOrMm(const RobotModel& robot, int i, double value);

// Checks that spans the captures: joint count, station index, reflector
// index, measurement kind; `where` prefixes the message.
Status ValidateCaptures(const MetrologyDataset& dataset, const std::string& where);

}  // namespace robocal::metrology
