// Calibrate(): the Gauss-Markov adjustment of paper Section 5.3 with Ceres.
//
// Ceres' Levenberg-Marquardt iterates eqs. (22)-(24) (with damping); the
// unknowns live directly in a copy of the start SystemState (hand_eye,
// world_base[l], offsets, intrinsics are the parameter blocks). Parameters
// that are not estimated are held by ceres::SubsetManifold (or the whole
// block constant). After convergence the statistics of eqs. (26)-(27) are
// computed from our own evaluation of A at x^ (see ComputeNormalMatrix).
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <memory>
#include <set>
#include <thread>

#include "robocal/adjustment_statistics.h"
#include "robocal/calibration.h"
#include "robocal/degeneracy.h"
#include "robocal/f_distribution.h"
#include "robocal/kinematics.h"
#include "robocal/reprojection_cost.h"

namespace robocal {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Where parameter k of FlattenState(state) lives: its block and index.
struct ParameterSlot {
  double* block = nullptr;
  int index = 0;
};

// Same order as FlattenState: joints, hand_eye, world_base[0..], camera.
std::vector<ParameterSlot> SlotsOf(SystemState* state) {
  std::vector<ParameterSlot> slots;
  for (size_t k = 0; k < state->offsets.size(); ++k) {
    slots.push_back({state->offsets.data(), static_cast<int>(k)});
  }
  for (int k = 0; k < kPoseSize; ++k) slots.push_back({state->hand_eye.data(), k});
  for (Pose6d& pose : state->world_base) {
    for (int k = 0; k < kPoseSize; ++k) slots.push_back({pose.data(), k});
  }
  for (size_t k = 0; k < state->intrinsics.size(); ++k) {
    slots.push_back({state->intrinsics.data(), static_cast<int>(k)});
  }
  return slots;
}

// One residual block and what it was built from.
struct CaptureTerm {
  int capture = 0;
  CaptureReprojectionCost* cost = nullptr;  // owned by the ceres::Problem
  std::vector<double*> blocks;
  std::vector<int> point_ids;
  std::vector<double> sqrt_weights;
};

}  // namespace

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

namespace {

ceres::LinearSolverType ChooseLinearSolver(LinearSolverChoice choice, int num_unknowns) {
  switch (choice) {
    case LinearSolverChoice::kDenseNormalCholesky: return ceres::DENSE_NORMAL_CHOLESKY;
    case LinearSolverChoice::kDenseQr: return ceres::DENSE_QR;
    case LinearSolverChoice::kSparseNormalCholesky: return ceres::SPARSE_NORMAL_CHOLESKY;
    case LinearSolverChoice::kAutomatic: break;
  }
  return num_unknowns > kSparseFromUnknowns ? ceres::SPARSE_NORMAL_CHOLESKY
                                            : ceres::DENSE_NORMAL_CHOLESKY;
}

// Residuals of all terms at the current state, A (free columns only) folded
// into N = A^T P A (eq. 27; the residuals already carry sqrt(w), so
// A_w^T A_w = A^T P A), the unweighted residuals f(x^) - l, and v^T P v.
struct Linearization {
  Eigen::MatrixXd N;
  double weighted_square_sum = 0.0;
  double square_sum_px = 0.0;
  std::vector<ObservationResidual> residuals;
};

// Terms [begin, end); N only in its lower triangle.
Linearization LinearizeTerms(const std::vector<CaptureTerm>& terms, size_t begin, size_t end,
                             const std::map<const double*, int>& block_start,
                             const std::vector<int>& free_index, int num_unknowns,
                             const std::vector<CaptureObservations>& captures) {
  Linearization result;
  result.N = Eigen::MatrixXd::Zero(num_unknowns, num_unknowns);
  for (size_t t = begin; t < end; ++t) {
    const CaptureTerm& term = terms[t];
    const int rows = term.cost->num_residuals();
    const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
        sizes.size());
    std::vector<double*> jac_pointers(sizes.size());
    for (size_t b = 0; b < sizes.size(); ++b) {
      jac[b].resize(rows, sizes[b]);
      jac_pointers[b] = jac[b].data();
    }
    Eigen::VectorXd residual(rows);
    const bool ok = term.cost->Evaluate(term.blocks.data(), residual.data(), jac_pointers.data());
    ROBOCAL_CHECK(ok, "evaluation failed at the solution for capture " << term.capture);

    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, num_unknowns);
    for (size_t b = 0; b < sizes.size(); ++b) {
      const int start = block_start.at(term.blocks[b]);
      for (int c = 0; c < sizes[b]; ++c) {
        const int column = free_index[start + c];
        if (column >= 0) A.col(column) = jac[b].col(c);
      }
    }
    result.N.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
    result.weighted_square_sum += residual.squaredNorm();
    for (size_t k = 0; k < term.point_ids.size(); ++k) {
      ObservationResidual r;
      r.capture = term.capture;
      r.station = captures[term.capture].station;
      r.point_id = term.point_ids[k];
      r.dx_px = residual(2 * k) / term.sqrt_weights[k];
      r.dy_px = residual(2 * k + 1) / term.sqrt_weights[k];
      result.square_sum_px += r.dx_px * r.dx_px + r.dy_px * r.dy_px;
      result.residuals.push_back(r);
    }
  }
  return result;
}

