// One least-squares adjustment over named parameter blocks, shared by every
// functional model (docs/adjustment.md "Adjustment core"): the Gauss-Markov
// model of the camera path (eq. 19), and models whose condition equations are
// whitened into the same form (Gauss-Helmert, Section 6).
//
// The problem holds
//   - the parameter blocks of a SystemState (parameter_blocks.h), in
//     canonical order: parameter k of the flat list has a name, a unit, a
//     range and is estimated or not;
//   - residual terms: a ceres::CostFunction over some of the blocks, whose
//     rows are already whitened, r = sqrt(P) (f(x) - l), with a fixed number
//     of rows per observation (2 for a pixel, 1 for a point-to-plane
//     condition) and one weight per observation.
// Solve() minimises v^T P v over the estimated parameters (Levenberg-
// Marquardt, eqs. 22-24 with damping); the others stay at their values
// (ceres::SubsetManifold or constant blocks). Linearize() evaluates A at the
// current values: N = A_x^T P A_x over the estimated columns (eq. 27), and on
// request the columns A_o of every other parameter (fixed ones, and blocks
// held at their null value that are not part of the model), as
// N_xo = A_x^T P A_o, N_oo = A_o^T P A_o and g_o = A_o^T P v — what a score
// test for a candidate parameter needs.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robocal/parameter_blocks.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace ceres {
class CostFunction;
class LossFunction;
class Problem;
}  // namespace ceres

namespace robocal {

enum class LinearSolverChoice {
  kAutomatic,             // dense normal Cholesky up to kSparseFromUnknowns unknowns, else sparse
  kDenseNormalCholesky,
  kDenseQr,
  kSparseNormalCholesky,
};

// Above this many unknowns kAutomatic switches to SPARSE_NORMAL_CHOLESKY.
constexpr int kSparseFromUnknowns = 200;

struct AdjustmentOptions {
  int max_iterations = 100;
  // Tight so that noise-free data converges to ~1e-12 relative.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-16;
  double parameter_tolerance = 1e-14;
  // The photogrammetric stopping rule (docs/adjustment.md "Convergence"):
  // converged when every estimated parameter's last update is below this
  // fraction of its standard deviation, |dx_k| < sigma_step_tolerance *
  // sigma_k with sigma_k = sigma0 sqrt((N^-1)_kk) at the new values (eqs.
  // 26-27). 0 switches the rule off (then only Ceres' tolerances above stop).
  // Ceres' tolerances still apply: noise-free data (sigma0 -> 0) converges
  // by them.
  double sigma_step_tolerance = 1e-3;
  // Levenberg-Marquardt damping: Ceres' trust region radius mu, damping
  // D^T D / mu on the Jacobi-scaled normal matrix. Starting at 1e7 makes the
  // first steps nearly Gauss-Newton (3-4 iterations instead of 9 on the
  // real-size case); capping at 1e8 keeps a 1e-8 damping on directions the
  // data hardly determine (e.g. K3 of the polynomial model), which otherwise
  // creep for tens of iterations. Damping does not move the solution
  // (J^T P v = 0 at convergence). docs/adjustment.md "Performance".
  double initial_trust_region_radius = 1e7;
  double max_trust_region_radius = 1e8;
  LinearSolverChoice linear_solver = LinearSolverChoice::kAutomatic;
  int num_threads = 2;
  // Degeneracy: smallest / largest eigenvalue of the column-normalised normal
  // matrix below this -> error naming the undetermined combinations
  // (docs/adjustment.md "Degeneracy").
  double degeneracy_threshold = 1e-12;
  // Gruen's test level for ParameterEstimate::significant.
  double significance_alpha = 0.01;
  bool verbose = false;  // Ceres progress to stdout

  bool IsValid(std::string* error) const;
};

// One residual term: a cost function over blocks of the problem.
struct ResidualTerm {
  ceres::CostFunction* cost = nullptr;  // owned by the problem once added
  std::vector<int> blocks;              // indices into AdjustmentProblem::Blocks(), cost's order
  int rows_per_observation = 0;         // 2 for a pixel, 1 for a point-to-plane condition
  std::vector<double> sqrt_weights;     // sqrt(P) per observation (rows of one share it)
  std::vector<int> observation_ids;     // e.g. control point ids, one per observation
  int capture = -1;                     // for messages and residual tables

