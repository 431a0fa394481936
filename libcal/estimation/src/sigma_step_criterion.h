// The photogrammetric stopping rule of the adjustment (docs/adjustment.md
// "Convergence"), as a Ceres IterationCallback: after each successful step
// x^(i) -> x^(i+1), at x^(i+1),
//   N        = A^T P A                        (eq. 27, estimated columns)
//   sigma0^2 = v^T P v / r                    (eq. 26)
//   sigma_k  = sigma0 sqrt((N^-1)_kk)
//   s        = max_k |x_k^(i+1) - x_k^(i)| / sigma_k
// and the minimiser stops (USER_SUCCESS) when s < tolerance: the last update
// moved no parameter by more than a small fraction of its own uncertainty,
// so further iterations cannot change the result in any way the statistics
// could see. Directions the data hardly determine (K3 of a low-distortion
// lens) have a huge sigma and stop creeping at once.
//
// N is only formed when the step changed the cost by less than
// kCheckBelowRelativeDecrease (far from the minimum the rule cannot hold: a
// step of a fraction eps of every sigma changes v^T P v by about
// eps^2 n_x sigma0^2, relative eps^2 n_x / r).
//
// After a check whose step was below kReuseNBelow sigma, the next check
// keeps that N and forms only sigma0 (residuals without Jacobians): x moved
// by less than one sigma since, which changes N by a part of sigma_k over
// the scale on which A varies, far below what the rule's 1e-3 can tell.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <ceres/iteration_callback.h>

#include "robocal/adjustment_problem.h"

namespace robocal::internal {

class SigmaStepCriterion : public ceres::IterationCallback {
 public:
  static constexpr double kCheckBelowRelativeDecrease = 1e-2;
  static constexpr double kReuseNBelow = 1.0;

  // The problem must be finalised and its blocks' values updated every
  // iteration (Solver::Options::update_state_every_iteration).
  SigmaStepCriterion(const AdjustmentProblem& problem, double tolerance, int num_threads);

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override;

  bool Met() const { return met_; }
  // s of the last checked step, -1 before the first check.
  double LastStepInSigma() const { return last_step_in_sigma_; }

 private:
  std::vector<double> EstimatedValues() const;

  const AdjustmentProblem& problem_;
  double tolerance_;
  int num_threads_;
  std::vector<double> previous_;
  Eigen::MatrixXd N_;  // of the last linearisation
  bool met_ = false;
  double last_step_in_sigma_ = -1.0;
};

// max_k |step_k| / sigma_k with sigma_k = sigma0 sqrt((N^-1)_kk), N inverted
// after Jacobi scaling; +inf when N is not positive definite or a sigma_k is
// 0 with a non-zero step.
double StepInSigma(const Eigen::MatrixXd& N, double sigma0, const Eigen::VectorXd& step);

}  // namespace robocal::internal
