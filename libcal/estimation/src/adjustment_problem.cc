#include "robocal/adjustment_problem.h"

#include <ceres/ceres.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdio>
#include <functional>

#include "compressed_term_cost.h"
#include "pointwise_robust_cost.h"
#include "robocal/f_distribution.h"
#include "robocal/parallel_chunks.h"
#include "sigma_step_criterion.h"

namespace robocal {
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

using RowMajorMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// The rows of one observation (2 for a pixel, 1 for a point-to-plane
// condition, 3 for a measured point) fit in matrices without heap storage.
constexpr int kMaxRowsPerObservation = 6;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                  kMaxRowsPerObservation, kMaxRowsPerObservation>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRowsPerObservation, 1>;

// The whitened residual of one term and its Jacobian per parameter block
// (rows x block size), evaluated at the blocks' current values.
void EvaluateWithJacobians(const ResidualTerm& term, const std::vector<ParameterBlock>& blocks,
                           Eigen::VectorXd* residual, std::vector<RowMajorMatrix>* jacobian) {
  const int rows = term.NumRows();
  const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
  jacobian->resize(sizes.size());
  std::vector<double*> jacobian_pointers(sizes.size());
  std::vector<const double*> values(sizes.size());
  for (size_t b = 0; b < sizes.size(); ++b) {
    (*jacobian)[b].resize(rows, sizes[b]);
    jacobian_pointers[b] = (*jacobian)[b].data();
    values[b] = blocks[static_cast<size_t>(term.blocks[b])].values;
  }
  residual->resize(rows);
  const bool ok = term.cost->Evaluate(values.data(), residual->data(), jacobian_pointers.data());
  ROBOCAL_CHECK(ok, "evaluation failed at the solution for capture " << term.capture);
}

// S^+ over the identifiable directions of the group with columns C (see
// GroupTest): W with S^+ = W W^T, the kept shares in `shares`.
Eigen::MatrixXd GroupWhitening(const Eigen::MatrixXd& CtC, const Eigen::MatrixXd& S,
                               std::vector<double>* shares) {
  const int q = static_cast<int>(CtC.rows());
  // Jacobi scaling, then an orthonormal basis of the span of C (columns that
  // move nothing, e.g. the rotation of a one-point capture, drop out).
  Eigen::VectorXd d(q);
  for (int a = 0; a < q; ++a) d(a) = CtC(a, a) > 0.0 ? 1.0 / std::sqrt(CtC(a, a)) : 0.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> gram(d.asDiagonal() * CtC *
                                                            d.asDiagonal());
  const double largest = q > 0 ? gram.eigenvalues()(q - 1) : 0.0;
  std::vector<int> span;
  for (int k = 0; k < q; ++k) {
    if (gram.eigenvalues()(k) > 1e-12 * largest && gram.eigenvalues()(k) > 0.0) span.push_back(k);
  }
  Eigen::MatrixXd H(q, static_cast<int>(span.size()));
  for (size_t k = 0; k < span.size(); ++k) {
    H.col(static_cast<int>(k)) = d.asDiagonal() * gram.eigenvectors().col(span[k]) /
                                 std::sqrt(gram.eigenvalues()(span[k]));
  }
  // H^T C^T C H = I: the eigenvalues of H^T S H are the shares (0..1).
  Eigen::MatrixXd M = H.transpose() * S * H;
  M = 0.5 * (M + M.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(M);
  std::vector<int> kept;
  for (int k = 0; k < static_cast<int>(M.rows()); ++k) {
    if (eigen.eigenvalues()(k) >= kMinRedundancyNumber) kept.push_back(k);
  }
  Eigen::MatrixXd W(q, static_cast<int>(kept.size()));
  shares->clear();
  for (size_t k = 0; k < kept.size(); ++k) {
    const double lambda = eigen.eigenvalues()(kept[k]);
    W.col(static_cast<int>(k)) = H * eigen.eigenvectors().col(kept[k]) / std::sqrt(lambda);
    shares->push_back(std::min(1.0, lambda));
  }
  return W;
}

}  // namespace

bool AdjustmentOptions::IsValid(std::string* error) const {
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
  if (!(sigma_step_tolerance >= 0.0 && sigma_step_tolerance < 1.0)) {
    return fail("sigma_step_tolerance must be in [0, 1)");
  }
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

AdjustmentProblem::AdjustmentProblem(SystemState* state)
    : state_(state), blocks_(ParameterBlocksOf(state)) {
  ROBOCAL_CHECK(state_ != nullptr, "null state");
  for (const ParameterBlock& block : blocks_) {
    block_start_.push_back(static_cast<int>(names_.size()));
    names_.insert(names_.end(), block.names.begin(), block.names.end());
  }
  estimated_.assign(names_.size(), false);
  block_used_.assign(blocks_.size(), false);
  ceres::Problem::Options problem_options;
  problem_ = std::make_unique<ceres::Problem>(problem_options);
}

AdjustmentProblem::~AdjustmentProblem() = default;

int AdjustmentProblem::FindBlock(const std::string& label) const {
  for (size_t b = 0; b < blocks_.size(); ++b) {
    if (blocks_[b].label == label) return static_cast<int>(b);
  }
  return -1;
}

int AdjustmentProblem::ParameterIndex(const std::string& name) const {
  const auto found = std::find(names_.begin(), names_.end(), name);
  return found == names_.end() ? -1 : static_cast<int>(found - names_.begin());
}

Status AdjustmentProblem::SetEstimated(const std::vector<std::string>& names) {
  ROBOCAL_CHECK(!finalized_, "SetEstimated after Finalize");
  std::vector<bool> estimated(names_.size(), false);
  for (const std::string& name : names) {
    const int k = ParameterIndex(name);
    if (k < 0) {
      return Status::Error("unknown parameter \"" + name + "\" in the estimated set (expected " +
                           DescribeParameterNames() + " of this system)");
    }
    estimated[static_cast<size_t>(k)] = true;
  }
  estimated_ = std::move(estimated);
  return Status::Ok();
}

void AdjustmentProblem::AddTerm(ResidualTerm term, ceres::LossFunction* loss, LossScope scope) {
  ROBOCAL_CHECK(!finalized_, "AddTerm after Finalize");
  ROBOCAL_CHECK(term.cost != nullptr, "term without a cost function");
  const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
  ROBOCAL_CHECK(sizes.size() == term.blocks.size(),
                "cost has " << sizes.size() << " blocks, term names " << term.blocks.size());
  ROBOCAL_CHECK(term.rows_per_observation > 0 &&
                    term.cost->num_residuals() == term.NumRows(),
                "cost has " << term.cost->num_residuals() << " rows, term "
                            << term.NumObservations() << " observations of "
                            << term.rows_per_observation);
  ROBOCAL_CHECK(term.observation_ids.empty() ||
                    static_cast<int>(term.observation_ids.size()) == term.NumObservations(),
                term.observation_ids.size() << " ids for " << term.NumObservations()
                                            << " observations");
  std::vector<double*> pointers;
  for (size_t b = 0; b < term.blocks.size(); ++b) {
    const int block = term.blocks[b];
    ROBOCAL_CHECK(block >= 0 && block < static_cast<int>(blocks_.size()), "block " << block);
    ROBOCAL_CHECK(sizes[b] == blocks_[static_cast<size_t>(block)].Size(),
                  "block " << blocks_[static_cast<size_t>(block)].label << " has "
                           << blocks_[static_cast<size_t>(block)].Size() << " values, the cost "
                           << sizes[b]);
    pointers.push_back(blocks_[static_cast<size_t>(block)].values);
    block_used_[static_cast<size_t>(block)] = true;
  }
  // Ceres owns what it is given; each wrapper owns what it wraps (term.cost
  // stays the plain rows for Linearize and the tests).
  ceres::CostFunction* solved = term.cost;
  if (loss != nullptr && scope == LossScope::kObservation) {
    solved = new internal::PointwiseRobustCost(solved, term.rows_per_observation, loss);
    loss = nullptr;
  }
  if (internal::CompressedTermCost::Pays(*solved)) {
    solved = new internal::CompressedTermCost(solved);
  }
  problem_->AddResidualBlock(solved, loss, pointers);
  num_rows_ += term.NumRows();
  terms_.push_back(std::move(term));
}

Status AdjustmentProblem::Finalize() {
  if (finalized_) return Status::Ok();
  if (terms_.empty()) return Status::Error("no observations in any term");
  free_index_.assign(names_.size(), -1);
  estimated_names_.clear();
  for (size_t b = 0; b < blocks_.size(); ++b) {
    for (int c = 0; c < blocks_[b].Size(); ++c) {
      const size_t k = static_cast<size_t>(block_start_[b] + c);
      if (!estimated_[k]) continue;
      if (!block_used_[b]) {
        return Status::Error(names_[k] +
                             " is estimated but no observation depends on it (a station "
                             "without points, or a model extension without a hook?)");
      }
      free_index_[k] = static_cast<int>(estimated_names_.size());
      estimated_names_.push_back(names_[k]);
    }
  }
  if (Redundancy() <= 0) {
    return Status::Error(std::to_string(num_rows_) + " observations for " +
                         std::to_string(NumUnknowns()) +
                         " unknowns; the redundancy r = n_l - n_x must be positive");
  }
  // Hold the parameters that are not estimated.
  for (size_t b = 0; b < blocks_.size(); ++b) {
    if (!block_used_[b]) continue;
    const int size = blocks_[b].Size();
    std::vector<int> fixed;
    for (int c = 0; c < size; ++c) {
      if (free_index_[static_cast<size_t>(block_start_[b] + c)] < 0) fixed.push_back(c);
    }
    if (static_cast<int>(fixed.size()) == size) {
      problem_->SetParameterBlockConstant(blocks_[b].values);
    } else if (!fixed.empty()) {
      problem_->SetManifold(blocks_[b].values, new ceres::SubsetManifold(size, fixed));
    }
  }
  finalized_ = true;
  return Status::Ok();
}

StatusOr<AdjustmentSolveSummary> AdjustmentProblem::Solve(const AdjustmentOptions& options) {
  std::string option_error;
  if (!options.IsValid(&option_error)) return Status::Error("options: " + option_error);
  ROBOCAL_RETURN_IF_ERROR(Finalize());
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  solver_options.linear_solver_type = ChooseLinearSolver(options.linear_solver, NumUnknowns());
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
  std::unique_ptr<internal::SigmaStepCriterion> sigma_step;
  if (options.sigma_step_tolerance > 0.0) {
    sigma_step = std::make_unique<internal::SigmaStepCriterion>(
        *this, options.sigma_step_tolerance, options.num_threads);
    solver_options.update_state_every_iteration = true;
    solver_options.callbacks.push_back(sigma_step.get());
  }
  std::string ceres_error;
  if (!solver_options.IsValid(&ceres_error)) return Status::Error("solver options: " + ceres_error);
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, problem_.get(), &summary);
  if (options.verbose) std::printf("%s\n", summary.FullReport().c_str());
  AdjustmentSolveSummary result;
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.converged = summary.termination_type == ceres::CONVERGENCE ||
                     (sigma_step != nullptr && sigma_step->Met());
  result.usable = summary.termination_type != ceres::FAILURE && summary.IsSolutionUsable();
  result.message = summary.message;
  if (sigma_step != nullptr) {
    result.last_step_in_sigma = sigma_step->LastStepInSigma();
    if (sigma_step->Met()) {
      char text[160];
      std::snprintf(text, sizeof(text),
                    "Converged: every parameter's last update below %g sigma (largest %.2g sigma)",
                    options.sigma_step_tolerance, sigma_step->LastStepInSigma());
      result.message = text;
    }
  }
  result.linear_solver = ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
  result.jacobian_s = summary.jacobian_evaluation_time_in_seconds;
  result.solve_s =
      std::max(0.0, summary.minimizer_time_in_seconds - summary.jacobian_evaluation_time_in_seconds);
  return result;
}

Linearization AdjustmentProblem::LinearizeTerms(size_t begin, size_t end, bool other_columns,
                                                const std::vector<int>& other_index) const {
  const int num_unknowns = NumUnknowns();
  const int num_other = other_columns ? static_cast<int>(other_index.size()) : 0;
  std::vector<int> other_column(names_.size(), -1);
  for (int o = 0; o < num_other; ++o) other_column[static_cast<size_t>(other_index[o])] = o;
  Linearization result;
  result.N = Eigen::MatrixXd::Zero(num_unknowns, num_unknowns);
  result.g = Eigen::VectorXd::Zero(num_unknowns);
  if (other_columns) {
    result.N_xo = Eigen::MatrixXd::Zero(num_unknowns, num_other);
    result.N_oo = Eigen::MatrixXd::Zero(num_other, num_other);
    result.g_o = Eigen::VectorXd::Zero(num_other);
  }
  for (size_t t = begin; t < end; ++t) {
    const ResidualTerm& term = terms_[t];
    const int rows = term.NumRows();
    const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
    Eigen::VectorXd residual;
    std::vector<RowMajorMatrix> jacobian;
    EvaluateWithJacobians(term, blocks_, &residual, &jacobian);

    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(rows, num_unknowns);
    Eigen::MatrixXd A_other = Eigen::MatrixXd::Zero(rows, num_other);
    for (size_t b = 0; b < sizes.size(); ++b) {
      const int start = block_start_[static_cast<size_t>(term.blocks[b])];
      for (int c = 0; c < sizes[b]; ++c) {
        const size_t k = static_cast<size_t>(start + c);
        const int column = free_index_[k];
        if (column >= 0) {
          A.col(column) = jacobian[b].col(c);
        } else if (other_columns && other_column[k] >= 0) {
          A_other.col(other_column[k]) = jacobian[b].col(c);
        }
      }
    }
    // Nothing free (e.g. prediction residuals at a fixed state): Eigen's
    // rank update would bind a reference to the empty A's null data.
    if (num_unknowns > 0) {
      result.N.selfadjointView<Eigen::Lower>().rankUpdate(A.transpose());
      result.g += A.transpose() * residual;
    }
    if (other_columns) {
      result.N_xo += A.transpose() * A_other;
      if (num_other > 0) result.N_oo.selfadjointView<Eigen::Lower>().rankUpdate(A_other.transpose());
      result.g_o += A_other.transpose() * residual;
    }
    result.weighted_square_sum += residual.squaredNorm();
    result.residuals.push_back(std::move(residual));
  }
  return result;
}

Linearization AdjustmentProblem::Linearize(int num_threads, bool other_columns) const {
  ROBOCAL_CHECK(finalized_, "Linearize before Finalize");
  std::vector<int> other_index;
  for (size_t k = 0; k < names_.size(); ++k) {
    if (free_index_[k] < 0) other_index.push_back(static_cast<int>(k));
  }
  // The terms split into contiguous chunks, one thread each; partial sums
  // added in chunk order, residuals kept in term order.
  const size_t chunks = NumChunks(terms_.size(), num_threads);
  std::vector<Linearization> parts(chunks);
  RunInChunks(terms_.size(), num_threads, [&](size_t begin, size_t end) {
    size_t c = 0;  // the chunk that starts at `begin`
    while (terms_.size() * c / chunks != begin) ++c;
    parts[c] = LinearizeTerms(begin, end, other_columns, other_index);
  });
  Linearization result = std::move(parts[0]);
  for (size_t c = 1; c < chunks; ++c) {
    result.N += parts[c].N;
    result.g += parts[c].g;
    result.weighted_square_sum += parts[c].weighted_square_sum;
    for (Eigen::VectorXd& residual : parts[c].residuals) {
      result.residuals.push_back(std::move(residual));
    }
    if (other_columns) {
      result.N_xo += parts[c].N_xo;
      result.N_oo += parts[c].N_oo;
      result.g_o += parts[c].g_o;
    }
  }
  result.N = result.N.selfadjointView<Eigen::Lower>();
  if (other_columns) {
    result.N_oo = result.N_oo.selfadjointView<Eigen::Lower>();
    result.other = std::move(other_index);
  }
  return result;
}

void AdjustmentProblem::EvaluateTerm(size_t t, Eigen::VectorXd* residual,
                                     Eigen::MatrixXd* A) const {
  const ResidualTerm& term = terms_[t];
  const int rows = term.NumRows();
  const std::vector<int32_t>& sizes = term.cost->parameter_block_sizes();
  std::vector<RowMajorMatrix> jacobian;
  EvaluateWithJacobians(term, blocks_, residual, &jacobian);
  *A = Eigen::MatrixXd::Zero(rows, NumUnknowns());
  for (size_t b = 0; b < sizes.size(); ++b) {
    const int start = block_start_[static_cast<size_t>(term.blocks[b])];
    for (int c = 0; c < sizes[b]; ++c) {
      const int column = free_index_[static_cast<size_t>(start + c)];
      if (column >= 0) A->col(column) = jacobian[b].col(c);
    }
  }
}

double SnoopingCriticalValue(double alpha, int rows_per_observation, int redundancy,
                             bool a_priori) {
  ROBOCAL_CHECK(alpha > 0.0 && alpha < 1.0 && rows_per_observation > 0, "alpha " << alpha);
  const double m = rows_per_observation;
  if (a_priori || redundancy - rows_per_observation <= 0) {
    // chi^2(m) = m F(m, inf); for m = 2 this is -2 ln(alpha).
    if (rows_per_observation == 2) return -2.0 * std::log(alpha);
    return m * FDistributionQuantile(1.0 - alpha, m, std::numeric_limits<double>::infinity());
  }
  return m * FDistributionQuantile(1.0 - alpha, m, static_cast<double>(redundancy) - m);
}

double AdjustmentProblem::WeightedSquareSum(int num_threads) const {
  ROBOCAL_CHECK(finalized_, "WeightedSquareSum before Finalize");
  std::vector<double> square_sums(terms_.size(), 0.0);
  RunInChunks(terms_.size(), num_threads, [&](size_t begin, size_t end) {
    std::vector<const double*> values;
    Eigen::VectorXd v;
    for (size_t t = begin; t < end; ++t) {
      const ResidualTerm& term = terms_[t];
      values.clear();
      for (const int block : term.blocks) values.push_back(blocks_[static_cast<size_t>(block)].values);
      v.resize(term.NumRows());
      const bool ok = term.cost->Evaluate(values.data(), v.data(), nullptr);
      ROBOCAL_CHECK(ok, "evaluation failed for capture " << term.capture);
      square_sums[t] = v.squaredNorm();
    }
  });
  double sum = 0.0;
  for (double square_sum : square_sums) sum += square_sum;  // in term order
  return sum;
}

void AdjustmentProblem::VisitTerms(int num_threads, const TermVisitor& visit) const {
  ROBOCAL_CHECK(finalized_, "VisitTerms before Finalize");
  RunInChunks(terms_.size(), num_threads, [&](size_t begin, size_t end) {
    Eigen::VectorXd v;
    Eigen::MatrixXd A;
    for (size_t t = begin; t < end; ++t) {
      EvaluateTerm(t, &v, &A);
      visit(t, v, A);
    }
  });
}

namespace {

// r_i and q_i of each observation of one term (ObservationTest), from its
// whitened residual v and Jacobian A.
std::vector<ObservationTest> TermObservationTests(const ResidualTerm& term,
                                                  const Eigen::VectorXd& v,
                                                  const Eigen::MatrixXd& A,
                                                  const Eigen::MatrixXd& N_inverse) {
  const int m = term.rows_per_observation;
  ROBOCAL_CHECK(m <= kMaxRowsPerObservation, m << " rows per observation");
  const Eigen::MatrixXd A_N_inverse = A * N_inverse;
  std::vector<ObservationTest> tests;
  tests.reserve(static_cast<size_t>(term.NumObservations()));
  for (int i = 0; i < term.NumObservations(); ++i) {
    // Q_vv,i = I - A_i N^-1 A_i^T (whitened).
    const SmallMatrix Q_vv = SmallMatrix::Identity(m, m) -
                             A_N_inverse.middleRows(i * m, m) * A.middleRows(i * m, m).transpose();
    ObservationTest test;
    test.redundancy = Q_vv.trace();
    if (test.redundancy >= kMinRedundancyNumber) {
      const SmallVector v_i = v.segment(i * m, m);
      const Eigen::LDLT<SmallMatrix> ldlt(Q_vv);
      test.q = std::max(0.0, v_i.dot(ldlt.solve(v_i)));
    }
    tests.push_back(test);
  }
  return tests;
}

// What the group test of one term needs from its evaluation (GroupTest):
// B = A_t^T C, the whitening W of S, C^T v_t and the shares.
struct TermGroup {
  GroupTest test;
  Eigen::MatrixXd B, W;
  Eigen::VectorXd Ctv;
};

TermGroup TermGroupPart(size_t t, const Eigen::VectorXd& v, const Eigen::MatrixXd& A,
                        const Eigen::MatrixXd& N_inverse, const TermGroupColumns& columns) {
  TermGroup group;
  const Eigen::MatrixXd C = columns(t, v);
  group.test.estimate = Eigen::VectorXd::Zero(C.cols());
  if (C.cols() == 0) return group;
  ROBOCAL_CHECK(C.rows() == v.size(), "group columns of term " << t << " have " << C.rows()
                                                              << " rows, the term " << v.size());
  group.B = A.transpose() * C;
  const Eigen::MatrixXd CtC = C.transpose() * C;
  const Eigen::MatrixXd S = CtC - group.B.transpose() * N_inverse * group.B;
  std::vector<double> shares;
  group.W = GroupWhitening(CtC, 0.5 * (S + S.transpose()), &shares);
  group.test.q = static_cast<int>(group.W.cols());
  for (double share : shares) group.test.redundancy += share;
  group.Ctv = C.transpose() * v;
  return group;
}

}  // namespace

AdjustmentProblem::TermTests AdjustmentProblem::Tests(const Eigen::MatrixXd& N_inverse,
                                                      double a_priori_sigma0,
                                                      const TermGroupColumns* columns,
                                                      int num_threads) const {
  ROBOCAL_CHECK(finalized_, "tests before Finalize");
  ROBOCAL_CHECK(N_inverse.rows() == NumUnknowns() && N_inverse.cols() == NumUnknowns(),
                "N^-1 is " << N_inverse.rows() << " x " << N_inverse.cols() << ", "
                           << NumUnknowns() << " unknowns");
  TermTests result;
  result.observations.resize(terms_.size());
  std::vector<TermGroup> groups(columns != nullptr ? terms_.size() : 0);
  std::vector<double> square_sums(terms_.size(), 0.0);
  std::vector<Eigen::VectorXd> gradients(terms_.size());  // A_t^T v_t
  VisitTerms(num_threads, [&](size_t t, const Eigen::VectorXd& v, const Eigen::MatrixXd& A) {
    square_sums[t] = v.squaredNorm();
    result.observations[t] = TermObservationTests(terms_[t], v, A, N_inverse);
    if (columns == nullptr) return;
    gradients[t] = A.transpose() * v;
    groups[t] = TermGroupPart(t, v, A, N_inverse, *columns);
  });
  double omega = 0.0;  // v^T P v
  for (double square_sum : square_sums) omega += square_sum;
  const int r = Redundancy();

  // Observations: Baarda's or Pope's T_i.
  for (size_t t = 0; t < terms_.size(); ++t) {
    const int m = terms_[t].rows_per_observation;
    for (ObservationTest& test : result.observations[t]) {
      if (a_priori_sigma0 > 0.0) {
        test.T = test.q / (a_priori_sigma0 * a_priori_sigma0);
      } else if (r > m) {
        const double variance_without_i = std::max(omega - test.q, 0.0) / (r - m);
        test.T = variance_without_i > 0.0 ? test.q / variance_without_i
                                       : (test.q > 0.0 ? std::numeric_limits<double>::infinity()
                                                       : 0.0);
      }
    }
  }
  if (columns == nullptr) return result;

  // Groups. g = C^T v - B^T N^-1 A^T v: the gradient's own part is projected
  // out, so that a solve stopped short of the minimum (noise-free data, where
  // the remainder is all there is) does not count as an offset.
  Eigen::VectorXd gradient = Eigen::VectorXd::Zero(NumUnknowns());
  for (const Eigen::VectorXd& part : gradients) gradient += part;
  const Eigen::VectorXd step = N_inverse * gradient;
  for (TermGroup& group : groups) {
    GroupTest& test = group.test;
    if (test.q == 0) continue;
    const Eigen::VectorXd g = group.Ctv - group.B.transpose() * step;
    const Eigen::VectorXd h = group.W.transpose() * g;
    test.omega = h.squaredNorm();
    test.estimate = -group.W * h;
  }
  // At the minimum: v^T P v less the part a full step would remove.
  const double omega_at_minimum = std::max(0.0, omega - gradient.dot(step));
  result.groups.reserve(groups.size());
  for (TermGroup& group : groups) {
    GroupTest& test = group.test;
    if (test.q > 0) {
      double dof = kInfiniteDegreesOfFreedom;
      bool tested = true;
      if (a_priori_sigma0 > 0.0) {
        test.T = test.omega / (a_priori_sigma0 * a_priori_sigma0);
      } else if (r > test.q) {
        dof = r - test.q;
        const double variance_without = std::max(omega_at_minimum - test.omega, 0.0) / dof;
        test.T = variance_without > 0.0
                     ? test.omega / variance_without
                     : (test.omega > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
      } else {
        tested = false;  // nothing left to compare with
      }
      if (tested) {
        test.p_value = std::isfinite(test.T) ? FDistributionUpperTail(test.T / test.q, test.q, dof)
                                             : 0.0;
      }
    }
    result.groups.push_back(std::move(test));
  }
  return result;
}

std::vector<std::vector<ObservationTest>> AdjustmentProblem::ObservationTests(
    const Eigen::MatrixXd& N_inverse, double a_priori_sigma0, int num_threads) const {
  return Tests(N_inverse, a_priori_sigma0, nullptr, num_threads).observations;
}

std::vector<GroupTest> AdjustmentProblem::GroupTests(const Eigen::MatrixXd& N_inverse,
                                                     double a_priori_sigma0,
                                                     const TermGroupColumns& columns,
                                                     int num_threads) const {
  return Tests(N_inverse, a_priori_sigma0, &columns, num_threads).groups;
}

}  // namespace robocal