  int NumObservations() const { return static_cast<int>(sqrt_weights.size()); }
  int NumRows() const { return rows_per_observation * NumObservations(); }
};

struct AdjustmentSolveSummary {
  int iterations = 0;
  bool converged = false;
  // max_k |dx_k| / sigma_k of the last checked step (the rule of
  // AdjustmentOptions::sigma_step_tolerance); -1 when no step was checked.
  double last_step_in_sigma = -1.0;
  bool usable = false;          // false: the solve failed, the values are not a solution
  std::string message;
  std::string linear_solver;    // e.g. "DENSE_NORMAL_CHOLESKY"
  double jacobian_s = 0.0;      // Ceres Jacobian evaluations
  double solve_s = 0.0;         // rest of the minimiser
};

struct Linearization {
  Eigen::MatrixXd N;                       // A_x^T P A_x, estimated columns (eq. 27)
  Eigen::VectorXd g;                       // A_x^T P v (0 at the minimum)
  double weighted_square_sum = 0.0;        // v^T P v
  std::vector<Eigen::VectorXd> residuals;  // whitened residuals, one vector per term
  // With `other_columns`: every parameter that is not estimated, canonical order.
  std::vector<int> other;                  // canonical indices of the columns of A_o
  Eigen::MatrixXd N_xo, N_oo;
  Eigen::VectorXd g_o;                     // A_o^T P v
};

// Data snooping of one observation i (m = rows_per_observation rows) at the
// current solution, all in whitened quantities (v = sqrt(P)(f(x^) - l)):
//   Q_vv,i = I_m - A_i N^-1 A_i^T            (cofactor of v_i; N = A^T P A, eq. 27)
//   r_i    = trace(Q_vv,i)                    (redundancy number; sum_i r_i = r)
//   q_i    = v_i^T Q_vv,i^-1 v_i              (normalised square of v_i)
// and the test value T_i of H0 "observation i has no gross error":
//   Baarda (a-priori sigma_0 given):  T_i = q_i / sigma_0^2     ~ chi^2(m)
//   Pope / externally studentised (sigma_0 from the data): with the square
//   sum without observation i, Omega_(i) = v^T P v - q_i (the exact
//   leave-one-out value of a linear model) and sigma_(i)^2 = Omega_(i) / (r - m),
//                                     T_i = q_i / sigma_(i)^2   ~ m F(m, r - m)
// (Baarda 1968; Pope 1976; Foerstner & Wrobel 2016, Sections 4.6.4-4.6.5).
// For m = 1, sqrt(T_i) is Baarda's w_i = |v_i| / (sigma_0 sqrt(r_i)). An
// observation the others do not control (r_i < kMinRedundancyNumber) cannot
// be tested: T_i = 0.
struct ObservationTest {
  double redundancy = 0.0;  // r_i
  double q = 0.0;           // v_i^T Q_vv,i^-1 v_i
  double T = 0.0;           // test value, see above
};
constexpr double kMinRedundancyNumber = 1e-6;

// The critical value of T_i at level alpha: the chi^2(m) quantile (Baarda,
// a_priori = true) or m F(1 - alpha; m, r - m) (Pope).
double SnoopingCriticalValue(double alpha, int rows_per_observation, int redundancy,
                             bool a_priori);

// The test of a group of q extra parameters p that act on the rows of one
// term t alone (e.g. a capture's own image shift, rotation and scale, or a
// scan's own shift), H0 "p = 0", at the current solution, without refitting:
// Baarda's test at the level of the group (Foerstner & Wrobel 2016, Section
// 4.6.4.3; the score test of score_test.h for columns that touch one term).
// With C the term's whitened columns of p (rows x q), A_t its rows of A,
// v_t its whitened residuals and N = A^T P A:
//   B     = A_t^T C                              (n_x x q)
//   S     = C^T C - B^T N^-1 B  = C^T Q_vv,t C    (Q_vv = I - A N^-1 A^T)
//   g     = C^T v_t - B^T N^-1 A^T v             (A^T v = 0 at the minimum; the
//                                                 term removes a remainder of the solve)
//   Omega = g^T S^+ g        the drop of v^T P v if p were estimated
//   p^    = -S^+ g           its estimate (one Gauss-Newton step)
//   shares lambda_k: the generalised eigenvalues of S against C^T C (0..1,
//     the part of each direction of C p that the model cannot absorb); S^+
//     is the inverse over the directions with lambda_k >= kMinRedundancyNumber,
//     q their number, redundancy = sum of those lambda_k (the group's
//     redundancy number, as r_i = trace(Q_vv,i) of one observation)
//   Baarda (a-priori sigma_0):  T = Omega / sigma_0^2                ~ chi^2(q)
//   Pope (sigma_0 from the data, the square sum without the group):
//     sigma_(t)^2 = (v^T P v - Omega) / (r - q),  T = Omega / sigma_(t)^2  ~ q F(q, r - q)
//   p_value = P(F(q, inf or r - q) > T / q).
// q = 0 (no columns, or the model absorbs all of them): T = 0, p = 1.
struct GroupTest {
  int q = 0;
  double redundancy = 0.0;
  double omega = 0.0;
  double T = 0.0;
  double p_value = 1.0;
  Eigen::VectorXd estimate;  // p^, in the units of the columns (size = columns of C)
};

// The whitened columns C (term.NumRows() x q) of the group of term t, from
// the term's whitened residuals v_t at the current values; an empty matrix
// (0 columns): the term is not tested. Called from several threads at once.
using TermGroupColumns = std::function<Eigen::MatrixXd(size_t t, const Eigen::VectorXd& v_t)>;

class AdjustmentProblem {
 public:
  // The blocks of `state` (not owned; must outlive the problem), none estimated.
  explicit AdjustmentProblem(SystemState* state);
  ~AdjustmentProblem();
  AdjustmentProblem(const AdjustmentProblem&) = delete;
  AdjustmentProblem& operator=(const AdjustmentProblem&) = delete;

