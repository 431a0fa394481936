#include "finish_result.h"

#include <algorithm>

#include "robocal/adjustment_statistics.h"

namespace robocal::adjustment_internal {
namespace {

// Notes for estimates outside the physical range of their block kind.
void NoteOutOfRange(const AdjustmentProblem& problem, std::vector<std::string>* notes) {
  for (const ParameterBlock& block : problem.Blocks()) {
    for (int k = 0; k < block.Size(); ++k) {
      const size_t i = static_cast<size_t>(k);
      const double value = block.values[k];
      if (problem.FreeIndex()[static_cast<size_t>(problem.ParameterIndex(block.names[i]))] < 0) {
        continue;
      }
      if (value < block.lower[i] || value > block.upper[i]) {
        notes->push_back("warning: " + block.names[i] + " = " + std::to_string(value) + " " +
                         block.units[i] + " is outside its physical range [" +
                         std::to_string(block.lower[i]) + ", " + std::to_string(block.upper[i]) +
                         "] " + block.units[i]);
      }
    }
  }
}

}  // namespace

void RecordSolve(const AdjustmentSolveSummary& summary, CalibrationResult* result) {
  result->iterations += summary.iterations;
  result->converged = summary.converged;
  result->last_step_in_sigma = summary.last_step_in_sigma;
  result->solver_message = summary.message;
  result->linear_solver = summary.linear_solver;
  result->timings.jacobian_s += summary.jacobian_s;
  result->timings.solve_s += summary.solve_s;
}

Status FinishResult(const AdjustmentProblem& problem, const Linearization& linearization,
                    const AdjustmentOptions& options, CalibrationResult* result) {
  result->estimated_names = problem.EstimatedNames();
  result->num_observations = problem.NumObservationRows();
  result->num_unknowns = problem.NumUnknowns();
  result->redundancy = problem.Redundancy();
  const StatusOr<EstimationStatistics> statistics =
      EstimateStatistics(linearization.N, linearization.weighted_square_sum, result->redundancy,
                         result->estimated_names, options.degeneracy_threshold);
  if (!statistics.ok()) return statistics.status();
  result->sigma0 = statistics->sigma0;
  result->smallest_relative_eigenvalue = statistics->relative_min_eigenvalue;
  result->covariance = statistics->covariance;
  result->correlation = statistics->correlation;
  result->F_threshold_alpha_01 = statistics->F_threshold_alpha_01;
  result->F_threshold_alpha_001 = statistics->F_threshold_alpha_001;
  result->parameters = ParameterStatistics(problem.State(), problem.FreeIndex(), result->covariance,
                                           result->redundancy, options.significance_alpha);
  result->undetermined = UndeterminedParameters(result->parameters, problem.FreeIndex(),
                                                linearization.N, result->covariance, result->sigma0);
  for (const UndeterminedParameter& parameter : result->undetermined) {
    const auto it =
        std::find_if(result->parameters.begin(), result->parameters.end(),
                     [&](const ParameterEstimate& p) { return p.name == parameter.name; });
    result->notes.push_back("warning: " + DescribeUndetermined(parameter, it->unit));
  }
  NoteOutOfRange(problem, &result->notes);
  return Status::Ok();
}

}  // namespace robocal::adjustment_internal
