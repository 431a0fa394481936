#include "metrology_calibration.h"

#include <cmath>
#include <memory>

#include <Eigen/Geometry>
#include <ceres/loss_function.h>

#include "adjustment_helpers.h"
#include "finish_result.h"
#include "metrology_cost.h"
#include "metrology_model.h"
#include "metrology_noise.h"
#include "model_effects.h"
#include "robocal/kinematics.h"
#include "robocal/parameter_blocks.h"

namespace robocal::metrology {
namespace {

using adjustment_internal::Clock;
using adjustment_internal::SecondsSince;

bool IsPoints(const MetrologyConfig& sensor) { return sensor.kind == MetrologyKind::kTrackerPoints; }

// The blocks a capture's cost takes, by index into ParameterBlocksOf /
// AdjustmentProblem::Blocks(): hand_eye, world_base[station], joint,
// camera (tracker_points), then the effects.
struct MetrologyBlocks {
  int hand_eye = -1, offsets = -1, sensor = -1;
  std::vector<int> world_base;
  adjustment_internal::ModelEffects effects;
};

int FindLabel(const std::vector<ParameterBlock>& blocks, const std::string& label) {
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].label == label) return static_cast<int>(b);
  }
  return -1;
}

StatusOr<MetrologyBlocks> FindBlocks(const std::vector<ParameterBlock>& blocks, int num_stations,
                                     const MetrologyConfig& sensor) {
  MetrologyBlocks found;
  found.hand_eye = FindLabel(blocks, "hand_eye");
  found.offsets = FindLabel(blocks, "joint");
  found.sensor = FindLabel(blocks, "camera");
  for (int l = 0; l < num_stations; ++l) {
    found.world_base.push_back(FindLabel(blocks, "world_base[" + std::to_string(l) + "]"));
    ROBOCAL_CHECK(found.world_base.back() >= 0, "no world_base block for station " << l);
  }
  ROBOCAL_CHECK(found.hand_eye >= 0 && found.offsets >= 0, "the built-in blocks are missing");
  ROBOCAL_CHECK(IsPoints(sensor) == (found.sensor >= 0), "sensor block and kind disagree");
  StatusOr<adjustment_internal::ModelEffects> effects = adjustment_internal::FindModelEffects(
      blocks, /*hand_eye_only=*/false, /*chain_only=*/true, "metrology calibration", "captures");
  if (!effects.ok()) return effects.status();
  found.effects = std::move(effects).value();
  return found;
}

// The cost of capture j (whitened with the sensor's stochastic model, or
// with W = I for the plain errors) and the block indices it takes.
std::unique_ptr<MetrologyCaptureCost> MakeCost(const SystemState& state, const MetrologyConfig& sensor,
                                               const MetrologyCapture& capture, size_t j,
                                               const MetrologyBlocks& blocks, bool whiten,
                                               std::vector<int>* block_indices) {
  std::unique_ptr<MetrologyCaptureCost> cost;
  if (IsPoints(sensor)) {
    std::vector<Eigen::Matrix3d> whitening;
    for (const Eigen::Vector3d& p_w : capture.p_w) {
      whitening.push_back(whiten ? WhiteningOf<3>(PointCovariance(sensor, p_w))
                                 : Eigen::Matrix3d::Identity());
    }
    cost = std::make_unique<MetrologyCaptureCost>(
        &state.robot, capture.joints, static_cast<int>(sensor.reflectors.size()), capture.reflectors,
        capture.p_w, std::move(whitening));
  } else {
    cost = std::make_unique<MetrologyCaptureCost>(
        &state.robot, capture.joints, *capture.T_w_s,
        whiten ? WhiteningOf<6>(PoseCovariance(sensor)) : Matrix6d::Identity());
  }
  cost->SetContext(capture.station, static_cast<int>(j),
                   capture.time_s.value_or(static_cast<double>(j)));
  for (const EffectHooks& hook : blocks.effects.hooks) cost->AddEffect(hook);
  *block_indices = {blocks.hand_eye, blocks.world_base[static_cast<size_t>(capture.station)],
                    blocks.offsets};
  if (IsPoints(sensor)) block_indices->push_back(blocks.sensor);
  block_indices->insert(block_indices->end(), blocks.effects.blocks.begin(),
                        blocks.effects.blocks.end());
  return cost;
}

