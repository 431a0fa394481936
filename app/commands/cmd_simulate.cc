// robocal simulate (docs/cli.md, docs/simulation.md): a scenario -> DIR/dataset.json
// (observation-level) + DIR/truth.json; with --images also DIR/images/*.png and
// DIR/dataset_images.json, the image-level dataset of the same captures. A
// scenario of a sensor kind with files of its own (sensor_kind_registry.h)
// goes to that kind, which gives back the files to write.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "cli_common.h"
#include "cmd_simulate_capture.h"
#include "robocal/dataset.h"
#include "robocal/effect_injection.h"
#include "robocal/effect_rendering.h"
#include "robocal/image_renderer.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/file_io.h"
#include "robocal/scenario_io.h"
#include "robocal/sensor_kind_registry.h"
#include "robocal/simulator.h"
#include "robocal/truth_io.h"
#include "staged_folder.h"

namespace robocal::cli {
namespace {

struct SimulateArguments {
  std::string out;
  std::string scenario = "paper_camera";
  std::uint64_t seed = 1;
  std::optional<double> noise_px;
  std::optional<double> noise_mm;
  std::optional<int> cloud_stride;
  double error_factor = 1.0;
  std::optional<int> poses;
  std::string fixed_at = "truth";
  bool images = false;
  double image_noise_grey = 2.0;
  double blur_px = 0.0;
  int supersampling = 3;
  std::vector<std::string> inject;  // NAME=VALUE, docs/discovery.md "Simulator injection"
  double capture_interval_s = 0.0;  // > 0: captures carry time_s = k * interval
  std::optional<double> noise_factor;  // scenarios of a kind with files of its own
  std::vector<std::string> camera_or_scan_options;  // those given (camera and 3D scenarios only)
};

// time_s = k * interval for the k-th capture in dataset order (station by
// station), the clock of the time-dependent effects (docs/discovery.md
// "Capture time"); interval 0 writes no times.
void SetCaptureTimes(double interval_s, Dataset* dataset) {
  if (!(interval_s > 0.0)) return;
  size_t order = 0;
  for (Station& station : dataset->stations) {
    for (Capture& capture : station.captures) {
      capture.time_s = interval_s * static_cast<double>(order++);
    }
  }
}

// Renders one PNG per capture from the true camera pose (image_renderer.h)
// and returns the image-level dataset: the same captures with `image`
// instead of `points`, so that calibrate runs the detection itself. With
// injected effects (`injected` not null) the images are rendered from the
// perturbed model (effect_rendering.h).
Dataset RenderImages(const Scenario& scenario, const Simulation& simulation,
                     const SimulateArguments& arguments, InjectedImageModel* injected) {
  const std::string& dir = arguments.out;
  if (!scenario.target_from_plugin) {
    throw CommandError(kExitNotImplemented,
                       "simulate --images: the scenario's target plugin \"" +
                           scenario.target_plugin +
                           "\" is not installed (only its generated point grid is available), "
                           "so there is nothing to render");
  }
  const std::string text =
      ValueOrThrow(ReadTextFile(scenario.target_definition_file), kExitBadInput);
  const std::string folder =
      scenario.target_definition_file.substr(0, scenario.target_definition_file.find_last_of('/'));
  std::unique_ptr<PointTarget> target = ValueOrThrow(
      GlobalPluginRegistry().CreatePointTarget(scenario.target_plugin, text, folder), kExitBadInput);
  std::unique_ptr<ProjectiveSensor> sensor = ValueOrThrow(CreateScenarioSensor(scenario), kExitBadInput);
  ThrowIfError(EnsureDirectory(dir + "/images"));
  PixelRayCache cache;
  RenderOptions options;
  options.supersampling = arguments.supersampling;
  options.blur_sigma_px = arguments.blur_px;
  options.noise_sigma_grey = arguments.image_noise_grey;
  Dataset image_dataset = simulation.dataset;
  for (Station& station : image_dataset.stations) {
    for (Capture& capture : station.captures) {
      capture.points.clear();
      capture.point_weights.clear();
    }
  }
  std::vector<size_t> next_in_station(image_dataset.stations.size(), 0);
  std::vector<size_t> first_in_station(image_dataset.stations.size(), 0);
  for (size_t l = 1; l < image_dataset.stations.size(); ++l) {
    first_in_station[l] = first_in_station[l - 1] + image_dataset.stations[l - 1].captures.size();
  }
  const std::vector<double> times = CaptureTimes(simulation.dataset);
  const PointTarget& rendered_target = injected != nullptr ? injected->Target(*target) : *target;
  const ProjectiveSensor& rendered_sensor = injected != nullptr ? injected->Sensor() : *sensor;
  for (size_t k = 0; k < simulation.captures.size(); ++k) {
    options.noise_seed = simulation.seed * 1000003ULL + k;
    const SimulatedCapture& capture = simulation.captures[k];
    Rigid3d T_s_w = capture.T_s_w;
    if (injected != nullptr) {
      const size_t order = first_in_station[capture.station] + next_in_station[capture.station];
      T_s_w = ValueOrThrow(
          injected->SensorFromWorld(capture.station, capture.joints, capture.T_s_w, times.at(order)),
                           kExitFailure);
    }
    GrayImage image =
        ValueOrThrow(RenderTargetImage(rendered_target, rendered_sensor, simulation.truth.intrinsics,
                                       T_s_w, options, &cache),
                     kExitFailure);
    char name[64];
    std::snprintf(name, sizeof(name), "/images/station%d_capture%03zu.png", capture.station, k);
    ThrowIfError(WritePng(image, dir + name), kExitFailure);
    Capture& image_capture =
        image_dataset.stations.at(capture.station).captures.at(next_in_station[capture.station]++);
    image_capture.source = ObservationSource::kImage;
    image_capture.image_file = std::filesystem::absolute(dir + name).lexically_normal().string();
  }
  return image_dataset;
}


// --inject on a 3D scenario: sensor.depth_scale=S or sensor.depth_offset=O
// (m) move the sensor's true interior parameter away from the scenario's
// truth, which the dataset's start values (and a model that keeps them
// fixed) do not know (docs/discovery.md "Scan datasets").
void InjectSensorTruth(const std::vector<std::string>& items, Scenario* scenario) {
  for (const std::string& item : items) {
    const size_t equals = item.find('=');
    const std::string name = item.substr(0, equals);
    if (name != "sensor.depth_scale" && name != "sensor.depth_offset") {
      throw CommandError(kExitBadInput, "simulate --inject \"" + item + "\": scenario " +
                                            scenario->name +
                                            " has a 3D sensor; expected sensor.depth_scale=S or "
                                            "sensor.depth_offset=O (m)");
    }
    double value = 0.0;
    try {
      size_t used = 0;
      value = std::stod(item.substr(equals + 1), &used);
      if (used != item.size() - equals - 1 || !std::isfinite(value)) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw CommandError(kExitBadInput,
                         "simulate --inject \"" + item + "\": expected a finite number after '='");
    }
    scenario->camera_truth[name.substr(7)] += value;
  }
}

// A 3D scenario: DIR/clouds/*.ply, DIR/dataset.json (captures with "cloud"),
// DIR/truth.json.
void RunSimulateScans(Scenario scenario, const SimulateArguments& arguments,
                      SimulationOptions options) {
  InjectSensorTruth(arguments.inject, &scenario);
  if (arguments.images) {
    throw CommandError(kExitBadInput, "simulate --images: scenario " + scenario.name +
                                          " has a 3D sensor; its captures are point clouds");
  }
  if (arguments.noise_px) {
    throw CommandError(kExitBadInput, "simulate --noise-px: scenario " + scenario.name +
                                          " has a 3D sensor; use --noise-mm");
  }
  if (arguments.noise_mm) options.noise_m = *arguments.noise_mm * 1e-3;
  options.pixel_stride = arguments.cloud_stride;
  CheckOutput(arguments.out + "/clouds", {}, OutputKind::kFolder);
  // Written as a whole: two runs into one folder never mix (staged_folder.h).
  StagedFolder staged(arguments.out);
  options.cloud_folder = staged.path() + "/clouds";
  Simulation simulation = ValueOrThrow(Simulate(scenario, options), kExitFailure);
  SetCaptureTimes(arguments.capture_interval_s, &simulation.dataset);
  const std::string dataset_file = staged.path() + "/dataset.json";
  ThrowIfError(SaveDataset(simulation.dataset, dataset_file), kExitFailure);
  // truth.json names its dataset by the fingerprint `calibrate` and
  // `evaluate` compute from the files just written (clouds included), so
  // that a truth of another run (another seed) is refused.
  const std::string fingerprint =
      DatasetFingerprint(ValueOrThrow(LoadDataset(dataset_file), kExitFailure));
  ThrowIfError(SaveTruth(simulation, scenario, staged.path() + "/truth.json", {fingerprint}),
               kExitFailure);
  ThrowIfError(staged.Commit(), kExitFailure);
  size_t points = 0;
  for (const SimulatedCapture& capture : simulation.captures) points += capture.cloud_points;
  std::cout << "robocal simulate: scenario " << scenario.name << ", seed " << simulation.seed
            << ", noise " << simulation.noise_m * 1e3 << " mm, error factor "
            << simulation.error_factor << ", fixed parameters at "
            << FixedAtName(simulation.fixed_at) << "\n"
            << "  " << simulation.captures.size() << " scans, " << points << " points (target "
            << scenario.target_plugin << ")\n"
            << "  wrote " << arguments.out << "/dataset.json, " << arguments.out
            << "/truth.json, " << arguments.out << "/clouds/\n";
}

// A scenario of a sensor kind with files of its own
// (robocal/sensor_kind_registry.h): the options every kind shares, the kind's files
// written as a whole into the output folder.
void RunSimulateKind(const KindScenario& scenario, const SimulateArguments& arguments) {
  if (!arguments.camera_or_scan_options.empty()) {
    throw CommandError(kExitBadInput, "simulate " + arguments.camera_or_scan_options.front() +
                                          ": scenario " + scenario.path + " is a " +
                                          scenario.kind->name +
                                          " scenario; it takes --seed, --error-factor, --poses, "
                                          "--noise-factor and --inject");
  }
  KindSimulateRequest request;
  request.scenario_path = scenario.path;
  request.out = arguments.out;
  request.seed = arguments.seed;
  request.noise_factor = arguments.noise_factor.value_or(1.0);
  request.error_factor = arguments.error_factor;
  request.poses = arguments.poses;
  request.inject = arguments.inject;
  const KindSimulation simulation =
      ValueOrThrow(scenario.kind->simulate(request), kExitBadInput);
  for (const KindOutputFile& file : simulation.files) {
    CheckOutput(arguments.out + "/" + file.name, {scenario.path});
  }
  StagedFolder staged(arguments.out);  // every file reaches the folder, or none
  ThrowIfError(WriteStagedFiles(staged, simulation.files), kExitFailure);
  ThrowIfError(staged.Commit(), kExitFailure);
  for (const std::string& line : simulation.lines) std::cout << line << "\n";
}

void RunSimulate(const SimulateArguments& arguments) {
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  for (const char* name : {"/dataset.json", "/dataset_images.json", "/truth.json"}) {
    CheckOutput(arguments.out + name, {arguments.scenario});
  }
  const KindScenario kind_scenario = FindKindScenario(ScenarioFileName(arguments.scenario));
  if (kind_scenario.kind != nullptr) {
    RunSimulateKind(kind_scenario, arguments);
    return;
  }
  if (arguments.noise_factor) {
    throw CommandError(kExitBadInput, "simulate --noise-factor: scenario " + arguments.scenario +
                                          " has a camera or a 3D sensor; use --noise-px or "
                                          "--noise-mm");
  }
  const Scenario scenario =
      ValueOrThrow(LoadScenario(ScenarioFileName(arguments.scenario)), kExitBadInput);
  if (!scenario.surface_target && (arguments.noise_mm || arguments.cloud_stride)) {
    throw CommandError(kExitBadInput, std::string("simulate ") +
                                          (arguments.noise_mm ? "--noise-mm" : "--cloud-stride") +
                                          ": scenario " + scenario.name +
                                          " has a camera; use --noise-px");
  }
  SimulationOptions options;
  options.seed = arguments.seed;
  options.noise_px = arguments.noise_px;
  options.error_factor = arguments.error_factor;
  options.poses = arguments.poses;
  options.fixed_at = arguments.fixed_at == "nominal" ? FixedAt::kNominal : FixedAt::kTruth;
  if (scenario.surface_target) {
    RunSimulateScans(scenario, arguments, options);
    return;
  }
  Simulation simulation = ValueOrThrow(Simulate(scenario, options), kExitFailure);
  SetCaptureTimes(arguments.capture_interval_s, &simulation.dataset);
  const SystemState truth_without_effects = simulation.truth;
  std::unique_ptr<ProjectiveSensor> sensor;  // outlives `injected`, which renders through it
  std::unique_ptr<InjectedImageModel> injected;
  if (!arguments.inject.empty()) {
    InjectedEffects effects;
    for (const std::string& item : arguments.inject) {
      ThrowIfError(ParseInjection(item, simulation.truth, &effects), kExitBadInput);
    }
    sensor = ValueOrThrow(CreateScenarioSensor(scenario), kExitBadInput);
    Eigen::Vector2d centre(0.5 * (sensor->ImageWidth() - 1), 0.5 * (sensor->ImageHeight() - 1));
    for (size_t k = 0; k < simulation.truth.intrinsic_names.size(); ++k) {
      if (simulation.truth.intrinsic_names[k] == "cx") centre.x() = simulation.truth.intrinsics[k];
      if (simulation.truth.intrinsic_names[k] == "cy") centre.y() = simulation.truth.intrinsics[k];
    }
    effects.lens_bump_centre_px = centre;
    if (arguments.images) {
      injected = ValueOrThrow(
          InjectedImageModel::Make(effects, truth_without_effects, *sensor, centre), kExitBadInput);
    }
    ThrowIfError(InjectEffects(effects, *sensor, scenario.control_points, centre, &simulation),
                 kExitFailure);
  }

  // Written as a whole: two runs into one folder never mix (staged_folder.h).
  StagedFolder staged(arguments.out);
  SimulateArguments in_staging = arguments;
  in_staging.out = staged.path();
  const std::string dataset_file = staged.path() + "/dataset.json";
  ThrowIfError(SaveDataset(simulation.dataset, dataset_file), kExitFailure);
  // The dataset must pass the checks every command runs on it (an injected
  // effect can move points out of the image): else the run fails with the
  // reason, and nothing reaches the output (the staging folder is removed).
  StatusOr<Dataset> reloaded = LoadDataset(dataset_file);
  if (!reloaded.ok()) {
    throw CommandError(kExitBadInput,
                       "simulate: the simulated dataset fails its own checks" +
                           std::string(arguments.inject.empty()
                                           ? ""
                                           : " (the --inject amplitudes are too large?)") +
                           ": " + reloaded.message());
  }
  // truth.json names the datasets it belongs to by their fingerprints (as
  // `calibrate` computes them from the files just written).
  std::vector<std::string> fingerprints = {DatasetFingerprint(*reloaded)};
  if (arguments.images) {
    const Dataset image_dataset = RenderImages(scenario, simulation, in_staging, injected.get());
    ThrowIfError(SaveDataset(image_dataset, staged.path() + "/dataset_images.json"), kExitFailure);
    fingerprints.push_back(DatasetFingerprint(
        ValueOrThrow(LoadDataset(staged.path() + "/dataset_images.json"), kExitFailure)));
  }
  ThrowIfError(SaveTruth(simulation, scenario, staged.path() + "/truth.json", fingerprints),
               kExitFailure);
  ThrowIfError(staged.Commit(), kExitFailure);

  size_t points = 0;
  for (const Station& station : simulation.dataset.stations) {
    for (const Capture& capture : station.captures) points += capture.points.size();
  }
  std::cout << "robocal simulate: scenario " << scenario.name << ", seed " << simulation.seed
            << ", noise " << simulation.noise_px << " px, error factor "
            << simulation.error_factor << ", fixed parameters at "
            << FixedAtName(simulation.fixed_at) << "\n"
            << "  " << simulation.captures.size() << " captures, " << points << " image points, "
            << scenario.control_points.size() << " control points ("
            << (scenario.target_from_plugin ? "target " + scenario.target_plugin
                                            : std::string("generated grid"))
            << ")\n"
            << "  wrote " << arguments.out << "/dataset.json, " << arguments.out << "/truth.json"
            << (arguments.images ? ", " + arguments.out + "/dataset_images.json, " +
                                       arguments.out + "/images/"
                                 : std::string())
            << "\n";
}

}  // namespace

void AddSimulateCommand(CLI::App& app) {
  auto arguments = std::make_shared<SimulateArguments>();
  CLI::App* command = app.add_subcommand(
      "simulate",
      "Simulates a robot cell (default: the paper's UR5e camera cell; paper-3d: the UR3e "
      "with a 3D sensor and the CAD frustum) and writes an observation-level dataset.json "
      "plus the ground truth truth.json (docs/simulation.md)");
  command->add_option("-o,--out", arguments->out, "output folder (required)");
  command->add_option("--scenario", arguments->scenario,
                      "scenario file, or a name under share/scenarios/ or a sensor kind's own "
                      "scenarios/ (robocal --help)")
      ->capture_default_str();
  command->add_option("--seed", arguments->seed, "random seed")->capture_default_str();
  command->add_option("--inject", arguments->inject,
                      "hide a model effect in the points (and, with --images, in the rendered "
                      "images), NAME=VALUE (SI), e.g. joint2.elastic=2e-4, "
                      "camera_decentering.P1=1e-4, joint3.drift.theta=2e-7, lens_bump=2, "
                      "joint3.cyclic5=3e-4, joint3.warmup=3e-4; 3D scenarios: "
                      "sensor.depth_scale=S, sensor.depth_offset=O (m); scenarios of a sensor kind "
                      "with files of its own: the kind's syntax, e.g. KIND=v1,v2,... for an "
                      "extension in the truth only (repeatable; docs/discovery.md, "
                      "docs/dataset-format.md)");
  AddNonNegativeOption(command, "--capture-interval-s", &arguments->capture_interval_s,
                       "write capture times time_s = k x this interval (s), k the capture's "
                       "order in the dataset; the clock of the drift effects (0: no times, "
                       "the capture order stands in)");
  command->add_option("--noise-px", arguments->noise_px,
                      "sigma of the Gaussian pixel noise (default: the scenario's)")
      ->check(kFiniteNonNegativeNumber);
  command->add_option("--noise-mm", arguments->noise_mm,
                      "3D scenarios: sigma of the point noise in mm, the sensor's precision "
                      "model (default: the scenario's; 0 = no noise)")
      ->check(kFiniteNonNegativeNumber);
  command->add_option("--cloud-stride", arguments->cloud_stride,
                      "3D scenarios: cast every n-th row and column of the sensor "
                      "(default: the scenario's scan.pixel_stride; 1 = all 1944 x 1200 rays)")
      ->check(CLI::Range(1, 64));
  AddNonNegativeOption(command, "--error-factor", &arguments->error_factor,
                       "factor on the Table 1 joint error amplitudes");
  command->add_option("--poses", arguments->poses,
                      "poses per station (default: the scenario's; at most " +
                          std::to_string(kMaxSimulatedPoses) + ")")
      ->check(CLI::Range(1, kMaxSimulatedPoses));
  command->add_option("--fixed-at", arguments->fixed_at,
                      "where the parameters that are not estimated stand in the dataset: "
                      "their true values (folded into the robot model) or nominal")
      ->check(CLI::IsMember({"truth", "nominal"}))
      ->capture_default_str();
  command->add_flag("--images", arguments->images,
                    "also render one PNG per capture and write dataset_images.json, the "
                    "image-level dataset that calibrate detects itself (needs the target plugin)");
  AddNonNegativeOption(command, "--image-noise-grey", &arguments->image_noise_grey,
                       "with --images: sigma of the Gaussian grey-level noise");
  AddNonNegativeOption(command, "--blur-px", &arguments->blur_px,
                       "with --images: sigma of the Gaussian defocus blur [px]");
  command->add_option("--supersampling", arguments->supersampling,
                      "with --images: n x n samples per pixel")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  command->add_option("--noise-factor", arguments->noise_factor,
                      "scenarios of a sensor kind with files of its own: noise as a multiple "
                      "of the sensor's stated sigma (default 1; 0: noise-free)")
      ->check(kFiniteNonNegativeNumber);
  AddSimulateCaptureCommand(command);
  command->callback([arguments, command] {
    if (!command->get_subcommands().empty()) return;  // simulate capture
    if (arguments->out.empty()) throw CommandError(kExitBadInput, "simulate: --out is required");
    arguments->camera_or_scan_options.clear();
    for (const char* option : {"--noise-px", "--noise-mm", "--cloud-stride", "--fixed-at",
                               "--images", "--image-noise-grey", "--blur-px", "--supersampling",
                               "--capture-interval-s"}) {
      if (command->count(option) > 0) arguments->camera_or_scan_options.push_back(option);
    }
    RunSimulate(*arguments);
  });
}

}  // namespace robocal::cli
