// The one discovery loop (docs/discovery.md "The loop") over an observation
// kind. Images (Gauss-Markov, image_discovery.cc) and 3D scans
// (Gauss-Helmert, scan_discovery.cc) implement DiscoveryObservations; the
// loop itself - score tests, Holm, classes of inseparable candidates, the
// winner, the refit, the held-out decision, the fixing proposals - is written
// once, here, and knows nothing about pixels or planes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/adjustment_problem.h"
#include "robocal/calibration.h"
#include "robocal/discovery.h"
#include "robocal/effect_library.h"
#include "robocal/residual_diagnostics.h"
#include "robocal/score_test.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"

namespace robocal {

// A model the loop tests: its state (x^ and the enabled extensions, with the
// fixed values) and its estimated set.
struct ModelUnderTest {
  SystemState state;
  std::vector<std::string> estimated;
};

// Adds `parameters` to model->estimated and puts the set in the canonical
// order of FlattenState(model->state) (the kinds' Extend()).
void EstimateInCanonicalOrder(const std::vector<std::string>& parameters, ModelUnderTest* model);

// The score tests of an observation kind's candidates outside a fitted model
// (score_test.h), before Holm and classes: each CandidateResult has
// `candidate`, `test` and `in_range` set.
struct CandidateScores {
  std::unique_ptr<ScoreTester> tester;
  std::vector<CandidateResult> candidates;
  double sigma0 = 0.0;  // of the scored model, in the kind's unit
  int redundancy = 0;
};

// The score tests of `candidates` on scores->tester, appended to
// scores->candidates: each one's test and whether its predicted values lie in
// the physical ranges of its parameters (ParameterRangesOf(state), *state the
// scored state). A candidate with a parameter in `estimated` is skipped (it
// is in the model). The kinds' Score() share it.
void ScoreCandidatesOutside(const std::vector<Candidate>& candidates,
                            const std::vector<std::string>& estimated, SystemState* state,
                            CandidateScores* scores);

// What the loop needs from an observation kind. Residual vectors are
// whitened, v = sqrt(P) (f(x) - l), in the kind's unit (px, m), with
// RowsPerPoint() rows per observed point.
class DiscoveryObservations {
 public:
  virtual ~DiscoveryObservations() = default;

