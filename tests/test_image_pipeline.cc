// The image-level pipeline against the observation-level one (issue 4,
// acceptance "simulate images -> calibrate reaches parameter errors within
// 1.5x those of the observation-level run on the same poses and noise";
// docs/adjustment.md "Image datasets and circle-centre bias").
//
// Per seed: the paper's camera cell (share/scenarios/paper_camera.json: real
// camera plugin, halcon_640x500 plate through the halcon_circles plugin), 10
// poses at 0.55-0.75 m (mark diameters ~20-30 px). Each capture is rendered
// with the TRUE camera and pose plus Gaussian grey-level noise, detected, and
// calibrated with the circle-centre bias correction. In parallel the same
// captures are calibrated from the exact projected circle centres plus
// Gaussian pixel noise. Parameter errors against the truth are compared per
// group (RMS over parameters and seeds).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robocal/calibration.h"
#include "robocal/circle_bias.h"
#include "robocal/file_io.h"
#include "robocal/image_observations.h"
#include "robocal/image_renderer.h"
#include "robocal/initialization.h"
#include "robocal/nominal_model.h"
#include "robocal/parameter_blocks.h"
#include "robocal/plugin_context.h"
#include "robocal/scenario_io.h"
#include "robocal/simulator.h"
#include "support/build_flavour.h"
#include "test_paths.h"

