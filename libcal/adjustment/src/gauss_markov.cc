// Calibrate(): the Gauss-Markov adjustment of paper Section 5.3.
//
// The functional model of eq. (19), one CaptureReprojectionCost per image,
// is put into an AdjustmentProblem over the named parameter blocks of the
// start state (adjustment_problem.h), which Ceres' Levenberg-Marquardt
// solves (eqs. 22-24 with damping). After convergence the statistics of
// eqs. (26)-(27) come from the problem's own linearisation at x^
// (EstimateStatistics, adjustment_statistics.h).
#include <algorithm>
#include <cmath>
#include <map>

#include <ceres/loss_function.h>

#include "adjustment_helpers.h"
#include "finish_result.h"
#include "model_effects.h"
#include "robocal/adjustment_problem.h"
#include "robocal/adjustment_statistics.h"
#include "robocal/calibration.h"
#include "robocal/kinematics.h"
#include "robocal/reprojection_cost.h"

namespace robocal {
namespace {

using adjustment_internal::Clock;
using adjustment_internal::FinishResult;
using adjustment_internal::RecordSolve;
using adjustment_internal::SecondsSince;

std::string CaptureLabel(const CaptureObservations& capture, size_t j) {
  return adjustment_internal::ObservationLabel(capture.label, "capture", j);
}

// Block indices of the problem that the camera terms use.
struct CameraBlocks {
  int hand_eye = -1;
  int offsets = -1;
  int intrinsics = -1;
  std::vector<int> world_base;  // per station
  // Model extensions with a hook, in canonical order.
  std::vector<int> effects;
  std::vector<CaptureReprojectionCost::Effect> effect_hooks;
};

StatusOr<CameraBlocks> FindCameraBlocks(const AdjustmentProblem& problem, int num_stations,
                                        bool hand_eye_only) {
  CameraBlocks blocks;
  blocks.hand_eye = problem.FindBlock("hand_eye");
  blocks.offsets = problem.FindBlock("joint");
  blocks.intrinsics = problem.FindBlock("camera");
  for (int l = 0; l < num_stations; ++l) {
    blocks.world_base.push_back(problem.FindBlock("world_base[" + std::to_string(l) + "]"));
  }
  ROBOCAL_CHECK(blocks.hand_eye >= 0 && blocks.offsets >= 0 && blocks.intrinsics >= 0,
                "the built-in blocks are missing");
  StatusOr<adjustment_internal::ModelEffects> effects = adjustment_internal::FindModelEffects(
      problem.Blocks(), hand_eye_only, /*chain_only=*/false, "calibration", "captures");
  if (!effects.ok()) return effects.status();
  blocks.effects = std::move(effects->blocks);
  blocks.effect_hooks = std::move(effects->hooks);
  return blocks;
}

// One reprojection term per capture (eq. 19); points that do not project at
// the start values (behind the camera) are dropped with a note.
Status AddCaptureTerms(const CalibrationProblemInput& input, const CameraBlocks& blocks,
                       const SystemState& state, double robust_scale,
                       AdjustmentProblem* problem, std::vector<std::string>* notes) {
  const bool hand_eye_only = input.HandEyeOnly();
  std::map<int, Eigen::Vector3d> p_w_of_id;
  for (const ControlPoint& point : input.control_points) p_w_of_id[point.id] = point.p_w;

  for (size_t j = 0; j < input.captures.size(); ++j) {
    const CaptureObservations& capture = input.captures[j];
    const std::string where = CaptureLabel(capture, j);
    const Rigid3d T_b_t = hand_eye_only ? *capture.T_b_t : state.T_b_t(*capture.joints);
    const Rigid3d T_s_w = SensorFromWorld(state.T_s_t(), T_b_t, state.T_b_w(capture.station));
    ResidualTerm term;
    term.capture = static_cast<int>(j);
    term.rows_per_observation = 2;
    std::vector<Eigen::Vector3d> points_w;
    std::vector<Eigen::Vector2d> observed;
    int dropped = 0;
    for (size_t k = 0; k < capture.points.size(); ++k) {
      const ImagePoint& point = capture.points[k];
      const auto found = p_w_of_id.find(point.id);
      if (found == p_w_of_id.end()) {
        return Status::Error("calibration: " + where + ": point id " + std::to_string(point.id) +
                             " is not a control point of the target");
      }
      Eigen::Vector2d pixel;
      if (!input.sensor->Project(state.intrinsics.data(), T_s_w * found->second, &pixel, nullptr,
                                 nullptr)) {
        ++dropped;
        continue;
      }
      points_w.push_back(found->second);
      observed.push_back(point.p_i);
      term.observation_ids.push_back(point.id);
      term.sqrt_weights.push_back(capture.weights.empty() ? 1.0 : std::sqrt(capture.weights[k]));
    }
    if (dropped > 0) {
      notes->push_back(where + ": " + std::to_string(dropped) +
                       " point(s) do not project at the start values and were left out");
    }
    if (points_w.empty()) {
      if (!capture.points.empty()) notes->push_back(where + ": no usable point, skipped");
      continue;
    }
    CaptureReprojectionCost* cost =
        hand_eye_only
            ? new CaptureReprojectionCost(input.sensor, *capture.T_b_t, std::move(points_w),
                                          std::move(observed), term.sqrt_weights)
            : new CaptureReprojectionCost(input.sensor, &state.robot, *capture.joints,
                                          std::move(points_w), std::move(observed),
                                          term.sqrt_weights);
    cost->SetContext(capture.station, static_cast<int>(j),
                     capture.time_s.value_or(static_cast<double>(j)));
    for (const CaptureReprojectionCost::Effect& hook : blocks.effect_hooks) cost->AddEffect(hook);
    term.cost = cost;
    term.blocks = {blocks.hand_eye, blocks.world_base[static_cast<size_t>(capture.station)]};
    if (!hand_eye_only) term.blocks.push_back(blocks.offsets);
    term.blocks.push_back(blocks.intrinsics);
    term.blocks.insert(term.blocks.end(), blocks.effects.begin(), blocks.effects.end());
    problem->AddTerm(std::move(term),
                     robust_scale > 0.0 ? new ceres::CauchyLoss(robust_scale) : nullptr,
                     AdjustmentProblem::LossScope::kObservation);
  }
  return Status::Ok();
}

}  // namespace

Status AddReprojectionTerms(const CalibrationProblemInput& input, AdjustmentProblem* problem,
                            std::vector<std::string>* notes, double robust_scale) {
  ROBOCAL_CHECK(problem != nullptr && notes != nullptr, "null problem or notes");
  const SystemState& state = problem->State();
  const StatusOr<CameraBlocks> blocks =
      FindCameraBlocks(*problem, static_cast<int>(state.world_base.size()), input.HandEyeOnly());
  if (!blocks.ok()) return blocks.status();
  return AddCaptureTerms(input, *blocks, state, robust_scale, problem, notes);
}

Status ValidateCalibrationInput(const CalibrationProblemInput& input) {
  if (input.sensor == nullptr) return Status::Error("calibration: no sensor model");
  if (!input.sensor->IsProjective()) {
    return Status::Error("calibration: sensor \"" + input.sensor->Name() +
                         "\" is not a camera; the Gauss-Markov image adjustment needs pixels");
  }
  const SystemState& state = input.start;
  const int num_joints = state.robot.NumJoints();
  if (num_joints > kMaxJoints) {
    return Status::Error("calibration: robot has " + std::to_string(num_joints) +
                         " joints, at most " + std::to_string(kMaxJoints) + " are supported");
  }
  if (!state.offsets.empty() &&
      static_cast<int>(state.offsets.size()) != kParametersPerJoint * num_joints) {
    return Status::Error("calibration: start state has " + std::to_string(state.offsets.size()) +
                         " offsets, expected " + std::to_string(kParametersPerJoint * num_joints));
  }
  if (static_cast<int>(state.intrinsics.size()) != input.sensor->NumParameters() ||
      state.intrinsic_names.size() != state.intrinsics.size()) {
    return Status::Error("calibration: start state has " +
                         std::to_string(state.intrinsics.size()) + " intrinsics, sensor \"" +
                         input.sensor->Name() + "\" expects " +
                         std::to_string(input.sensor->NumParameters()));
  }
  if (input.captures.empty()) return Status::Error("calibration: no captures");
  const bool hand_eye_only = input.captures.front().T_b_t.has_value();
  for (size_t j = 0; j < input.captures.size(); ++j) {
    const CaptureObservations& capture = input.captures[j];
    const std::string where = "calibration: " + (capture.label.empty()
                                                     ? "capture " + std::to_string(j)
                                                     : capture.label);
    if (capture.joints.has_value() == capture.T_b_t.has_value()) {
      return Status::Error(where + ": expected exactly one of joints or flange pose T_b_t");
    }
    if (capture.T_b_t.has_value() != hand_eye_only) {
      return Status::Error(where + ": all captures must give joints, or all flange poses "
                                   "(hand-eye-only mode); this one differs from capture 0");
    }
    if (capture.joints && static_cast<int>(capture.joints->size()) != num_joints) {
      return Status::Error(where + ": " + std::to_string(capture.joints->size()) +
                           " joint readings, robot " + state.robot.name + " has " +
                           std::to_string(num_joints) + " joints");
    }
    if (capture.station < 0 || capture.station >= static_cast<int>(state.world_base.size())) {
      return Status::Error(where + ": station " + std::to_string(capture.station) +
                           " has no world_base pose (" + std::to_string(state.world_base.size()) +
                           " stations)");
    }
    if (!capture.weights.empty() && capture.weights.size() != capture.points.size()) {
      return Status::Error(where + ": " + std::to_string(capture.weights.size()) + " weights for " +
                           std::to_string(capture.points.size()) + " points");
    }
    for (double w : capture.weights) {
      if (!(w > 0.0) || !std::isfinite(w)) {
        return Status::Error(where + ": weights must be positive and finite");
      }
    }
  }
  return Status::Ok();
}

bool CalibrationProblemInput::HandEyeOnly() const {
  return !captures.empty() && captures.front().T_b_t.has_value();
}

StatusOr<CalibrationResult> Calibrate(const CalibrationProblemInput& input,
                                      const CalibrationOptions& options) {
  const Clock::time_point start_time = Clock::now();
  std::string option_error;
  if (!options.IsValid(&option_error)) return Status::Error("calibration options: " + option_error);
  ROBOCAL_RETURN_IF_ERROR(ValidateCalibrationInput(input));

  CalibrationResult result;
  result.state = input.start;
  SystemState& state = result.state;
  if (state.offsets.empty()) {
    state.offsets.assign(static_cast<size_t>(kParametersPerJoint * state.robot.NumJoints()), 0.0);
  }
  const bool hand_eye_only = input.HandEyeOnly();

  AdjustmentProblem problem(&state);
  ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(input.estimated).WithPrefix("calibration: "));
  if (hand_eye_only) {
    for (const std::string& name : input.estimated) {
      const int k = problem.ParameterIndex(name);
      for (size_t b = 0; b < problem.Blocks().size(); ++b) {
        const int start = problem.BlockStart(static_cast<int>(b));
        if (problem.Blocks()[b].kind == "joint" && k >= start &&
            k < start + problem.Blocks()[b].Size()) {
          return Status::Error("calibration: \"" + name +
                               "\" cannot be estimated in hand-eye-only mode (the captures give "
                               "flange poses, the kinematics stay fixed)");
        }
      }
    }
  }
  ROBOCAL_RETURN_IF_ERROR(AddReprojectionTerms(input, &problem, &result.notes));
  if (problem.Terms().empty()) return Status::Error("calibration: no observed points in any capture");
  ROBOCAL_RETURN_IF_ERROR(problem.Finalize().WithPrefix("calibration: "));

