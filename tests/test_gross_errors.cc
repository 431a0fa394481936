// Gross-error detection (gross_errors.h) on the simulated default scenario:
// points moved by 50 px (1 % and 10 %), one point moved far outside the
// image, two captures with swapped joint readings; and no rejection on clean
// data.
#include "robocal/gross_errors.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "robocal/camera_calibration.h"
#include "robocal/plugin_context.h"
#include "robocal/simulator.h"

namespace robocal {
namespace {

constexpr int kPoses = 20;

struct Cell {
  Simulation simulation;
  std::set<std::pair<int, int>> moved;  // (capture index over all stations, point id)
};

Cell SimulatedCell(std::uint64_t seed) {
  const Scenario scenario = LoadDefaultScenario().value();
  SimulationOptions options;
  options.seed = seed;
  options.poses = kPoses;
  return Cell{Simulate(scenario, options).value(), {}};
}

// Moves `fraction` of all points by `distance_px` in a random direction.
void MovePoints(double fraction, double distance_px, std::uint64_t seed, Cell* cell) {
  std::mt19937_64 random(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  int j = 0;
  for (Station& station : cell->simulation.dataset.stations) {
    for (Capture& capture : station.captures) {
      for (ImagePoint& point : capture.points) {
        if (uniform(random) >= fraction) continue;
        const double angle = 2.0 * M_PI * uniform(random);
        point.p_i += distance_px * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        cell->moved.insert({j, point.id});
      }
      ++j;
    }
  }
}

// bias_correction: the circle-centre bias rounds on the simulated points
// too (correct_pre_extracted), the path of circles detected in images.
CameraCalibrationRun Calibrated(Dataset dataset, bool rejection = true,
                                bool bias_correction = false) {
  CameraCalibrationJob job;
  job.outlier_rejection.enabled = rejection;
  job.correct_pre_extracted = bias_correction;
  StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&dataset, job);
  EXPECT_TRUE(run.ok()) << run.message();
  return std::move(run).value();
}

int NumPoints(const Dataset& dataset) {
  int n = 0;
  for (const Station& station : dataset.stations) {
    for (const Capture& capture : station.captures) n += static_cast<int>(capture.points.size());
  }
  return n;
}

// RMS over the estimated parameters of (estimate - truth) / sigma_reference.
double NormalisedError(const CalibrationResult& result, const SystemState& truth,
                       const CalibrationResult& reference) {
  std::map<std::string, double> true_value;
  for (const NamedValue& value : FlattenState(truth)) true_value[value.name] = value.value;
  std::map<std::string, double> reference_std;
  for (const ParameterEstimate& p : reference.parameters) reference_std[p.name] = p.std;
  double sum = 0.0;
  int n = 0;
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated || reference_std[p.name] <= 0.0) continue;
    const double e = (p.value - true_value.at(p.name)) / reference_std[p.name];
    sum += e * e;
    ++n;
  }
  return std::sqrt(sum / n);
}

struct Counts {
  int moved_rejected = 0;
  int good_rejected = 0;
};

Counts CountRejections(const CalibrationResult& result, const Cell& cell) {
  Counts counts;
  for (const RejectedPoint& point : result.rejected_points) {
    if (cell.moved.count({point.capture, point.point_id}) != 0) {
      ++counts.moved_rejected;
    } else {
      ++counts.good_rejected;
    }
  }
  return counts;
}

void CheckMovedPoints(double fraction, double error_ratio, std::uint64_t seed) {
  const Cell clean = SimulatedCell(seed);
  const CameraCalibrationRun clean_run = Calibrated(clean.simulation.dataset);
  ASSERT_TRUE(clean_run.result.rejected_points.empty());
  Cell cell = SimulatedCell(seed);
  MovePoints(fraction, 50.0, seed + 1000, &cell);
  const CameraCalibrationRun run = Calibrated(cell.simulation.dataset);
  const Counts counts = CountRejections(run.result, cell);
  const int good = NumPoints(cell.simulation.dataset) - static_cast<int>(cell.moved.size());
  const double clean_error =
      NormalisedError(clean_run.result, clean.simulation.truth, clean_run.result);
  const double error = NormalisedError(run.result, cell.simulation.truth, clean_run.result);
  std::printf("seed %llu, %.0f %% moved by 50 px: %zu moved, %d rejected, %d of %d good "
              "rejected, %zu captures rejected; sigma0 %.4f (clean %.4f); normalised error "
              "%.3f (clean %.3f), ratio %.3f\n",
              static_cast<unsigned long long>(seed), 100 * fraction, cell.moved.size(),
              counts.moved_rejected, counts.good_rejected, good,
              run.result.rejected_captures.size(), run.result.sigma0, clean_run.result.sigma0,
              error, clean_error, error / clean_error);
  EXPECT_EQ(counts.moved_rejected, static_cast<int>(cell.moved.size()));
  EXPECT_LE(counts.good_rejected, 0.001 * good);
  // Worst first (rejection_order.h): within one round (one critical value)
  // the list is in non-increasing T.
  const std::vector<RejectedPoint>& rejected = run.result.rejected_points;
  for (size_t k = 1; k < rejected.size(); ++k) {
    if (rejected[k].critical != rejected[k - 1].critical) continue;
    EXPECT_GE(rejected[k - 1].T, rejected[k].T) << "rejected points " << k - 1 << " and " << k;
  }
  EXPECT_TRUE(run.result.rejected_captures.empty());
  EXPECT_LE(error, error_ratio * clean_error);
}