// The residuals of every capture at `state` (a copy: the blocks point into it).
StatusOr<std::vector<Eigen::VectorXd>> EvaluateCaptures(SystemState state, const MetrologyConfig& sensor,
                                                        const std::vector<MetrologyCapture>& captures,
                                                        bool whiten) {
  if (state.offsets.empty()) {
    state.offsets.assign(static_cast<size_t>(kParametersPerJoint * state.robot.NumJoints()), 0.0);
  }
  const std::vector<ParameterBlock> blocks = ParameterBlocksOf(&state);
  StatusOr<MetrologyBlocks> found =
      FindBlocks(blocks, static_cast<int>(state.world_base.size()), sensor);
  if (!found.ok()) return found.status();
  std::vector<Eigen::VectorXd> out;
  for (size_t j = 0; j < captures.size(); ++j) {
    if (captures[j].station >= static_cast<int>(state.world_base.size())) {
      return Status::Error(captures[j].label + ": station " + std::to_string(captures[j].station) +
                           " has no world_base pose in the model");
    }
    std::vector<int> indices;
    const std::unique_ptr<MetrologyCaptureCost> cost =
        MakeCost(state, sensor, captures[j], j, *found, whiten, &indices);
    std::vector<const double*> parameters;
    for (int b : indices) parameters.push_back(blocks[static_cast<size_t>(b)].values);
    Eigen::VectorXd residual(cost->num_residuals());
    if (!cost->Evaluate(parameters.data(), residual.data(), nullptr)) {
      return Status::Error(captures[j].label + ": the model cannot be evaluated");
    }
    out.push_back(residual);
  }
  return out;
}

// T_w_b from tool points in b and their measurements in w (Umeyama, no scale).
Rigid3d FitTrackerFromBase(const std::vector<Eigen::Vector3d>& p_b,
                           const std::vector<Eigen::Vector3d>& p_w) {
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(p_b.size())), to(3, from.cols());
  for (size_t k = 0; k < p_b.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = p_b[k];
    to.col(static_cast<Eigen::Index>(k)) = p_w[k];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(from, to, /*with_scaling=*/false);
  return Rigid3d(T.topLeftCorner<3, 3>(), T.topRightCorner<3, 1>());
}

bool GivesBlock(const std::map<std::string, double>& start, const std::string& label) {
  for (const auto& [name, value] : start) {
    if (name.rfind(label + ".", 0) == 0) return true;
  }
  return false;
}

// world_base[l] (and, tracker_6dof, hand_eye) where the dataset gives none:
// p_b = T_b_t(q) T_t_s r with the start values, fitted to the measured p_w.
Status InitializePoses(const MetrologyDataset& dataset, SystemState* state) {
  const bool points = IsPoints(dataset.sensor);
  const bool fit_hand_eye = !points && !GivesBlock(dataset.start, "hand_eye");
  for (int round = 0; round < (fit_hand_eye ? 2 : 1); ++round) {
    for (int l = 0; l < dataset.NumStations(); ++l) {
      if (GivesBlock(dataset.start, "world_base[" + std::to_string(l) + "]")) continue;
      std::vector<Eigen::Vector3d> p_b, p_w;
      const Rigid3d T_t_s = state->T_s_t().Inverse();
      for (const MetrologyCapture& capture : dataset.captures) {
        if (capture.station != l) continue;
        const Rigid3d T_b_s = state->T_b_t(capture.joints) * T_t_s;
        if (points) {
          for (size_t i = 0; i < capture.p_w.size(); ++i) {
            const double* r = state->intrinsics.data() + 3 * capture.reflectors[i];
            p_b.push_back(T_b_s * Eigen::Vector3d(r[0], r[1], r[2]));
            p_w.push_back(capture.p_w[i]);
          }
        } else {
          p_b.push_back(T_b_s.translation);
          p_w.push_back(capture.T_w_s->translation);
        }
      }
      if (p_b.size() < 3) {
        return Status::Error(dataset.path + ": " + dataset.station_names[static_cast<size_t>(l)] +
                             ": at least 3 measured positions are needed for start values of "
                             "world_base[" + std::to_string(l) + "] (or give them in \"start\")");
      }
      state->world_base[static_cast<size_t>(l)] = PoseFromRigid(FitTrackerFromBase(p_b, p_w).Inverse());
    }
    if (fit_hand_eye) {
      // T_s_t = T_s_w T_w_b T_b_t of the first capture.
      const MetrologyCapture& first = dataset.captures.front();
      const Rigid3d T_s_t = first.T_w_s->Inverse() * state->T_b_w(first.station).Inverse() *
                            state->T_b_t(first.joints);
      state->hand_eye = PoseFromRigid(T_s_t);
    }
  }
  return Status::Ok();
}

}  // namespace

