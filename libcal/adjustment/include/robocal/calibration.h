// Camera-guided robot calibration in the Gauss-Markov model (paper Section 5,
// eqs. 19-27; docs/adjustment.md).
//
// Functional model, one row pair per observed control point k of capture j at
// station l (eq. 19):
//   l_{l,j,k} = pi(T_s_t * T_t_b(q_{l,j}, Delta) * T_b_w,l * p_w,k, i)
// Unknowns x (eq. 21): hand_eye (T_s_t), world_base[l] (T_b_w,l), the joint
// offsets Delta (or none, in hand-eye-only mode where the captures carry
// the flange pose T_b_t), and the interior orientation i. Which of them are
// estimated is chosen by name; the others stay at their start values.
// Model extensions enabled in input.start (parameter_blocks.h) enter the
// chain at their hooks (reprojection_cost.h) and are estimated when named.
// Stochastic model: P_ll = diag(w) (Q_ll = I by default).
// Result: x^, sigma0^2 = v^T P v / r (eq. 26), r = n_l - n_x,
// C_xx = sigma0^2 (A^T P A)^-1 (eq. 27), and Gruen's test per parameter.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/adjustment_problem.h"
#include "robocal/adjustment_statistics.h"
#include "robocal/rigid3.h"
#include "robocal/sensor_model.h"
#include "robocal/status.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal {

// The observations of one image.
struct CaptureObservations {
  int station = 0;
  // Exactly one is set: joint readings (rad or m, SI) or the flange pose
  // T_b_t (hand-eye-only mode). All captures of a problem use the same kind.
  std::optional<std::vector<double>> joints;
  std::optional<Rigid3d> T_b_t;
  std::vector<ImagePoint> points;   // observed pixels, ids of control points
  std::vector<double> weights;      // P_ll diagonal per point (both coordinates); empty = 1
  std::string label;                // for messages, e.g. "stations[0].captures[3]"
  // Capture time t (s after the dataset's first capture) for time-dependent
  // model extensions (EffectContext::time_s); unset: the capture's index in
  // the problem.
  std::optional<double> time_s;
};

struct CalibrationProblemInput {
  SystemState start;                       // start values x^(0) (and the fixed values)
  std::vector<std::string> estimated;      // names of the estimated parameters
  std::vector<CaptureObservations> captures;
  std::vector<ControlPoint> control_points;  // p_w by id
  const ProjectiveSensor* sensor = nullptr;     // not owned; must outlive Calibrate()

  bool HandEyeOnly() const;
};

// The options of the adjustment (adjustment_problem.h).
using CalibrationOptions = AdjustmentOptions;

// f(x^) - l for one observed point, unweighted, in pixels.
struct ObservationResidual {
  int capture = 0;   // index into CalibrationProblemInput::captures
  int station = 0;
  int point_id = 0;
  double dx_px = 0.0;
  double dy_px = 0.0;
};

// An observed point left out by the gross-error test (gross_errors.h).
struct RejectedPoint {
  int capture = 0;            // index into CalibrationProblemInput::captures
  std::string capture_label;
  int point_id = 0;
  double T = 0.0;             // test value when it was rejected (ObservationTest::T)
  double critical = 0.0;      // the critical value it exceeded
  double dx_px = 0.0;         // residual f(x) - l at that fit, px
  double dy_px = 0.0;
};

// A capture left out as a unit (its points inconsistent with the others).
struct RejectedCapture {
  int capture = 0;
  std::string label;
  std::string reason;
};

// One measured 3D point after a Gauss-Helmert adjustment (scan_calibration.h):
// its condition value and the correction of the observation (eqs. 38-39).
struct ScanPointResidual {
  int scan = 0;               // index into ScanCalibrationInput::scans
  int station = 0;
  int point = 0;              // index into the scan's points
  int face = 0;               // the face it was assigned to at x^
  double distance_m = 0.0;    // d = (G pi)^T p at x^ (eq. 28), signed
  Eigen::Vector3d correction_m = Eigen::Vector3d::Zero();  // v = Q_ll B^T k (eqs. 38-39)
};