// The captures split into num_threads contiguous chunks, one thread each;
// partial sums added in chunk order, residuals kept in capture order.
Linearization Linearize(const std::vector<CaptureTerm>& terms,
                        const std::map<const double*, int>& block_start,
                        const std::vector<int>& free_index, int num_unknowns,
                        const std::vector<CaptureObservations>& captures, int num_threads) {
  const size_t chunks = std::max<size_t>(1, std::min<size_t>(num_threads, terms.size()));
  std::vector<Linearization> parts(chunks);
  std::vector<std::exception_ptr> errors(chunks);  // a ROBOCAL_CHECK must not escape a thread
  std::vector<std::thread> threads;
  for (size_t c = 0; c < chunks; ++c) {
    const size_t begin = terms.size() * c / chunks, end = terms.size() * (c + 1) / chunks;
    auto work = [&, c, begin, end] {
      try {
        parts[c] =
            LinearizeTerms(terms, begin, end, block_start, free_index, num_unknowns, captures);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    };
    if (c + 1 == chunks) {
      work();  // the last chunk on the calling thread
    } else {
      threads.emplace_back(work);
    }
  }
  for (std::thread& thread : threads) thread.join();
  for (const std::exception_ptr& error : errors) {
    if (error) std::rethrow_exception(error);
  }
  Linearization result = std::move(parts[0]);
  for (size_t c = 1; c < chunks; ++c) {
    result.N += parts[c].N;
    result.weighted_square_sum += parts[c].weighted_square_sum;
    result.square_sum_px += parts[c].square_sum_px;
    result.residuals.insert(result.residuals.end(), parts[c].residuals.begin(),
                            parts[c].residuals.end());
  }
  result.N = result.N.selfadjointView<Eigen::Lower>();
  return result;
}

}  // namespace

bool CalibrationProblemInput::HandEyeOnly() const {
  return !captures.empty() && captures.front().T_b_t.has_value();
}