namespace robocal {
namespace {

// Parameter groups of the comparison.
enum Group {
  kJointLengths,
  kJointAngles,
  kHandEyeTranslation,
  kHandEyeRotation,
  kCameraC,
  kNumGroups
};
const char* const kGroupNames[kNumGroups] = {"joint lengths [mm]", "joint angles [deg]",
                                             "hand-eye t [mm]", "hand-eye R [deg]",
                                             "camera c [um]"};
constexpr int kNoiseDraws = 8;
const double kGroupScale[kNumGroups] = {1e3, 180.0 / M_PI, 1e3, 180.0 / M_PI, 1e6};

int GroupOf(const std::string& name) {
  const std::string suffix = name.substr(name.find('.') + 1);
  if (name.rfind("joint", 0) == 0) {
    return (suffix == "d" || suffix == "a") ? kJointLengths : kJointAngles;
  }
  if (name.rfind("hand_eye.", 0) == 0) {
    const bool translation = suffix == "tx" || suffix == "ty" || suffix == "tz";
    return translation ? kHandEyeTranslation : kHandEyeRotation;
  }
  if (name == "camera.c") return kCameraC;
  return -1;
}

// Sums of squared errors and counts per group.
struct GroupErrors {
  double sum_squares[kNumGroups] = {};
  double weight_sum[kNumGroups] = {};
  int count[kNumGroups] = {};
  // Adds the squared errors of `result` with `weight` (1 / draws for averages).
  void Add(const CalibrationResult& result, const SystemState& truth, double weight = 1.0) {
    for (const std::string& name : result.estimated_names) {
      const int group = GroupOf(name);
      if (group < 0) continue;
      const double error =
          GetNamedValue(name, result.state).value() - GetNamedValue(name, truth).value();
      sum_squares[group] += weight * error * error;
      count[group] += 1;
      weight_sum[group] += weight;
    }
  }
  double Rms(int group) const {
    return weight_sum[group] > 0.0 ? std::sqrt(sum_squares[group] / weight_sum[group]) : 0.0;
  }
};

CalibrationProblemInput ProblemFor(const Simulation& simulation, const Scenario& scenario,
                                   const ProjectiveSensor& sensor,
                                   const std::vector<std::vector<ImagePoint>>& points) {
  CalibrationProblemInput input;
  input.sensor = &sensor;
  input.start = StateLayoutFor(simulation.dataset, sensor);
  input.estimated = DefaultFreeParameterNames(input.start, /*with_offsets=*/true);
  input.control_points = scenario.control_points;
  std::vector<CaptureObservations> all = CapturesFromDataset(simulation.dataset);
  EXPECT_EQ(all.size(), points.size());
  for (size_t k = 0; k < all.size() && k < points.size(); ++k) {
    if (points[k].empty()) continue;  // target not found in that image
    all[k].points = points[k];
    input.captures.push_back(all[k]);
  }
  const StatusOr<InitializationResult> initial = InitializePoses(input);
  EXPECT_TRUE(initial.ok()) << initial.message();
  if (initial.ok()) input.start = initial->state;
  return input;
}

// The paper's camera cell with closer poses (marks >= ~20 px), its true
// sensor and the halcon_circles target, all through the plugin registry.
struct Cell {
  Scenario scenario;
  std::unique_ptr<ProjectiveSensor> sensor;
  std::unique_ptr<PointTarget> target;
};

void MakeCell(int poses, Cell* cell) {
  StatusOr<Scenario> loaded = LoadScenario("paper_camera");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  cell->scenario = std::move(loaded).value();
  Scenario& scenario = cell->scenario;
  ASSERT_TRUE(scenario.target_from_plugin) << "halcon_circles plugin not found by the registry";
  scenario.poses.per_station = poses;
  scenario.poses.min_distance = 0.55;
  scenario.poses.max_distance = 0.75;
  scenario.poses.min_visible_fraction = 0.4;
  scenario.poses.max_tilt = 45.0 * M_PI / 180.0;
  StatusOr<std::unique_ptr<ProjectiveSensor>> sensor = CreateScenarioSensor(scenario);
  ASSERT_TRUE(sensor.ok()) << sensor.message();
  cell->sensor = std::move(sensor).value();
  StatusOr<std::string> definition = ReadTextFile(scenario.target_definition_file);
  ASSERT_TRUE(definition.ok()) << definition.message();
  const std::string folder =
      scenario.target_definition_file.substr(0, scenario.target_definition_file.find_last_of('/'));
  StatusOr<std::unique_ptr<PointTarget>> created =
      GlobalPluginRegistry().CreatePointTarget(scenario.target_plugin, *definition, folder);
  ASSERT_TRUE(created.ok()) << created.message();
  cell->target = std::move(created).value();
}

std::string TempDir(const std::string& name) {
  const std::string dir = std::string(robocal::test_paths::BinaryDir()) + "/test_tmp/" + name;
  std::filesystem::create_directories(dir);
  return dir;
}

// T_s_w of a capture in the true state equals the simulator's true camera pose.
TEST(ImagePipeline, CaptureSensorFromWorldIsTheSimulatedPose) {
  Cell cell;
  ASSERT_NO_FATAL_FAILURE(MakeCell(3, &cell));
  SimulationOptions options;
  options.seed = 5;
  options.noise_px = 0.0;
  const Simulation simulation = Simulate(cell.scenario, options).value();
  const std::vector<CaptureObservations> captures = CapturesFromDataset(simulation.dataset);
  ASSERT_EQ(captures.size(), simulation.captures.size());
  for (size_t k = 0; k < captures.size(); ++k) {
    const Rigid3d T_s_w = CaptureSensorFromWorld(simulation.truth, captures[k]);
    const Rigid3d& expected = simulation.captures[k].T_s_w;
    EXPECT_LT((T_s_w.rotation - expected.rotation).norm(), 1e-9) << k;
    EXPECT_LT((T_s_w.translation - expected.translation).norm(), 1e-9) << k;
  }
}

// Observations that are exactly the ellipse centres of the true circles
// (projected centre + the true bias): plain adjustment is pulled off the
// truth, the bias-corrected one converges back to it.
TEST(ImagePipeline, BiasCorrectionRecoversTruthFromExactEllipseCentres) {
  Cell cell;
  ASSERT_NO_FATAL_FAILURE(MakeCell(10, &cell));
  SimulationOptions options;
  options.seed = 21;
  options.noise_px = 0.0;
  const Simulation simulation = Simulate(cell.scenario, options).value();
  std::map<int, ControlPoint> by_id;
  for (const ControlPoint& point : cell.scenario.control_points) by_id[point.id] = point;
  std::vector<std::vector<ImagePoint>> ellipse_centres;
  for (const CaptureObservations& capture : CapturesFromDataset(simulation.dataset)) {
    const Rigid3d T_s_w = CaptureSensorFromWorld(simulation.truth, capture);
    std::vector<ImagePoint> points = capture.points;
    for (ImagePoint& point : points) {
      ASSERT_EQ(by_id.count(point.id), 1u) << point.id;
      ASSERT_GT(by_id[point.id].radius, 0.0);
      StatusOr<Eigen::Vector2d> bias = CircleCentreBias(
          *cell.sensor, simulation.truth.intrinsics.data(), T_s_w, by_id[point.id]);
      ASSERT_TRUE(bias.ok()) << bias.message();
      point.p_i += *bias;
    }
    ellipse_centres.push_back(points);
  }
  const CalibrationProblemInput input =
      ProblemFor(simulation, cell.scenario, *cell.sensor, ellipse_centres);
  const CalibrationResult plain = Calibrate(input, CalibrationOptions()).value();
  const BiasCorrectedCalibration corrected = CalibrateWithCircleBiasCorrection(
      input, CalibrationOptions(), BiasCorrectionOptions()).value();
  const double c_truth = GetNamedValue("camera.c", simulation.truth).value();
  const double plain_error = std::abs(GetNamedValue("camera.c", plain.state).value() - c_truth);
  const double corrected_error =
      std::abs(GetNamedValue("camera.c", corrected.result.state).value() - c_truth);
  std::printf("camera.c error: plain %.3g m, bias-corrected %.3g m; sigma0 %.3g -> %.3g px; "
              "%d points, mean %.4f px, max %.4f px, %d round(s), last change %.2g px\n",
              plain_error, corrected_error, plain.sigma0, corrected.result.sigma0,
              corrected.bias.corrected_points, corrected.bias.mean_correction_px,
              corrected.bias.max_correction_px, corrected.bias.rounds,
              corrected.bias.last_change_px);
  EXPECT_TRUE(corrected.bias.converged);
  EXPECT_LE(corrected.bias.rounds, 3);
  EXPECT_GT(plain.sigma0, 1e-3);            // the bias is not a pure parameter change
  EXPECT_LT(corrected.result.sigma0, 1e-4);  // corrected points fit the model
  EXPECT_GT(plain_error, 1e-8);
  EXPECT_LT(corrected_error, 0.02 * plain_error);
  EXPECT_GT(corrected.bias.mean_correction_px, 0.0);
  EXPECT_GE(corrected.bias.max_correction_px, corrected.bias.mean_correction_px);
  ASSERT_FALSE(corrected.result.notes.empty());
  EXPECT_EQ(corrected.result.notes.back().rfind("circle-centre bias correction: ", 0), 0u)
      << corrected.result.notes.back();

  // No capture selected: nothing corrected, the plain solution.
  BiasCorrectionOptions none;
  none.correct_capture.assign(input.captures.size(), false);
  const BiasCorrectedCalibration untouched =
      CalibrateWithCircleBiasCorrection(input, CalibrationOptions(), none).value();
  EXPECT_EQ(untouched.bias.corrected_points, 0);
  EXPECT_EQ(untouched.bias.rounds, 0);
  EXPECT_DOUBLE_EQ(GetNamedValue("camera.c", untouched.result.state).value(),
                   GetNamedValue("camera.c", plain.state).value());
}

// Detection of image captures: found -> points; an image without the target
// -> one skipped line, no points; an unreadable file -> an error naming it.
TEST(ImagePipeline, DetectImageCapturesSkipsImagesWithoutTarget) {
  Cell cell;
  ASSERT_NO_FATAL_FAILURE(MakeCell(1, &cell));
  SimulationOptions options;
  options.seed = 11;
  options.noise_px = 0.0;
  const Simulation simulation = Simulate(cell.scenario, options).value();
  const std::string dir = TempDir("image_pipeline_detect");
  RenderOptions render;
  render.num_threads = 2;
  const GrayImage plate = RenderTargetImage(*cell.target, *cell.sensor, simulation.truth.intrinsics,
                                            simulation.captures[0].T_s_w, render)
                              .value();
  ASSERT_TRUE(WritePng(plate, dir + "/plate.png").ok());
  GrayImage blank = plate;
  std::fill(blank.pixels.begin(), blank.pixels.end(), std::uint8_t{128});
  ASSERT_TRUE(WritePng(blank, dir + "/blank.png").ok());

  Dataset dataset = simulation.dataset;
  dataset.path = dir + "/dataset.json";
  dataset.target.plugin = cell.scenario.target_plugin;
  dataset.target.definition_file = cell.scenario.target_definition_file;
  Capture image_capture = dataset.stations[0].captures[0];
  image_capture.source = ObservationSource::kImage;
  image_capture.points.clear();
  dataset.stations[0].captures.assign(2, image_capture);
  dataset.stations[0].captures[0].image_file = dir + "/plate.png";
  dataset.stations[0].captures[1].image_file = dir + "/blank.png";
  const std::unique_ptr<PointTarget> target = CreateDatasetTarget(dataset).value();
  const ImageDetectionSummary summary = DetectImageCaptures(*target, &dataset).value();
  EXPECT_EQ(summary.images, 2);
  EXPECT_EQ(summary.detected, 1);
  EXPECT_GT(dataset.stations[0].captures[0].points.size(), 100u);
  EXPECT_EQ(summary.points, static_cast<int>(dataset.stations[0].captures[0].points.size()));
  EXPECT_TRUE(dataset.stations[0].captures[1].points.empty());
  ASSERT_EQ(summary.skipped.size(), 1u);
  EXPECT_NE(summary.skipped[0].find("stations[0].captures[1]"), std::string::npos)
      << summary.skipped[0];
  EXPECT_NE(summary.skipped[0].find("target not found"), std::string::npos) << summary.skipped[0];
  EXPECT_EQ(CapturesFromDataset(dataset).size(), 1u);

  Dataset missing = dataset;
  missing.stations[0].captures.resize(1);
  missing.stations[0].captures[0].points.clear();
  missing.stations[0].captures[0].image_file = dir + "/no_such_image.png";
  const StatusOr<ImageDetectionSummary> failed = DetectImageCaptures(*target, &missing);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.message().find("no_such_image.png"), std::string::npos) << failed.message();
  EXPECT_NE(failed.message().find("stations[0].captures[0]"), std::string::npos)
      << failed.message();