struct AdjustmentTimings {
  double jacobian_s = 0.0;    // Ceres Jacobian evaluations
  double solve_s = 0.0;       // rest of the minimiser (linear solves, residuals)
  double covariance_s = 0.0;  // N = A^T P A, degeneracy check, N^-1
  double total_s = 0.0;       // the whole Calibrate() call
};

struct CalibrationResult {
  SystemState state;                         // x^ (and the fixed values)
  std::vector<ParameterEstimate> parameters;  // all, canonical order (FlattenState)
  std::vector<std::string> estimated_names;  // order of covariance/correlation rows
  Eigen::MatrixXd covariance;                // C_xx, eq. 27, SI
  Eigen::MatrixXd correlation;
  // "gauss_markov" (camera: pixels) or "gauss_helmert" (3D scans: points).
  std::string functional_model = "gauss_markov";
  double sigma0 = 0.0;       // eq. 26, px (for unit weights); scans: eq. 37, m
  int redundancy = 0;        // r = n_l - n_x
  int num_observations = 0;  // n_l = 2 * points; scans: the number of conditions (points)
  int num_unknowns = 0;      // n_x
  double F_threshold_alpha_01 = 0.0;   // F(0.99; 1, r)
  double F_threshold_alpha_001 = 0.0;  // F(0.999; 1, r)
  int iterations = 0;
  bool converged = false;
  // max_k |dx_k| / sigma_k of the last checked update (the stopping rule of
  // AdjustmentOptions::sigma_step_tolerance); -1 when not checked.
  double last_step_in_sigma = -1.0;
  std::string solver_message;
  std::string linear_solver;   // e.g. "DENSE_NORMAL_CHOLESKY"
  double rms_px = 0.0;         // sqrt(sum(dx^2 + dy^2) / points)
  // lambda_min / lambda_max of the column-normalised normal matrix (degeneracy.h).
  double smallest_relative_eigenvalue = 0.0;
  std::vector<ObservationResidual> residuals;
  // Scans (gauss_helmert) only: per point d and v; the RMS of d; how many
  // points changed their face at each re-assignment after an outer
  // iteration (empty with given correspondences).
  std::vector<ScanPointResidual> scan_residuals;
  double rms_distance_m = 0.0;
  std::vector<int> correspondence_changes;
  int outer_iterations = 0;  // scans: Gauss-Helmert outer iterations (B, l^, faces at x^)
  AdjustmentTimings timings;
  std::vector<std::string> notes;  // e.g. points dropped because behind the camera
  // Parameters the data do not determine (adjustment_statistics.h), each
  // also a "warning: ..." note with the advice to fix it.
  std::vector<UndeterminedParameter> undetermined;
  // The fingerprint of the dataset this result belongs to (set by the
  // front end, robocal/fingerprint.h); empty: not recorded.
  std::string dataset_fingerprint;
  // Gross errors found by CalibrateWithOutlierRejection (empty from Calibrate()).
  std::vector<RejectedPoint> rejected_points;
  std::vector<RejectedCapture> rejected_captures;
};

// Checks sizes and consistency of the input (sensor set, joints per capture,
// stations, weights); the message names the capture.
Status ValidateCalibrationInput(const CalibrationProblemInput& input);

// The functional model of eq. (19) for `input`: one reprojection term per
// capture in `problem`, whose state must have input.start's layout (e.g. a
// copy of it), with every model extension enabled there at its hook. Points
// that do not project at the current values are left out with a note.
// Calibrate() uses it; so can tools that linearise the camera model
// elsewhere (score tests, residual diagnostics). Input as validated by
// ValidateCalibrationInput().
// With robust_scale > 0 every point gets a ceres::CauchyLoss(robust_scale)
// (in whitened units) over its two rows (AdjustmentProblem::LossScope::
// kObservation): Solve() minimises sum_i rho(|r_i|^2).
Status AddReprojectionTerms(const CalibrationProblemInput& input, AdjustmentProblem* problem,
                            std::vector<std::string>* notes, double robust_scale = 0.0);

// Runs the adjustment from input.start. Errors: inconsistent input (names the
// capture / parameter), too few observations (r <= 0), a degenerate pose set
// ("degenerate pose set: undetermined parameter combinations: ..."), or a
// failed solve.
StatusOr<CalibrationResult> Calibrate(const CalibrationProblemInput& input,
                                      const CalibrationOptions& options);

}  // namespace robocal
