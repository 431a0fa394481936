// Dataset format v1 in memory (docs/dataset-format.md, schema
// docs/dataset.schema.json). All values SI; all paths absolute (relative paths
// in the file resolve against the file's folder).
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robocal/rigid3.h"
#include "robocal/robot_model.h"
#include "robocal/status.h"
#include "robocal/target_model.h"

namespace robocal {

enum class ObservationSource { kImage, kPoints, kCloud };

struct Capture {
  // Exactly one of joints / T_b_t is set. T_b_t (flange pose) selects the
  // hand-eye-only mode for the whole dataset.
  std::optional<std::vector<double>> joints;  // rad or m per joint
  std::optional<Rigid3d> T_b_t;
  std::optional<double> time_s;

  ObservationSource source = ObservationSource::kPoints;
  std::string image_file;            // kImage
  std::vector<ImagePoint> points;    // kPoints (and filled by detection for kImage)
  std::string cloud_file;            // kCloud
  std::vector<double> point_weights; // optional, one per point (P_ll diagonal)
};

struct Station {
  std::string name;
  std::vector<Capture> captures;
};

struct SensorConfig {
  std::string plugin;          // e.g. "camera"
  int image_width = 0;
  int image_height = 0;
  std::string distortion;      // "division" | "polynomial" (cameras)
  std::map<std::string, double> start;  // start values by parameter name, SI
  std::string config_json;     // the whole "sensor" object, for the plugin
};

struct TargetConfig {
  std::string plugin;            // e.g. "halcon_circles"
  std::string definition_file;   // absolute; empty when only points are given
  std::vector<ControlPoint> control_points;  // explicit list, if given
};

// Job options that may live in the dataset ("calibration" object) and be
// overridden on the command line.
struct JobOptions {
  std::vector<std::string> fix;   // parameter names to fix, e.g. "joint2.theta"
  std::vector<std::string> free;  // parameter names to free, e.g. "camera.sy"
};

// Identification of the file format: {"format": "robocal-dataset", "version": 1}.
constexpr const char* kDatasetFormatName = "robocal-dataset";
constexpr int kDatasetFormatVersion = 1;

// Limits and margins of the loader's physical checks (docs/dataset-format.md
// "Checks beyond the schema").
constexpr int kMaxImageSidePx = 20000;       // image_size_px: at most this per side
constexpr double kImageMarginFraction = 0.05;  // points may lie this fraction of the
                                               // image size outside the image

struct Dataset {
  std::string path;       // absolute path of the dataset file
  std::string base_dir;   // its folder
  RobotModel robot;
  SensorConfig sensor;
  TargetConfig target;
  std::vector<Station> stations;
  JobOptions options;
  // Fingerprints (robocal/fingerprint.h) of the datasets this one was made
  // from, nearest first: `robocal detect` writes its input's fingerprint here,
  // so the truth of a simulated cell still belongs to the detected dataset
  // (docs/cli.md "Fingerprints"). Empty for an original dataset.
  std::vector<std::string> derived_from;

  bool HandEyeOnly() const;   // captures carry flange poses, not joints
  int NumCaptures() const;
  // True when some capture names an image whose points are not yet detected.
  bool HasUndetectedImages() const;
  int NumPoints() const;      // pre-extracted image points over all captures
};

// The top-level keys LoadDataset accepts, and those it requires. The schema
// docs/dataset.schema.json lists the same (tests/test_dataset_schema.cc).
const std::vector<std::string>& DatasetTopLevelKeys();
const std::vector<std::string>& DatasetRequiredTopLevelKeys();

// Loads and validates a dataset file. Every failure is one line naming the
// file, the field (JSON path) and what was expected, e.g.
//   "cell.json: stations[0].captures[3].joints_deg: expected an array of 6
//    numbers (robot ur5e has 6 joints), got an array of 5 elements".
// Referenced files (robot, target definition, images, clouds) must exist.
StatusOr<Dataset> LoadDataset(const std::string& path);

// Writes a dataset to `path`, atomically (temporary file, fsync, rename). The
// robot is written inline, the target as its control points (plus its
// definition file, if any), joints in SI (`joints`, bit-exact), file paths
// relative to the folder of `path` when below it. Each capture is written as
// its `source` says: kPoints -> "points" (with "weights"), kImage -> "image"
// (its points are not written), kCloud -> "cloud". A dataset whose captures
// hold points (simulate, detect) is so written in the observation-level form.
// LoadDataset(path) gives back the same dataset.
Status SaveDataset(const Dataset& dataset, const std::string& path);

}  // namespace robocal