bool CalibrationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (!(function_tolerance >= 0.0) || !(gradient_tolerance >= 0.0) ||
      !(parameter_tolerance >= 0.0)) {
    return fail("tolerances must be >= 0");
  }
  if (num_threads < 1) return fail("num_threads must be >= 1");
  if (!(initial_trust_region_radius > 0.0) ||
      !(max_trust_region_radius >= initial_trust_region_radius)) {
    return fail("trust region radii must satisfy 0 < initial <= max");
  }
  if (!(degeneracy_threshold > 0.0 && degeneracy_threshold < 1.0)) {
    return fail("degeneracy_threshold must be in (0, 1)");
  }
  if (!(significance_alpha > 0.0 && significance_alpha < 1.0)) {
    return fail("significance_alpha must be in (0, 1)");
  }
  return true;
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
  const int num_joints = state.robot.NumJoints();
  if (state.offsets.empty()) state.offsets.assign(kParametersPerJoint * num_joints, 0.0);
  const bool hand_eye_only = input.HandEyeOnly();

  // Estimated mask over the canonical parameter list.
  const std::vector<NamedValue> flat = FlattenState(state);
  const std::vector<ParameterSlot> slots = SlotsOf(&state);
  ROBOCAL_CHECK(flat.size() == slots.size(), flat.size() << " names, " << slots.size() << " slots");
  std::map<std::string, int> index_of_name;
  for (size_t k = 0; k < flat.size(); ++k) index_of_name[flat[k].name] = static_cast<int>(k);
  std::vector<bool> estimated(flat.size(), false);
  for (const std::string& name : input.estimated) {
    const auto found = index_of_name.find(name);
    if (found == index_of_name.end()) {
      return Status::Error("calibration: unknown parameter \"" + name +
                           "\" in the estimated set (expected joint<i>.theta|d|a|alpha|beta, "
                           "hand_eye.<tx..gamma>, world_base[<l>].<tx..gamma> or camera.<name>)");
    }
    if (hand_eye_only && found->second < kParametersPerJoint * num_joints) {
      return Status::Error("calibration: \"" + name +
                           "\" cannot be estimated in hand-eye-only mode (the captures give "
                           "flange poses, the kinematics stay fixed)");
    }
    estimated[found->second] = true;
  }

  // Start index of each block in the canonical list.
  std::map<const double*, int> block_start;
  for (size_t k = 0; k < slots.size(); ++k) {
    if (slots[k].index == 0) block_start[slots[k].block] = static_cast<int>(k);
  }

  // Control points by id.
  std::map<int, Eigen::Vector3d> p_w_of_id;
  for (const ControlPoint& point : input.control_points) p_w_of_id[point.id] = point.p_w;

  // One cost function per capture; points that do not project at the start
  // values (behind the camera) are dropped with a note.
  ceres::Problem problem;
  std::vector<CaptureTerm> terms;
  std::set<const double*> used_blocks;
  int num_points = 0;
  for (size_t j = 0; j < input.captures.size(); ++j) {
    const CaptureObservations& capture = input.captures[j];
    const std::string where = capture.label.empty() ? "capture " + std::to_string(j) : capture.label;
    CaptureTerm term;
    term.capture = static_cast<int>(j);
    term.blocks = {state.hand_eye.data(), state.world_base[capture.station].data()};
    if (!hand_eye_only) term.blocks.push_back(state.offsets.data());
    term.blocks.push_back(state.intrinsics.data());

    const Rigid3d T_b_t = hand_eye_only
                              ? *capture.T_b_t
                              : ForwardKinematics<double>(state.robot, capture.joints->data(),
                                                          state.offsets.data());
    const Rigid3d T_s_w = state.T_s_t() * T_b_t.Inverse() * state.T_b_w(capture.station);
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
      term.point_ids.push_back(point.id);
      term.sqrt_weights.push_back(capture.weights.empty() ? 1.0 : std::sqrt(capture.weights[k]));
    }
    if (dropped > 0) {
      result.notes.push_back(where + ": " + std::to_string(dropped) +
                             " point(s) do not project at the start values and were left out");
    }
    if (points_w.empty()) {
      if (!capture.points.empty()) result.notes.push_back(where + ": no usable point, skipped");
      continue;
    }
    num_points += static_cast<int>(points_w.size());
    if (hand_eye_only) {
      term.cost = new CaptureReprojectionCost(input.sensor, *capture.T_b_t, std::move(points_w),
                                              std::move(observed), term.sqrt_weights);
    } else {
      term.cost = new CaptureReprojectionCost(input.sensor, &state.robot, *capture.joints,
                                              std::move(points_w), std::move(observed),
                                              term.sqrt_weights);
    }
    problem.AddResidualBlock(term.cost, nullptr, term.blocks);
    used_blocks.insert(term.blocks.begin(), term.blocks.end());
    terms.push_back(std::move(term));
  }
  if (terms.empty()) return Status::Error("calibration: no observed points in any capture");

  // Free columns: estimated parameters of blocks that the observations reach.
  std::vector<int> free_index(flat.size(), -1);
  int num_unknowns = 0;
  for (size_t k = 0; k < flat.size(); ++k) {
    if (!estimated[k]) continue;
    if (used_blocks.count(slots[k].block) == 0) {
      return Status::Error("calibration: " + flat[k].name +
                           " is estimated but no capture observes it (a station without points?)");
    }
    free_index[k] = num_unknowns++;
    result.estimated_names.push_back(flat[k].name);
  }

  // Manifolds: hold the fixed parameters of each block.
  for (const double* block : used_blocks) {
    const int start = block_start.at(block);
    const int size = problem.ParameterBlockSize(block);
    std::vector<int> fixed;
    for (int c = 0; c < size; ++c) {
      if (free_index[start + c] < 0) fixed.push_back(c);
    }
    double* mutable_block = const_cast<double*>(block);
    if (static_cast<int>(fixed.size()) == size) {
      problem.SetParameterBlockConstant(mutable_block);
    } else if (!fixed.empty()) {
      problem.SetManifold(mutable_block, new ceres::SubsetManifold(size, fixed));
    }
  }

  result.num_observations = 2 * num_points;
  result.num_unknowns = num_unknowns;
  result.redundancy = result.num_observations - num_unknowns;
  if (result.redundancy <= 0) {
    return Status::Error("calibration: " + std::to_string(result.num_observations) +
                         " observations for " + std::to_string(num_unknowns) +
                         " unknowns; the redundancy r = n_l - n_x must be positive");
  }

  // Solve.
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ChooseLinearSolver(options.linear_solver, num_unknowns);
  if (solver_options.linear_solver_type == ceres::SPARSE_NORMAL_CHOLESKY) {
    solver_options.sparse_linear_algebra_library_type =
        ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE) ? ceres::SUITE_SPARSE
                                                                             : ceres::EIGEN_SPARSE;
  }
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = options.function_tolerance;
  solver_options.gradient_tolerance = options.gradient_tolerance;
  solver_options.parameter_tolerance = options.parameter_tolerance;
  solver_options.num_threads = options.num_threads;
  solver_options.initial_trust_region_radius = options.initial_trust_region_radius;
  solver_options.max_trust_region_radius = options.max_trust_region_radius;
  solver_options.minimizer_progress_to_stdout = options.verbose;
  solver_options.logging_type = options.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  std::string ceres_error;
  if (!solver_options.IsValid(&ceres_error)) {
    return Status::Error("calibration: solver options: " + ceres_error);
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  if (options.verbose) std::printf("%s\n", summary.FullReport().c_str());
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.solver_message = summary.message;
  result.linear_solver = ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
  result.timings.jacobian_s = summary.jacobian_evaluation_time_in_seconds;
  result.timings.solve_s =
      std::max(0.0, summary.minimizer_time_in_seconds - summary.jacobian_evaluation_time_in_seconds);
  if (summary.termination_type == ceres::FAILURE || !summary.IsSolutionUsable()) {
    return Status::Error("calibration: the adjustment failed: " + summary.message);
  }

  // Statistics at x^: N = A^T P A, sigma0 (eq. 26), C_xx (eq. 27).
  const Clock::time_point covariance_start = Clock::now();
  Linearization linearization =
      Linearize(terms, block_start, free_index, num_unknowns, input.captures, options.num_threads);
  result.residuals = std::move(linearization.residuals);
  result.rms_px = std::sqrt(linearization.square_sum_px / num_points);
  result.sigma0 = VarianceFactorSigma0(linearization.weighted_square_sum, result.redundancy);
  const NormalMatrixAnalysis analysis =
      AnalyseNormalMatrix(linearization.N, result.estimated_names, options.degeneracy_threshold);
  if (!analysis.undetermined.empty()) {
    return DegeneracyError(analysis, options.degeneracy_threshold);
  }
  result.smallest_relative_eigenvalue = analysis.relative_min_eigenvalue;
  result.covariance = result.sigma0 * result.sigma0 * analysis.inverse;
  result.correlation = CorrelationFromCovariance(result.covariance);
  result.parameters = ParameterStatistics(state, free_index, result.covariance, result.redundancy,
                                          options.significance_alpha);
  const double d2 = static_cast<double>(result.redundancy);
  result.F_threshold_alpha_01 = FDistributionQuantile(0.99, 1.0, d2);
  result.F_threshold_alpha_001 = FDistributionQuantile(0.999, 1.0, d2);
  result.timings.covariance_s = SecondsSince(covariance_start);
  if (!result.converged) {
    result.notes.push_back("the adjustment stopped without converging: " + summary.message);
  }
  result.timings.total_s = SecondsSince(start_time);
  return result;
}

}  // namespace robocal