  const SystemState& State() const { return *state_; }
  const std::vector<ParameterBlock>& Blocks() const { return blocks_; }
  // Index of the block labelled `label` ("hand_eye", "world_base[2]"), or -1.
  int FindBlock(const std::string& label) const;
  int NumParameters() const { return static_cast<int>(names_.size()); }
  const std::vector<std::string>& ParameterNames() const { return names_; }
  // Canonical index of a parameter name, or -1.
  int ParameterIndex(const std::string& name) const;
  // Canonical index of the first parameter of block b.
  int BlockStart(int b) const { return block_start_[static_cast<size_t>(b)]; }

  // Estimated parameters by name; errors name an unknown parameter and say
  // what names this system has.
  Status SetEstimated(const std::vector<std::string>& names);

  // Adds a term (the problem takes the cost function). Checks that the cost's
  // block sizes match the blocks and its rows the observations. An optional
  // robust loss (Ceres' LossFunction, e.g. CauchyLoss; the problem takes it,
  // one object per term) changes what Solve() minimises: rho(|r|^2) over the
  // term's rows (LossScope::kTerm), or sum_i rho(|r_i|^2) over its
  // observations (kObservation, pointwise_robust_cost.h). Linearize() and the
  // tests ignore it (they are the Gauss-Markov quantities at the current
  // values).
  enum class LossScope { kTerm, kObservation };
  void AddTerm(ResidualTerm term, ceres::LossFunction* loss = nullptr,
               LossScope scope = LossScope::kTerm);
  const std::vector<ResidualTerm>& Terms() const { return terms_; }
  int NumObservationRows() const { return num_rows_; }

  // Fixes the column layout: each estimated parameter must be reached by a
  // term; the redundancy r = n_l - n_x must be positive. Called by Solve().
  Status Finalize();
  // After Finalize(): column of canonical parameter k, or -1 when not estimated.
  const std::vector<int>& FreeIndex() const { return free_index_; }
  const std::vector<std::string>& EstimatedNames() const { return estimated_names_; }
  int NumUnknowns() const { return static_cast<int>(estimated_names_.size()); }
  int Redundancy() const { return num_rows_ - NumUnknowns(); }

  StatusOr<AdjustmentSolveSummary> Solve(const AdjustmentOptions& options);

  // A, v at the current values, terms split into num_threads chunks.
  Linearization Linearize(int num_threads, bool other_columns) const;

  // v^T P v at the current values, without Jacobians (threaded like Linearize).
  double WeightedSquareSum(int num_threads) const;

  // Each term t (Terms() order) at the current values: its whitened residual
  // v_t and Jacobian A_t over the estimated columns, handed to
  // visit(t, v_t, A_t). Threaded like Linearize(): `visit` runs on several
  // threads at once, each term once, and must write only to what belongs to t.
  using TermVisitor =
      std::function<void(size_t, const Eigen::VectorXd&, const Eigen::MatrixXd&)>;
  void VisitTerms(int num_threads, const TermVisitor& visit) const;

  // ObservationTest per term and observation at the current values, with
  // N_inverse = N^-1 over the estimated columns (EstimationStatistics:
  // covariance / sigma0^2, or NormalMatrixAnalysis::inverse). a_priori_sigma0
  // > 0: Baarda's test; 0: Pope's, sigma_0 from the residuals. Threaded like
  // Linearize().
  std::vector<std::vector<ObservationTest>> ObservationTests(const Eigen::MatrixXd& N_inverse,
                                                             double a_priori_sigma0,
                                                             int num_threads) const;

  // GroupTest per term (same order as Terms()) at the current values, with
  // N_inverse and a_priori_sigma0 as for ObservationTests(); threaded like it.
  std::vector<GroupTest> GroupTests(const Eigen::MatrixXd& N_inverse, double a_priori_sigma0,
                                    const TermGroupColumns& columns, int num_threads) const;

  // Both in one evaluation of the terms: observations[t][i] as
  // ObservationTests(), groups[t] as GroupTests() (empty when `columns` is null).
  struct TermTests {
    std::vector<std::vector<ObservationTest>> observations;
    std::vector<GroupTest> groups;
  };
  TermTests Tests(const Eigen::MatrixXd& N_inverse, double a_priori_sigma0,
                  const TermGroupColumns* columns, int num_threads) const;

 private:
  Linearization LinearizeTerms(size_t begin, size_t end, bool other_columns,
                               const std::vector<int>& other_index) const;
  // Whitened residual and Jacobian (estimated columns) of term t.
  void EvaluateTerm(size_t t, Eigen::VectorXd* residual, Eigen::MatrixXd* A) const;

  SystemState* state_;
  std::vector<ParameterBlock> blocks_;
  std::vector<int> block_start_;
  std::vector<std::string> names_;
  std::vector<bool> estimated_;
  std::vector<ResidualTerm> terms_;
  std::vector<bool> block_used_;
  int num_rows_ = 0;
  bool finalized_ = false;
  std::vector<int> free_index_;
  std::vector<std::string> estimated_names_;
  std::unique_ptr<ceres::Problem> problem_;
};

}  // namespace robocal