  // The adjustment of `model` on the fit observations, from model.state.
  virtual StatusOr<CalibrationResult> Fit(const ModelUnderTest& model) const = 0;
  // The score tests of the kind's candidates outside `model`, which is the
  // solution of a Fit().
  virtual StatusOr<CandidateScores> Score(const ModelUnderTest& model) const = 0;
  // The whitened residuals of the held-out observations predicted by
  // `model` (empty when nothing is held out).
  virtual StatusOr<Eigen::VectorXd> HoldoutResiduals(const ModelUnderTest& model) const = 0;
  // `model` with the candidate's parameters estimated (its extension enabled
  // at 0 where it has one), the estimated set in canonical order.
  virtual Status Extend(const Candidate& candidate, ModelUnderTest* model) const = 0;
  // What data would tell two inseparable candidates apart (one line).
  virtual std::string SeparatedBy(const Candidate& a, const Candidate& b) const = 0;
  // The RMS the fit reports (px: CalibrationResult::rms_px; m: rms_distance_m).
  virtual double FitRms(const CalibrationResult& result) const = 0;
  virtual int RowsPerPoint() const = 0;
  // The unit of residuals and RMS values ("px", "m"), and how the progress
  // lines print them (px as px; m as mm).
  virtual std::string Unit() const = 0;
  virtual std::string DisplayUnit() const { return Unit(); }
  virtual double DisplayScale() const { return 1.0; }
  // The dataset gives flange poses, not joint readings (HandEyeOnly()).
  virtual bool HandEyeOnly() const = 0;
  // The fit observations in groups (captures, scans) for the cross-validated
  // decisions: the station of each group (folds are stratified by station).
  virtual std::vector<int> FitGroupStations() const = 0;
  // The adjustment of `model` on the fit observations without the groups j
  // with left_out[j], from model.state.
  virtual StatusOr<CalibrationResult> FitLeavingOut(const ModelUnderTest& model,
                                                    const std::vector<bool>& left_out) const = 0;
  // The whitened residuals of every fit group j with selected[j] predicted by
  // `model` (empty vectors for the others, and for a group of which no point
  // is predicted).
  virtual StatusOr<std::vector<Eigen::VectorXd>> PredictFitGroups(
      const ModelUnderTest& model, const std::vector<bool>& selected) const = 0;
  // K-fold cross-validated predictions of the fit groups: group j predicted
  // by `model` fitted without the groups of its fold (fold_of_group[j] in
  // 0..folds-1; empty vectors for groups of which no point is predicted).
  // With a FitProblem(): one Gauss-Newton step from the fit for each fold
  // (OneStepCrossValidation); else a refit per fold (FitLeavingOut).
  virtual StatusOr<std::vector<Eigen::VectorXd>> CrossValidatedPredictions(
      const ModelUnderTest& model, const std::vector<int>& fold_of_group, int folds) const;
  // Threads for the kind's linearisations.
  virtual int NumThreads() const { return 1; }
  // The sensor whose interior orientation the fits estimate (not owned), or
  // null: it says which of its parameters are 0 for "no effect"
  // (SensorModel::StartValues), so that only those are proposed for fixing at 0.
  virtual const SensorModel* Sensor() const { return nullptr; }
  // The adjustment problem of `model` on the fit observations, finalized,
  // built at *state (model.state, which the problem points into), the
  // `capture` of each term the index of its fit group; nullptr: the kind has
  // none, and the cross-validation refits (the default).
  virtual StatusOr<std::unique_ptr<AdjustmentProblem>> FitProblem(const ModelUnderTest& /*model*/,
                                                                  SystemState* /*state*/) const {
    return std::unique_ptr<AdjustmentProblem>();
  }
  // Structure left at the final fitted model that no candidate's basis can
  // follow (images: local_structure.h), as unexplained.<variable> entries
  // significant at alpha after Holm over the kind's own family (none by default).
  virtual std::vector<UnexplainedStructure> LocalStructure(const ModelUnderTest& /*model*/,
                                                           const CalibrationResult& /*result*/,
                                                           double /*alpha*/) const {
    return {};
  }
  // Binned residuals of the fit observations at a fitted model (none by default).
  virtual std::vector<ResidualDiagnostic> Diagnostics(const ModelUnderTest& /*model*/,
                                                      const CalibrationResult& /*result*/) const {
    return {};
  }
};

// Holm over the identifiable candidates (AssignHolmAdjusted), each one's
// nearest other named candidate, and the classes of named candidates whose
// projected signatures correlate above kClassCorrelation (union-find);
// `observations` says what would separate a class's members.
std::vector<EquivalenceClass> ClassifyCandidates(const DiscoveryObservations& observations,
                                                 CandidateScores* scores);

// The cross-validated predictions of the groups (terms' `capture`) of a
// problem at its fit x^ by one Gauss-Newton step per fold: without the
// groups of fold f the normal equations are N - N_f, the gradient g - g_f
// (N_f = sum A_j^T A_j, g_f = sum A_j^T v_j over the fold's groups, whitened),
// so that
//   dx_f = -(N - N_f)^-1 (g - g_f),   e_j = v_j + A_j dx_f   (j in fold f)
// exact for a linear model, and for the reprojection model near x^ off by
// the second-order terms of dx_f (tests/test_discovery_cross_validation.cc
// compares it with refits). A fold whose N - N_f is singular (it held the
// only groups of some parameter; AnalyseNormalMatrix) returns an error naming
// the fold and an undetermined combination.
StatusOr<std::vector<Eigen::VectorXd>> OneStepCrossValidation(const AdjustmentProblem& problem,
                                                              const std::vector<int>& fold_of_group,
                                                              int folds, int num_threads);

// Does the model `after` predict the groups worse than `before`, beyond the
// spread over groups? Per group j the rise of its square sum,
//   delta_j = |e_a,j|^2 - |e_b,j|^2,
// over the n groups mean(delta) and its standard error s / sqrt(n), and
//   t = mean(delta) / (s / sqrt(n)),  p = P(t(n - 1) > t)
// (one-sided; Student's t with n - 1 degrees of freedom from t^2 ~ F(1, n - 1)).
// The groups' predictions are independent of each other's noise when each
// comes from a fit without it (CrossValidatedPredictions). `worse` without t:
// a group's point count differs between the two (points predicted by one
// model only); then the RMS must fall.
HoldoutComparison CompareGroupPredictions(const std::vector<Eigen::VectorXd>& before,
                                          const std::vector<Eigen::VectorXd>& after,
                                          int rows_per_point);

// The loop of discovery.h from `baseline` (its start and estimated set; the
// first Fit() is the baseline fit). The report's RMS values are in
// observations.Unit().
StatusOr<DiscoveryReport> RunDiscoveryLoop(const DiscoveryObservations& observations,
                                           const ModelUnderTest& baseline,
                                           const DiscoveryLoopOptions& options,
                                           const DiscoveryProgress& progress = {});

// True when the sensor's own start value of interior parameter `component`
// (SensorModel::StartValues, every other one given as in `state`) is 0: 0 is
// that parameter's "no effect" (a distortion coefficient, a depth scale), not
// a value that must be measured (c, s) or derived (c_x, c_y at the image centre).
bool SensorZeroMeansNoEffect(const SensorModel& sensor, const SystemState& state,
                             const std::string& component);

// Whether an insignificant estimated parameter may be proposed for fixing
// at 0: joint offsets, extensions (0 = no effect) and the sensor's interior
// parameters whose own start value (SensorModel::StartValues, the others
// given as in `state`) is 0, e.g. the camera's distortion terms; never poses
// or the sensor's other parameters (c, s, c_x, c_y), and no interior
// parameter when `sensor` is null.
bool FixableAtZero(const std::string& name, const SystemState& state, const SensorModel* sensor);

}  // namespace robocal