  Dataset no_target = dataset;
  no_target.target.definition_file.clear();
  EXPECT_FALSE(CreateDatasetTarget(no_target).ok());
}

TEST(ImagePipeline, ImageLevelErrorsWithinFactorOfObservationLevel) {
  Cell cell;
  ASSERT_NO_FATAL_FAILURE(MakeCell(10, &cell));
  const Scenario& scenario = cell.scenario;
  const ProjectiveSensor* sensor = cell.sensor.get();
  const PointTarget* target = cell.target.get();

  RenderOptions render;
  render.noise_sigma_grey = 3.0;
  render.num_threads = 2;
  render.supersampling = 2;
  PixelRayCache cache;

  GroupErrors image_errors, observation_errors, uncorrected_errors;
  // The RMS comparison below is over all 8 seeds; the sanitized tree runs
  // one seed through the same code (support/build_flavour.h).
  const int num_seeds = testing::SeedsForThisBuild(8, 1);
  for (std::uint64_t seed = 11; seed < 11 + static_cast<std::uint64_t>(num_seeds); ++seed) {
    const auto t0 = std::chrono::steady_clock::now();
    SimulationOptions simulation_options;
    simulation_options.seed = seed;
    simulation_options.noise_px = 0.0;  // exact projected centres in the dataset
    StatusOr<Simulation> simulated = Simulate(scenario, simulation_options);
    ASSERT_TRUE(simulated.ok()) << simulated.message();
    const Simulation& simulation = *simulated;
    const std::vector<CaptureObservations> exact = CapturesFromDataset(simulation.dataset);
    ASSERT_EQ(exact.size(), simulation.captures.size());

    // Image level: render with the truth, detect.
    std::vector<std::vector<ImagePoint>> detected(exact.size());
    int found = 0;
    for (size_t k = 0; k < simulation.captures.size(); ++k) {
      render.noise_seed = seed * 1000 + k;
      StatusOr<GrayImage> image = RenderTargetImage(*target, *sensor, simulation.truth.intrinsics,
                                                    simulation.captures[k].T_s_w, render, &cache);
      ASSERT_TRUE(image.ok()) << image.message();
      const Detection detection = target->Detect(*image);
      if (detection.found) {
        detected[k] = detection.points;
        ++found;
      } else {
        std::printf("seed %llu capture %zu (tilt %.1f deg, %.0f %% visible): %s\n",
                    static_cast<unsigned long long>(seed), k,
                    simulation.captures[k].tilt * 180.0 / M_PI,
                    100.0 * simulation.captures[k].visible_fraction, detection.message.c_str());
      }
    }
    ASSERT_GE(found, 6) << "seed " << seed << ": target found in only " << found << " images";
    const CalibrationProblemInput image_input = ProblemFor(simulation, scenario, *sensor, detected);
    StatusOr<BiasCorrectedCalibration> image_result = CalibrateWithCircleBiasCorrection(
        image_input, CalibrationOptions(), BiasCorrectionOptions());
    ASSERT_TRUE(image_result.ok()) << image_result.message();
    EXPECT_TRUE(image_result->bias.converged);
    EXPECT_GT(image_result->bias.corrected_points, 0);

    // Observation level on the same captures and control points: the exact
    // projected centre of each detected mark plus N(0, sigma^2) per
    // coordinate. sigma is the detector's effective point noise on these
    // images, measured as the image-level sigma0 after bias correction (the
    // RMS of the residuals corrected for the degrees of freedom, i.e. noise
    // plus whatever detection error the model cannot absorb): both runs then
    // see the same amount of point noise, and the comparison tests that the
    // image path adds no error beyond that (no leftover bias, no wrong ids).
    // The observation-level error is averaged over kNoiseDraws draws on these
    // poses (it is cheap), so that the reference is the expected error of
    // the poses rather than one more random number.
    const double sigma = image_result->result.sigma0;
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sigma);
    double observation_sigma0 = 0.0;
    for (int draw = 0; draw < kNoiseDraws; ++draw) {
      std::vector<std::vector<ImagePoint>> noisy(exact.size());
      for (size_t k = 0; k < exact.size(); ++k) {
        std::map<int, Eigen::Vector2d> by_id;
        for (const ImagePoint& point : exact[k].points) by_id[point.id] = point.p_i;
        for (const ImagePoint& point : detected[k]) {
          const auto it = by_id.find(point.id);
          if (it == by_id.end()) continue;  // detected but projected outside the image
          noisy[k].push_back({point.id, it->second + Eigen::Vector2d(noise(rng), noise(rng))});
        }
      }
      const CalibrationProblemInput observation_input =
          ProblemFor(simulation, scenario, *sensor, noisy);
      StatusOr<CalibrationResult> observation_result =
          Calibrate(observation_input, CalibrationOptions());
      ASSERT_TRUE(observation_result.ok()) << observation_result.message();
      observation_errors.Add(*observation_result, simulation.truth, 1.0 / kNoiseDraws);
      observation_sigma0 += observation_result->sigma0 / kNoiseDraws;
    }
    // For the record: the same images without the bias correction.
    StatusOr<CalibrationResult> uncorrected = Calibrate(image_input, CalibrationOptions());
    ASSERT_TRUE(uncorrected.ok()) << uncorrected.message();
    uncorrected_errors.Add(*uncorrected, simulation.truth);

    image_errors.Add(image_result->result, simulation.truth);
        const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf(
        "seed %llu: %d/%zu images, sigma0 image %.4f px (uncorrected %.4f), observation %.4f px; "
        "bias: %d points, mean %.4f max %.4f px, %d round(s); %.1f s\n",
        static_cast<unsigned long long>(seed), found, exact.size(), sigma,
        image_result->bias.sigma0_uncorrected, observation_sigma0,
        image_result->bias.corrected_points, image_result->bias.mean_correction_px,
        image_result->bias.max_correction_px, image_result->bias.rounds, seconds);
  }

  if (!testing::ChecksStatisticsOverSeeds()) return;
  // The bias correction matters: without it the focal length is off by far
  // more than the noise explains (measured 13x on these seeds).
  EXPECT_GT(uncorrected_errors.Rms(kCameraC), 2.0 * image_errors.Rms(kCameraC));
  for (int group = 0; group < kNumGroups; ++group) {
    const double image_rms = image_errors.Rms(group) * kGroupScale[group];
    const double observation_rms = observation_errors.Rms(group) * kGroupScale[group];
    const double uncorrected_rms = uncorrected_errors.Rms(group) * kGroupScale[group];
    std::printf(
        "%-20s RMS error image-level %.5f (without bias correction %.5f), observation-level "
        "%.5f, ratio %.2f\n",
        kGroupNames[group], image_rms, uncorrected_rms, observation_rms,
        image_rms / observation_rms);
    ASSERT_GT(image_errors.count[group], 0) << kGroupNames[group];
    EXPECT_LE(image_rms, 1.5 * observation_rms) << kGroupNames[group];
  }
}

}  // namespace
}  // namespace robocal
