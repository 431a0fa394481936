// Calibration from external metrology in the Gauss-Markov model (paper
// Section 5.3 with the functional model of metrology_model.h): the
// existing adjustment core (AdjustmentProblem: Levenberg-Marquardt over the
// named blocks) and the one FinishResult of every kind (sigma0 eq. 26, C_xx
// eq. 27, Gruen's tests, degeneracy, undetermined parameters, range
// warnings). Unknowns x: world_base[l] (the tracker in the base), the joint
// offsets Delta (paper selection, Section 3.3), hand_eye (tracker_6dof:
// T_s_t, the body from the flange; tracker_points: fixed at I) and the
// reflector offsets camera.<reflector>_x|y|z (tracker_points), plus any
// model extension on the chain enabled in the start state.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "metrology_dataset.h"
#include "robocal/adjustment_problem.h"
#include "robocal/calibration.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal::metrology {

struct MetrologyProblemInput {
  SystemState start;                   // x^(0) and the fixed values
  std::vector<std::string> estimated;  // names, canonical order
  std::vector<MetrologyCapture> captures;
  MetrologyConfig sensor;
  // > 0: each capture's term under a Cauchy loss of this scale (whitened
  // units, i.e. x the stated sigma), the robust start of the gross-error
  // test (metrology_gross_errors.h); its statistics are not Gauss-Markov's.
  double robust_scale = 0.0;
};

// One observation's residual f(x^) - l, unwhitened: a reflector (3: m) or a
// pose (6: m, rad).
struct MetrologyResidual {
  int capture = 0;     // index into the input's captures
  int reflector = -1;  // tracker_points: the reflector; tracker_6dof: -1
  Eigen::VectorXd error;
  bool rejected = false;  // left out by the gross-error test (metrology_gross_errors.h)
};

struct MetrologyCalibration {
  // functional_model "gauss_markov"; sigma0 is unitless (the rows are
  // whitened with the stated sigma, so 1 = as stated); rms_distance_m is
  // rms_position_m (what the discovery loop reports).
  CalibrationResult result;
  std::vector<MetrologyResidual> residuals;
  double rms_position_m = 0.0;  // sqrt(mean |position error|^2) over observations
  double rms_rotation_rad = 0.0;  // tracker_6dof: sqrt(mean angle^2)
};

// The start state of a dataset: nominal kinematics, zero offsets, the
// sensor's parameter layout and start values, the dataset's "start"
// values by name; world_base (and, tracker_6dof, hand_eye) not given there
// from a closed-form fit of the measured against the nominal tool positions
// (Umeyama). Errors name an unknown start parameter.
StatusOr<SystemState> MetrologyStartState(const MetrologyDataset& dataset);

// DefaultFreeParameterNames without hand_eye for tracker_points, then the
// dataset's calibration.fix/free, then `fix` / `free` (ApplyFixFree).
StatusOr<std::vector<std::string>> MetrologyEstimatedNames(const MetrologyDataset& dataset,
                                                           const SystemState& start,
                                                           const std::vector<std::string>& fix,
                                                           const std::vector<std::string>& free);

// The whitened residual terms, one per capture, into `problem` (whose state
// has input.start's layout), with the model extensions enabled there at
// their hooks (joint space and kinematic parameters only).
Status AddMetrologyTerms(const MetrologyProblemInput& input, AdjustmentProblem* problem);

// The unwhitened residuals of `captures` under `state` (prediction minus
// measurement), e.g. of held-out captures; the extensions enabled in
// `state` act as in the adjustment.
StatusOr<std::vector<MetrologyResidual>> PredictResiduals(const SystemState& state,
                                                          const MetrologyConfig& sensor,
                                                          const std::vector<MetrologyCapture>& captures);

// The whitened residual vector of each capture (rows 3 per reflector, 6 per pose).
StatusOr<std::vector<Eigen::VectorXd>> WhitenedResiduals(const SystemState& state,
                                                         const MetrologyConfig& sensor,
                                                         const std::vector<MetrologyCapture>& captures);

// sqrt(mean |e_position|^2) and sqrt(mean angle^2) of the residuals not
// rejected.
void RmsOf(const std::vector<MetrologyResidual>& residuals, double* position_m, double* rotation_rad);

StatusOr<MetrologyCalibration> CalibrateMetrology(const MetrologyProblemInput& input,
                                                  const AdjustmentOptions& options);

// Dataset -> start and estimated set (the problem CalibrateMetrology solves).
StatusOr<MetrologyProblemInput> MetrologyProblemOf(const MetrologyDataset& dataset,
                                                   const std::vector<std::string>& fix,
                                                   const std::vector<std::string>& free);

}  // namespace robocal::metrology