StatusOr<SystemState> MetrologyStartState(const MetrologyDataset& dataset) {
  const MetrologySensor sensor(dataset.sensor);
  SystemState state;
  state.robot = dataset.robot;
  state.offsets.assign(static_cast<size_t>(kParametersPerJoint * dataset.robot.NumJoints()), 0.0);
  state.world_base.assign(static_cast<size_t>(dataset.NumStations()), Pose6d::Zero());
  state.sensor_plugin = sensor.Name();
  SetIntrinsicLayout(sensor, &state);
  std::string error;
  sensor.StartValues({}, &state.intrinsics, &error);
  for (const auto& [name, value] : dataset.start) {
    const Status set = SetNamedValue(name, value, &state);
    if (!set.ok()) return set.WithPrefix(dataset.path + ": start: ");
  }
  ROBOCAL_RETURN_IF_ERROR(InitializePoses(dataset, &state));
  return state;
}

StatusOr<std::vector<std::string>> MetrologyEstimatedNames(const MetrologyDataset& dataset,
                                                           const SystemState& start,
                                                           const std::vector<std::string>& fix,
                                                           const std::vector<std::string>& free) {
  std::vector<std::string> names;
  for (const std::string& name : DefaultFreeParameterNames(start, /*with_offsets=*/true)) {
    if (IsPoints(dataset.sensor) && name.rfind("hand_eye.", 0) == 0) continue;
    names.push_back(name);
  }
  StatusOr<std::vector<std::string>> from_dataset =
      ApplyFixFree(start, names, dataset.fix, dataset.free, dataset.path + ": calibration.fix/free");
  if (!from_dataset.ok()) return from_dataset.status();
  return ApplyFixFree(start, *from_dataset, fix, free, "--fix/--free");
}

Status AddMetrologyTerms(const MetrologyProblemInput& input, AdjustmentProblem* problem) {
  const SystemState& state = problem->State();
  StatusOr<MetrologyBlocks> blocks =
      FindBlocks(problem->Blocks(), static_cast<int>(state.world_base.size()), input.sensor);
  if (!blocks.ok()) return blocks.status();
  for (size_t j = 0; j < input.captures.size(); ++j) {
    const MetrologyCapture& capture = input.captures[j];
    ResidualTerm term;
    std::unique_ptr<MetrologyCaptureCost> cost =
        MakeCost(state, input.sensor, capture, j, *blocks, /*whiten=*/true, &term.blocks);
    term.capture = static_cast<int>(j);
    term.rows_per_observation = cost->RowsPerObservation();
    term.sqrt_weights.assign(static_cast<size_t>(cost->NumObservations()), 1.0);
    term.observation_ids = capture.T_w_s ? std::vector<int>{0} : capture.reflectors;
    term.cost = cost.release();
    problem->AddTerm(std::move(term), input.robust_scale > 0.0 ? new ceres::CauchyLoss(input.robust_scale)
                                                                : nullptr);
  }
  return Status::Ok();
}

StatusOr<std::vector<Eigen::VectorXd>> WhitenedResiduals(const SystemState& state,
                                                         const MetrologyConfig& sensor,
                                                         const std::vector<MetrologyCapture>& captures) {
  return EvaluateCaptures(state, sensor, captures, /*whiten=*/true);
}

