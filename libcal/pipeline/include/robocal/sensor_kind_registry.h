// Sensor kinds with a file format of their own (issue 22; docs/plugins.md
// "What a new sensor kind touches"). Cameras and 3D point sensors share the
// robocal-dataset and run_calibration.h; a further kind has its own dataset
// and scenario formats and registers, from its own plugins/<kind>/ folder,
// one entry keyed by them:
//
//   ROBOCAL_REGISTER_SENSOR_KIND(MakeMyKind);   // in a .cc linked into robocal
//
// The top-level commands (simulate, validate, calibrate, evaluate, discover,
// import, report)
// read the input's "format" first (FindSensorKindOfDataset,
// FindKindScenario) and hand a registered kind's files to its entry, with the
// options they share; they check and write the outputs themselves (all files
// or none, never over an input), so an entry returns what to write, never
// writes. Every failure is one line naming the file and the field; `stage`
// tells bad input (kInput) from a failed computation (later stages).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "robocal/pipeline_setup.h"
#include "robocal/calibration.h"
#include "robocal/run_calibration.h"
#include "robocal/status.h"

namespace robocal {

// A file an entry computed, `name` relative to the command's output folder.
struct KindOutputFile {
  std::string name;
  std::string text;
};

// Each run gives back its files and the lines the command prints (its
// summary), in order.
struct KindSimulateRequest {
  std::string scenario_path;  // resolved by FindKindScenario
  std::string out;            // the output folder as given (paths inside the files)
  std::uint64_t seed = 1;
  double noise_factor = 1.0;  // x the sensor's stated sigma (0: noise-free)
  double error_factor = 1.0;  // x the scenario's joint error amplitudes
  std::optional<int> poses;   // fit captures per station (default: the scenario's)
  std::vector<std::string> inject;  // --inject items, in the kind's syntax
};
struct KindSimulation {
  std::vector<KindOutputFile> files;  // dataset.json first
  std::vector<std::string> lines;
};

struct KindCalibration {
  CalibrationResult result;                 // its dataset_fingerprint set from the job
  std::vector<std::string> lines;           // the summary table (--report: the entry's `report`)
};

struct KindEvaluateRequest {
  std::string dataset;
  std::string result;   // "": calibrate the fit captures here
  std::string holdout;  // "": the kind's own split of `dataset`
};
struct KindEvaluation {
  std::string evaluation_json;
  std::vector<std::string> lines;
};

struct KindDiscoverRequest {
  std::string dataset;
  double holdout = 0.3;  // share of each station's captures held out
  std::uint64_t seed = 1;
  int folds = 0;
  int decision_folds = -1;  // -1: the kind's default
  double alpha = 0.01;
  double min_separability = 1e-3;
  int max_iterations = 6;
  bool propose_fixing = true;
  std::function<void(const std::string&)> progress;  // one line per call
};
struct KindDiscovery {
  std::string discovery_json;
  CalibrationResult final_result;  // result.json of the extended model
  std::vector<std::string> lines;
};

// `robocal import <format> INPUT -o DATASET` for a kind's foreign files.
struct KindImportRequest {
  std::string input;
  std::string output;  // the dataset to write (paths inside it)
  std::string robot;   // "": the input's own robot
};
struct KindImport {
  std::string dataset_text;
  std::vector<std::string> lines;
};
struct KindImporter {
  std::string format;       // the FORMAT argument of `robocal import`
  std::string description;  // one line for `robocal import --help`
  std::function<StatusOr<KindImport>(const KindImportRequest&)> run;
};

// `robocal report` (and calibrate --report) of a kind's result: figures
// the page shows beside the common ones (the cell, the correlation matrix,
// the evaluation), each a file the entry computed (SVG or PNG bytes).
struct KindReportFigure {
  std::string file;   // e.g. "residuals_per_capture.svg"
  std::string title;
  std::string caption;
  std::string content;
};
// A capture for the cell figure: the robot drawn at its joint angles (rad
// or m, the model's q), the tool (sensor) frame at T_b_t(q) T_s_t^-1.
struct KindReportCapture {
  int station = 0;
  std::vector<double> joints;
};
struct KindReport {
  std::vector<KindReportFigure> figures;
  std::vector<KindReportCapture> captures;  // in dataset order
};

struct SensorKindEntry {
  std::string name;             // the plugin folder's name, shown in robocal --help
  std::string dataset_format;   // the "format" of its dataset files
  std::string scenario_format;  // the "format" of its scenario files
  // The kind's own scenarios (its folder's scenarios/, found here in the
  // build tree; installed beside share/scenarios); "" for none.
  std::string scenario_folder;
  std::vector<std::string> help_examples;  // command lines for `robocal --help`
  // `robocal validate`: the loader's checks and those calibrate makes before
  // the adjustment; the summary lines.
  std::function<StatusOr<std::vector<std::string>>(const std::string& dataset)> validate;
  std::function<StatusOr<KindSimulation>(const KindSimulateRequest&)> simulate;
  std::function<StatusOr<KindCalibration>(const std::string& dataset, const CalibrationJob& job,
                                          PipelineStage* stage)>
      calibrate;
  std::function<StatusOr<KindEvaluation>(const KindEvaluateRequest&, PipelineStage* stage)> evaluate;
  std::function<StatusOr<KindDiscovery>(const KindDiscoverRequest&, PipelineStage* stage)> discover;
  std::vector<KindImporter> importers;
  // The report's figures of a result of this kind's dataset; null: the
  // common figures only.
  std::function<StatusOr<KindReport>(const std::string& result, const std::string& dataset)> report;
};

// Every registered kind, in registration order.
const std::vector<SensorKindEntry>& SensorKinds();

// The kind whose dataset_format is the "format" of the JSON file at `path`;
// null when the file cannot be read, is no JSON object, or has another
// format (the robocal-dataset reader then reports it as before).
const SensorKindEntry* FindSensorKindOfDataset(const std::string& path);

// A scenario named as `robocal simulate --scenario` takes it (a file, or a
// name under share/scenarios or a kind's scenario_folder) whose "format" is
// a kind's scenario_format; kind null otherwise.
struct KindScenario {
  const SensorKindEntry* kind = nullptr;
  std::string path;
};
KindScenario FindKindScenario(const std::string& name_or_path);

// The importer of that format name, or null.
const KindImporter* FindKindImporter(const std::string& format);

namespace internal {
struct SensorKindRegistrar {
  explicit SensorKindRegistrar(SensorKindEntry entry);
};
}  // namespace internal

// Registers the entry `make()` returns at static initialisation. Use in a .cc
// linked into the executable as an object (an OBJECT library), not only into
// a static archive, whose unreferenced objects the linker drops.
#define ROBOCAL_REGISTER_SENSOR_KIND(make) \
  static const ::robocal::internal::SensorKindRegistrar robocal_sensor_kind_registrar_##make{make()}

}  // namespace robocal