TEST(GrossErrors, OnePercentMovedBy50PxAllRejected) { CheckMovedPoints(0.01, 1.1, 41); }

TEST(GrossErrors, TenPercentMovedBy50PxAllRejected) { CheckMovedPoints(0.10, 1.3, 42); }

TEST(GrossErrors, OnePointFarOutsideTheImageRejected) {
  const std::uint64_t seed = 43;
  const Cell clean = SimulatedCell(seed);
  const CameraCalibrationRun clean_run = Calibrated(clean.simulation.dataset);
  Cell cell = SimulatedCell(seed);
  ImagePoint& point = cell.simulation.dataset.stations[0].captures[3].points[5];
  point.p_i = Eigen::Vector2d(-5000.0, 99999.0);
  const CameraCalibrationRun run = Calibrated(cell.simulation.dataset);
  ASSERT_EQ(run.result.rejected_points.size(), 1u);
  EXPECT_EQ(run.result.rejected_points[0].capture, 3);
  EXPECT_EQ(run.result.rejected_points[0].point_id, point.id);
  EXPECT_TRUE(run.result.rejected_captures.empty());
  const double clean_error =
      NormalisedError(clean_run.result, clean.simulation.truth, clean_run.result);
  const double error = NormalisedError(run.result, cell.simulation.truth, clean_run.result);
  std::printf("one point at (-5000, 99999) px: normalised error %.3f (clean %.3f), sigma0 %.4f "
              "(clean %.4f)\n", error, clean_error, run.result.sigma0, clean_run.result.sigma0);
  EXPECT_LE(error, 1.1 * clean_error);
}

void ExpectSwappedCapturesRejectedByName(bool bias_correction) {
  Cell cell = SimulatedCell(44);
  std::vector<Capture>& captures = cell.simulation.dataset.stations[0].captures;
  ASSERT_GT(captures.size(), 8u);
  std::swap(captures[2].joints, captures[7].joints);
  const CameraCalibrationRun run = Calibrated(cell.simulation.dataset, true, bias_correction);
  ASSERT_EQ(run.bias.has_value(), bias_correction);
  std::set<std::string> labels;
  for (const RejectedCapture& capture : run.result.rejected_captures) {
    labels.insert(capture.label);
    std::printf("rejected %s: %s\n", capture.label.c_str(), capture.reason.c_str());
  }
  std::printf("%zu points rejected besides, sigma0 %.4f\n", run.result.rejected_points.size(),
              run.result.sigma0);
  EXPECT_EQ(labels, (std::set<std::string>{run.input.captures[2].label,
                                           run.input.captures[7].label}));
  EXPECT_TRUE(run.result.converged);
  EXPECT_LE(run.result.rejected_points.size(), 2u);
  EXPECT_LT(run.result.sigma0, 1.5);  // 1 px noise; 122 px with the swap kept
}

TEST(GrossErrors, CapturesWithSwappedJointReadingsRejectedByName) {
  ExpectSwappedCapturesRejectedByName(false);
}

// Issue 22 (a): with the circle-centre bias correction (circles detected in
// images) the gross-error tests ran not at all (sigma0 122 px, nothing
// rejected); they run before the bias rounds, which then see the inliers.
TEST(GrossErrors, CapturesWithSwappedJointReadingsRejectedByNameWithBiasCorrection) {
  ExpectSwappedCapturesRejectedByName(true);
}

TEST(GrossErrors, NoRejectionOnCleanDataAndTheSameResultAsWithout) {
  for (std::uint64_t seed : {51, 52, 53, 54}) {
    const Cell cell = SimulatedCell(seed);
    const CameraCalibrationRun with = Calibrated(cell.simulation.dataset, true);
    const CameraCalibrationRun without = Calibrated(cell.simulation.dataset, false);
    EXPECT_TRUE(with.result.rejected_points.empty()) << "seed " << seed;
    EXPECT_TRUE(with.result.rejected_captures.empty()) << "seed " << seed;
    EXPECT_EQ(with.result.sigma0, without.result.sigma0) << "seed " << seed;
    for (size_t k = 0; k < with.result.parameters.size(); ++k) {
      EXPECT_EQ(with.result.parameters[k].value, without.result.parameters[k].value);
    }
  }
}

}  // namespace
}  // namespace robocal
