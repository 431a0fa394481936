// The one-step cross-validation of discovery's decisions
// (OneStepCrossValidation, discovery_loop.h) against the refits it replaces:
// on the paper's camera cell with a joint-2 error the model lacks, each
// fold's prediction of its captures by one Gauss-Newton step from the fit
// and by a refit without the fold agree far below the prediction errors
// themselves, and so do the decisions built on them.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "robocal/adjustment_problem.h"
#include "robocal/calibration.h"
#include "robocal/camera_calibration.h"
#include "robocal/discovery.h"
#include "robocal/discovery_loop.h"
#include "robocal/holdout_split.h"
#include "robocal/plugin_context.h"
#include "robocal/simulator.h"

namespace robocal {
namespace {

constexpr int kFolds = 5;

// The paper cell, 20 captures, with joint 2's angle off by
// 1 mrad * cos(2 (q2 + q3)) (a structure the DHHM model cannot follow).
CameraCalibrationRun BentCell() {
  const Scenario scenario = LoadDefaultScenario().value();
  SimulationOptions options;
  options.seed = 41;
  options.poses = 20;
  Simulation simulation = Simulate(scenario, options).value();
  for (Station& station : simulation.dataset.stations) {
    for (Capture& capture : station.captures) {
      std::vector<double>& q = *capture.joints;
      q[1] += 1e-3 * std::cos(2.0 * (q[1] + q[2]));
    }
  }
  CameraCalibrationJob job;
  job.outlier_rejection.enabled = false;
  StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&simulation.dataset, job);
  EXPECT_TRUE(run.ok()) << run.message();
  return std::move(run).value();
}

// The reprojection problem of `input` at its start (the fit), finalized.
struct ProblemAtFit {
  explicit ProblemAtFit(const CalibrationProblemInput& input) : state(input.start) {
    problem = std::make_unique<AdjustmentProblem>(&state);
    EXPECT_TRUE(problem->SetEstimated(input.estimated).ok());
    std::vector<std::string> notes;
    EXPECT_TRUE(AddReprojectionTerms(input, problem.get(), &notes).ok());
    EXPECT_TRUE(problem->Finalize().ok());
  }
  SystemState state;
  std::unique_ptr<AdjustmentProblem> problem;
};

TEST(DiscoveryCrossValidation, OneStepPredictionsAgreeWithRefits) {
  CameraCalibrationRun run = BentCell();
  CalibrationProblemInput input = run.input;
  input.start = run.result.state;
  input.estimated = run.result.estimated_names;
  std::vector<int> stations;
  for (const CaptureObservations& capture : input.captures) stations.push_back(capture.station);
  const std::vector<int> fold_of = AssignFolds(stations, kFolds, 3);

  const ProblemAtFit at_fit_problem(input);
  const AdjustmentProblem& problem = *at_fit_problem.problem;
  StatusOr<std::vector<Eigen::VectorXd>> one_step =
      OneStepCrossValidation(problem, fold_of, kFolds, 2);
  ASSERT_TRUE(one_step.ok()) << one_step.message();

  double error_square = 0.0, difference_square = 0.0;
  std::vector<Eigen::VectorXd> refit(input.captures.size());
  for (int f = 0; f < kFolds; ++f) {
    CalibrationProblemInput training = input;
    training.captures.clear();
    std::vector<CaptureObservations> held_out;
    for (size_t j = 0; j < input.captures.size(); ++j) {
      (fold_of[j] == f ? held_out : training.captures).push_back(input.captures[j]);
    }
    StatusOr<CalibrationResult> fitted = Calibrate(training, CalibrationOptions());
    ASSERT_TRUE(fitted.ok()) << fitted.message();
    size_t k = 0;
    for (size_t j = 0; j < input.captures.size(); ++j) {
      if (fold_of[j] != f) continue;
      StatusOr<Eigen::VectorXd> predicted =
          PredictionResiduals(input, {held_out[k++]}, fitted->state);
      ASSERT_TRUE(predicted.ok()) << predicted.message();
      ASSERT_EQ(predicted->size(), (*one_step)[j].size()) << "capture " << j;
      refit[j] = *predicted;
      error_square += predicted->squaredNorm();
      difference_square += (*predicted - (*one_step)[j]).squaredNorm();
    }
  }
  const double ratio = std::sqrt(difference_square / error_square);
  std::printf("one-step vs refit: RMS difference %.3g of the RMS prediction error\n", ratio);
  EXPECT_LT(ratio, 0.01);

  // The decision against the fit itself (no fold left out) is the same.
  std::vector<Eigen::VectorXd> at_fit(input.captures.size());
  problem.VisitTerms(1, [&](size_t t, const Eigen::VectorXd& v, const Eigen::MatrixXd&) {
    at_fit[static_cast<size_t>(problem.Terms()[t].capture)] = v;
  });
  const HoldoutComparison by_refit = CompareGroupPredictions(at_fit, refit, 2);
  const HoldoutComparison by_step = CompareGroupPredictions(at_fit, *one_step, 2);
  std::printf("t: refit %.3f, one step %.3f\n", by_refit.z, by_step.z);
  EXPECT_NEAR(by_step.z, by_refit.z, 0.02 * std::abs(by_refit.z) + 0.02);
  EXPECT_EQ(by_step.worse, by_refit.worse);
}

TEST(DiscoveryCrossValidation, AFoldThatLeavesAParameterUndeterminedIsNamed) {
  CameraCalibrationRun run = BentCell();
  CalibrationProblemInput input = run.input;
  input.start = run.result.state;
  input.estimated = run.result.estimated_names;
  const ProblemAtFit at_fit_problem(input);
  const AdjustmentProblem& problem = *at_fit_problem.problem;
  // Every capture in fold 0 but one: the training set cannot determine the model.
  std::vector<int> fold_of(input.captures.size(), 0);
  fold_of[0] = 1;
  StatusOr<std::vector<Eigen::VectorXd>> one_step = OneStepCrossValidation(problem, fold_of, 2, 1);
  ASSERT_FALSE(one_step.ok());
  EXPECT_NE(one_step.message().find("fold 1 of 2: the other folds do not determine the model"),
            std::string::npos)
      << one_step.message();
}

}  // namespace
}  // namespace robocal