  const StatusOr<AdjustmentSolveSummary> summary = problem.Solve(options);
  if (!summary.ok()) return summary.status().WithPrefix("calibration: ");
  RecordSolve(*summary, &result);
  if (!summary->usable) {
    return Status::Error("calibration: the adjustment failed: " + summary->message);
  }

  // Statistics at x^: N = A^T P A, sigma0 (eq. 26), C_xx (eq. 27).
  const Clock::time_point covariance_start = Clock::now();
  const Linearization linearization = problem.Linearize(options.num_threads, false);
  double square_sum_px = 0.0;
  int num_points = 0;
  for (size_t t = 0; t < problem.Terms().size(); ++t) {
    const ResidualTerm& term = problem.Terms()[t];
    const Eigen::VectorXd& residual = linearization.residuals[t];
    for (int k = 0; k < term.NumObservations(); ++k) {
      ObservationResidual r;
      r.capture = term.capture;
      r.station = input.captures[static_cast<size_t>(term.capture)].station;
      r.point_id = term.observation_ids[static_cast<size_t>(k)];
      const double w = term.sqrt_weights[static_cast<size_t>(k)];
      r.dx_px = residual(2 * k) / w;
      r.dy_px = residual(2 * k + 1) / w;
      square_sum_px += r.dx_px * r.dx_px + r.dy_px * r.dy_px;
      result.residuals.push_back(r);
      ++num_points;
    }
  }
  result.rms_px = std::sqrt(square_sum_px / num_points);
  ROBOCAL_RETURN_IF_ERROR(FinishResult(problem, linearization, options, &result));
  result.timings.covariance_s = SecondsSince(covariance_start);
  if (!result.converged) {
    result.notes.push_back("the adjustment stopped without converging: " + summary->message);
  }
  result.timings.total_s = SecondsSince(start_time);
  return result;
}

}  // namespace robocal