StatusOr<std::vector<MetrologyResidual>> PredictResiduals(const SystemState& state,
                                                          const MetrologyConfig& sensor,
                                                          const std::vector<MetrologyCapture>& captures) {
  StatusOr<std::vector<Eigen::VectorXd>> plain = EvaluateCaptures(state, sensor, captures, false);
  if (!plain.ok()) return plain.status();
  std::vector<MetrologyResidual> residuals;
  for (size_t j = 0; j < captures.size(); ++j) {
    const Eigen::VectorXd& rows = (*plain)[j];
    if (captures[j].T_w_s) {
      residuals.push_back({static_cast<int>(j), -1, rows});
      continue;
    }
    for (size_t i = 0; i < captures[j].reflectors.size(); ++i) {
      residuals.push_back({static_cast<int>(j), captures[j].reflectors[i],
                           rows.segment<3>(3 * static_cast<Eigen::Index>(i))});
    }
  }
  return residuals;
}

void RmsOf(const std::vector<MetrologyResidual>& residuals, double* position_m, double* rotation_rad) {
  double position = 0.0, rotation = 0.0;
  int count = 0;
  for (const MetrologyResidual& r : residuals) {
    if (r.rejected) continue;
    ++count;
    position += r.error.head<3>().squaredNorm();
    if (r.error.size() == 6) rotation += r.error.tail<3>().squaredNorm();
  }
  const double n = count == 0 ? 1.0 : static_cast<double>(count);
  *position_m = std::sqrt(position / n);
  *rotation_rad = std::sqrt(rotation / n);
}

StatusOr<MetrologyCalibration> CalibrateMetrology(const MetrologyProblemInput& input,
                                                  const AdjustmentOptions& options) {
  const Clock::time_point start_time = Clock::now();
  std::string option_error;
  if (!options.IsValid(&option_error)) return Status::Error("calibration options: " + option_error);
  if (input.captures.empty()) return Status::Error("metrology calibration: no captures");
  MetrologyCalibration calibration;
  CalibrationResult& result = calibration.result;
  result.state = input.start;
  if (result.state.offsets.empty()) {
    result.state.offsets.assign(
        static_cast<size_t>(kParametersPerJoint * result.state.robot.NumJoints()), 0.0);
  }
  AdjustmentProblem problem(&result.state);
  ROBOCAL_RETURN_IF_ERROR(problem.SetEstimated(input.estimated).WithPrefix("metrology calibration: "));
  ROBOCAL_RETURN_IF_ERROR(AddMetrologyTerms(input, &problem));
  ROBOCAL_RETURN_IF_ERROR(problem.Finalize().WithPrefix("metrology calibration: "));
  const StatusOr<AdjustmentSolveSummary> summary = problem.Solve(options);
  if (!summary.ok()) return summary.status().WithPrefix("metrology calibration: ");
  adjustment_internal::RecordSolve(*summary, &result);
  if (!summary->usable) {
    return Status::Error("metrology calibration: the adjustment failed: " + summary->message);
  }
  const Clock::time_point covariance_start = Clock::now();
  const Linearization linearization = problem.Linearize(options.num_threads, false);
  ROBOCAL_RETURN_IF_ERROR(adjustment_internal::FinishResult(problem, linearization, options, &result));
  result.timings.covariance_s = SecondsSince(covariance_start);
  if (!result.converged) {
    result.notes.push_back("the adjustment stopped without converging: " + summary->message);
  }
  StatusOr<std::vector<MetrologyResidual>> residuals =
      PredictResiduals(result.state, input.sensor, input.captures);
  if (!residuals.ok()) return residuals.status();
  calibration.residuals = std::move(residuals).value();
  RmsOf(calibration.residuals, &calibration.rms_position_m, &calibration.rms_rotation_rad);
  result.rms_distance_m = calibration.rms_position_m;
  result.timings.total_s = SecondsSince(start_time);
  return calibration;
}

StatusOr<MetrologyProblemInput> MetrologyProblemOf(const MetrologyDataset& dataset,
                                                   const std::vector<std::string>& fix,
                                                   const std::vector<std::string>& free) {
  MetrologyProblemInput input;
  StatusOr<SystemState> start = MetrologyStartState(dataset);
  if (!start.ok()) return start.status();
  input.start = std::move(start).value();
  StatusOr<std::vector<std::string>> estimated = MetrologyEstimatedNames(dataset, input.start, fix, free);
  if (!estimated.ok()) return estimated.status();
  input.estimated = std::move(estimated).value();
  input.captures = dataset.captures;
  input.sensor = dataset.sensor;
  return input;
}

}  // namespace robocal::metrology
