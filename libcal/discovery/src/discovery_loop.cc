// The one discovery loop (discovery_loop.h; docs/discovery.md "The loop").
#include "robocal/discovery_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "robocal/degeneracy.h"
#include "robocal/f_distribution.h"
#include "robocal/holdout_split.h"
#include "robocal/parameter_blocks.h"
#include "robocal/parameter_name.h"

namespace robocal {
namespace {

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[256];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

const ParameterEstimate* FindEstimate(const CalibrationResult& result, const std::string& name) {
  for (const ParameterEstimate& p : result.parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}



// A candidate explains a variable's structure when its predicted drop is at
// least this share of what it and the variable's generic basis explain
// together; the rest is tested again after it is added.
constexpr double kExplainsMost = 0.5;

bool Stronger(const CandidateResult& a, const CandidateResult& b) {
  if (a.test.p_value != b.test.p_value) return a.test.p_value < b.test.p_value;
  return a.test.T / a.test.q > b.test.T / b.test.q;
}

// p of the increment of generic basis g over candidate c: the F test of
// (drop(c + g) - drop(c)) / q_g against sigma^2 of the model with both; 1
// when g adds no direction. *share_out (may be null): drop(c) / drop(c + g),
// how much of the structure the two follow c explains.
double IncrementP(const CandidateScores& scores, const CandidateResult& c, const CandidateResult& g,
                  double* F_out, double* share_out = nullptr) {
  std::vector<std::string> both = c.candidate.parameters;
  both.insert(both.end(), g.candidate.parameters.begin(), g.candidate.parameters.end());
  const ScoreTest joint = scores.tester->Test(both);
  const int q = joint.q - c.test.q;
  const double omega = scores.sigma0 * scores.sigma0 * scores.redundancy;
  const int dof = scores.redundancy - joint.q;
  if (q <= 0 || dof <= 0) return 1.0;
  const double sigma2 = (omega - joint.predicted_drop) / dof;
  const double F = (joint.predicted_drop - c.test.predicted_drop) / q / sigma2;
  *F_out = F;
  if (share_out != nullptr && joint.predicted_drop > 0.0) {
    *share_out = c.test.predicted_drop / joint.predicted_drop;
  }
  return FDistributionUpperTail(F, q, dof);
}

// The parameters of a candidate that the current model leaves identifiable
// (a datum for the rest): greedily, the one whose own score test is the
// most separable first, then each that adds an identifiable direction
// (ScoreTester::Test's q). A plate's overall scale, for instance, is one
// with the lengths of the arm: of target.scale (sx, sy) one stays fixed.
std::vector<std::string> IdentifiableSubset(const ScoreTester& tester,
                                            const std::vector<std::string>& parameters) {
  std::vector<std::pair<double, std::string>> order;
  for (const std::string& name : parameters) order.push_back({-tester.Test({name}).separability, name});
  std::stable_sort(order.begin(), order.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::string> kept;
  int q = 0;
  for (const auto& [negative_share, name] : order) {
    std::vector<std::string> trial = kept;
    trial.push_back(name);
    const int trial_q = tester.Test(trial).q;
    if (trial_q > q) {
      kept = std::move(trial);
      q = trial_q;
    }
  }
  // Back in the candidate's order.
  std::vector<std::string> ordered;
  for (const std::string& name : parameters) {
    if (std::find(kept.begin(), kept.end(), name) != kept.end()) ordered.push_back(name);
  }
  return ordered;
}

// Forwards to an observation kind and adds up the wall time of each call per
// stage (DiscoveryReport::stage_times), so that a user sees where a slow
// discovery spends it.
class TimedObservations final : public DiscoveryObservations {
 public:
  explicit TimedObservations(const DiscoveryObservations& kind) : kind_(kind) {}

  StatusOr<CalibrationResult> Fit(const ModelUnderTest& model) const override {
    return Timed("fit", [&] { return kind_.Fit(model); });
  }
  StatusOr<CandidateScores> Score(const ModelUnderTest& model) const override {
    return Timed("score tests", [&] { return kind_.Score(model); });
  }
  StatusOr<Eigen::VectorXd> HoldoutResiduals(const ModelUnderTest& model) const override {
    return Timed("held-out prediction", [&] { return kind_.HoldoutResiduals(model); });
  }
  Status Extend(const Candidate& candidate, ModelUnderTest* model) const override {
    return kind_.Extend(candidate, model);
  }
  std::string SeparatedBy(const Candidate& a, const Candidate& b) const override {
    return kind_.SeparatedBy(a, b);
  }
  const SensorModel* Sensor() const override { return kind_.Sensor(); }
  double FitRms(const CalibrationResult& result) const override { return kind_.FitRms(result); }
  int RowsPerPoint() const override { return kind_.RowsPerPoint(); }
  std::string Unit() const override { return kind_.Unit(); }
  std::string DisplayUnit() const override { return kind_.DisplayUnit(); }
  double DisplayScale() const override { return kind_.DisplayScale(); }
  bool HandEyeOnly() const override { return kind_.HandEyeOnly(); }
  std::vector<int> FitGroupStations() const override { return kind_.FitGroupStations(); }
  StatusOr<CalibrationResult> FitLeavingOut(const ModelUnderTest& model,
                                            const std::vector<bool>& left_out) const override {
    return kind_.FitLeavingOut(model, left_out);
  }
  StatusOr<std::vector<Eigen::VectorXd>> PredictFitGroups(const ModelUnderTest& model,
                                                          const std::vector<bool>& selected) const override {
    return kind_.PredictFitGroups(model, selected);
  }
  StatusOr<std::vector<Eigen::VectorXd>> CrossValidatedPredictions(
      const ModelUnderTest& model, const std::vector<int>& fold_of_group, int folds) const override {
    return Timed("cross-validation",
                 [&] { return kind_.CrossValidatedPredictions(model, fold_of_group, folds); });
  }
  StatusOr<std::unique_ptr<AdjustmentProblem>> FitProblem(const ModelUnderTest& model,
                                                          SystemState* state) const override {
    return kind_.FitProblem(model, state);
  }
  int NumThreads() const override { return kind_.NumThreads(); }
  std::vector<UnexplainedStructure> LocalStructure(const ModelUnderTest& model, const CalibrationResult& result,
                                                   double alpha) const override {
    return Timed("local structure", [&] { return kind_.LocalStructure(model, result, alpha); });
  }
  std::vector<ResidualDiagnostic> Diagnostics(const ModelUnderTest& model,
                                              const CalibrationResult& result) const override {
    return Timed("diagnostics", [&] { return kind_.Diagnostics(model, result); });
  }

  std::vector<DiscoveryReport::StageTime> StageTimes() const {
    std::vector<DiscoveryReport::StageTime> times;
    for (const auto& [stage, time] : times_) times.push_back({stage, time.first, time.second});
    return times;  // by stage name: the same order in every run
  }

 template <typename Call>
  auto Timed(const std::string& stage, const Call& call) const -> decltype(call()) {
    const auto start = std::chrono::steady_clock::now();
    auto value = call();
    std::pair<double, int>& time = times_[stage];
    time.first += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++time.second;
    return value;
  }

 private:
  const DiscoveryObservations& kind_;
  mutable std::map<std::string, std::pair<double, int>> times_;
};

}  // namespace

void EstimateInCanonicalOrder(const std::vector<std::string>& parameters, ModelUnderTest* model) {
  std::set<std::string> names(model->estimated.begin(), model->estimated.end());
  names.insert(parameters.begin(), parameters.end());
  std::vector<std::string> ordered;
  for (const NamedValue& value : FlattenState(model->state)) {
    if (names.count(value.name)) ordered.push_back(value.name);
  }
  model->estimated = ordered;
}

void ScoreCandidatesOutside(const std::vector<Candidate>& candidates,
                            const std::vector<std::string>& estimated, SystemState* state,
                            CandidateScores* scores) {
  const auto ranges = ParameterRangesOf(state);
  const std::set<std::string> in_model(estimated.begin(), estimated.end());
  for (const Candidate& candidate : candidates) {
    bool inside = false;
    for (const std::string& name : candidate.parameters) inside |= in_model.count(name) != 0;
    if (inside) continue;
    CandidateResult result;
    result.candidate = candidate;
    result.test = scores->tester->Test(candidate.parameters);
    for (size_t k = 0; k < candidate.parameters.size() && result.test.identifiable(); ++k) {
      const auto range = ranges.find(candidate.parameters[k]);
      if (range == ranges.end()) continue;
      const double value = GetNamedValue(candidate.parameters[k], *state).value() +
                           result.test.estimates(static_cast<int>(k));
      result.in_range &= value >= range->second.first && value <= range->second.second;
    }
    scores->candidates.push_back(std::move(result));
  }
}

bool DiscoveryLoopOptions::IsValid(std::string* error) const {
  if (!(alpha > 0.0 && alpha < 0.5)) {
    *error = "alpha must be in (0, 0.5)";
    return false;
  }
  if (!(min_separability >= 0.0 && min_separability <= 1.0)) {
    *error = "min_separability must be in [0, 1]";
    return false;
  }
  if (max_iterations < 0 || max_iterations > 50) {
    *error = "max_iterations must be in 0..50";
    return false;
  }
  if (!(fix_tolerance >= 0.0 && fix_tolerance < 1.0)) {
    *error = "fix_tolerance must be in [0, 1)";
    return false;
  }
  if (max_fix_trials < 0 || num_threads < 1) {
    *error = "max_fix_trials must be >= 0 and num_threads >= 1";
    return false;
  }
  if (decision_folds < 0 || decision_folds > 50) {
    *error = "decision_folds must be in 0..50";
    return false;
  }
  return true;
}

std::vector<std::string> NamedMembers(const std::string& answer) {
  std::vector<std::string> members;
  const std::string separator = kClassMemberSeparator;
  size_t begin = 0;
  while (true) {
    const size_t end = answer.find(separator, begin);
    members.push_back(answer.substr(begin, end == std::string::npos ? std::string::npos : end - begin));
    if (end == std::string::npos) break;
    begin = end + separator.size();
  }
  return members;
}

void AssignHolmAdjusted(std::vector<CandidateResult>* candidates) {
  std::vector<double> family;
  for (const CandidateResult& c : *candidates) {
    if (c.test.identifiable()) family.push_back(c.test.p_value);
  }
  const std::vector<double> holm = HolmAdjusted(family);
  size_t k = 0;
  for (CandidateResult& c : *candidates) {
    if (c.test.identifiable()) c.p_holm = holm[k++];
  }
}

HoldoutComparison CompareHoldout(const Eigen::VectorXd& before, const Eigen::VectorXd& after,
                                 double sigma0, int rows_per_point) {
  HoldoutComparison comparison;
  const auto rms = [rows_per_point](const Eigen::VectorXd& e) {
    return e.size() > 0 ? std::sqrt(e.squaredNorm() * rows_per_point / static_cast<double>(e.size()))
                        : 0.0;
  };
  comparison.rms_before = rms(before);
  comparison.rms_after = rms(after);
  if (before.size() == 0 || after.size() != before.size() || !(sigma0 > 0.0)) {
    // Different points project (or nothing held out): the plain comparison.
    comparison.worse = before.size() > 0 && !(comparison.rms_after < comparison.rms_before);
    comparison.z = comparison.worse ? std::numeric_limits<double>::infinity() : 0.0;
    comparison.p = comparison.worse ? 0.0 : 1.0;
    return comparison;
  }
  const double rise = after.squaredNorm() - before.squaredNorm();
  const double change = (after - before).norm();
  comparison.z = change > 0.0 ? rise / (2.0 * sigma0 * change) : 0.0;
  comparison.p = 0.5 * std::erfc(comparison.z / std::sqrt(2.0));
  return comparison;
}

StatusOr<std::vector<Eigen::VectorXd>> OneStepCrossValidation(const AdjustmentProblem& problem,
                                                              const std::vector<int>& fold_of_group,
                                                              int folds, int num_threads) {
  const std::vector<ResidualTerm>& terms = problem.Terms();
  const int n = problem.NumUnknowns();
  const auto fold_of = [&](size_t t) {
    const size_t j = static_cast<size_t>(terms[t].capture);
    ROBOCAL_CHECK(j < fold_of_group.size(), "term " << t << " of group " << j << ", "
                                                    << fold_of_group.size() << " groups");
    return fold_of_group[j];
  };
  std::vector<Eigen::MatrixXd> N_term(terms.size());
  std::vector<Eigen::VectorXd> g_term(terms.size());
  problem.VisitTerms(num_threads, [&](size_t t, const Eigen::VectorXd& v, const Eigen::MatrixXd& A) {
    N_term[t] = A.transpose() * A;
    g_term[t] = A.transpose() * v;
  });
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  std::vector<Eigen::MatrixXd> N_fold(static_cast<size_t>(folds), Eigen::MatrixXd::Zero(n, n));
  std::vector<Eigen::VectorXd> g_fold(static_cast<size_t>(folds), Eigen::VectorXd::Zero(n));
  for (size_t t = 0; t < terms.size(); ++t) {
    N += N_term[t];
    g += g_term[t];
    const int f = fold_of(t);
    if (f < 0 || f >= folds) continue;
    N_fold[static_cast<size_t>(f)] += N_term[t];
    g_fold[static_cast<size_t>(f)] += g_term[t];
  }
  // Each fold's step, with the adjustment's own degeneracy analysis of N - N_f.
  std::vector<Eigen::VectorXd> step(static_cast<size_t>(folds), Eigen::VectorXd::Zero(n));
  for (int f = 0; f < folds; ++f) {
    const NormalMatrixAnalysis training = AnalyseNormalMatrix(
        N - N_fold[static_cast<size_t>(f)], problem.EstimatedNames(), kDefaultDegeneracyThreshold);
    if (!training.undetermined.empty()) {
      return Status::Error("fold " + std::to_string(f + 1) + " of " + std::to_string(folds) +
                           ": the other folds do not determine the model (" +
                           training.undetermined.front() + ")");
    }
    step[static_cast<size_t>(f)] = -training.inverse * (g - g_fold[static_cast<size_t>(f)]);
  }
  std::vector<Eigen::VectorXd> term_prediction(terms.size());
  problem.VisitTerms(num_threads, [&](size_t t, const Eigen::VectorXd& v, const Eigen::MatrixXd& A) {
    const int f = fold_of(t);
    if (f >= 0 && f < folds) term_prediction[t] = v + A * step[static_cast<size_t>(f)];
  });
  std::vector<Eigen::VectorXd> predicted(fold_of_group.size());
  for (size_t t = 0; t < terms.size(); ++t) {
    Eigen::VectorXd& group = predicted[static_cast<size_t>(terms[t].capture)];
    Eigen::VectorXd joined(group.size() + term_prediction[t].size());
    joined << group, term_prediction[t];
    group = std::move(joined);
  }
  return predicted;
}

StatusOr<std::vector<Eigen::VectorXd>> DiscoveryObservations::CrossValidatedPredictions(
    const ModelUnderTest& model, const std::vector<int>& fold_of_group, int folds) const {
  SystemState state = model.state;
  StatusOr<std::unique_ptr<AdjustmentProblem>> problem = FitProblem(model, &state);
  if (!problem.ok()) return problem.status();
  if (*problem) return OneStepCrossValidation(**problem, fold_of_group, folds, NumThreads());
  std::vector<Eigen::VectorXd> predicted(fold_of_group.size());
  for (int f = 0; f < folds; ++f) {
    std::vector<bool> in_fold(fold_of_group.size());
    bool any = false;
    for (size_t j = 0; j < fold_of_group.size(); ++j) any |= in_fold[j] = fold_of_group[j] == f;
    if (!any) continue;
    StatusOr<CalibrationResult> fitted = FitLeavingOut(model, in_fold);
    if (!fitted.ok()) {
      return Status::Error("fold " + std::to_string(f + 1) + " of " + std::to_string(folds) + ": " +
                           fitted.message());
    }
    ModelUnderTest trained = model;
    trained.state = fitted->state;
    StatusOr<std::vector<Eigen::VectorXd>> fold = PredictFitGroups(trained, in_fold);
    if (!fold.ok()) return fold.status();
    for (size_t j = 0; j < fold_of_group.size(); ++j) {
      if (in_fold[j]) predicted[j] = std::move((*fold)[j]);
    }
  }
  return predicted;
}

HoldoutComparison CompareGroupPredictions(const std::vector<Eigen::VectorXd>& before,
                                          const std::vector<Eigen::VectorXd>& after,
                                          int rows_per_point) {
  HoldoutComparison comparison;
  double square_before = 0.0, square_after = 0.0;
  Eigen::Index rows_before = 0, rows_after = 0;
  bool same_points = before.size() == after.size();
  std::vector<double> rise;
  for (size_t j = 0; j < before.size(); ++j) {
    square_before += before[j].squaredNorm();
    rows_before += before[j].size();
    if (j < after.size()) {
      same_points &= after[j].size() == before[j].size();
      if (before[j].size() > 0) rise.push_back(after[j].squaredNorm() - before[j].squaredNorm());
    }
  }
  for (const Eigen::VectorXd& e : after) {
    square_after += e.squaredNorm();
    rows_after += e.size();
  }
  const auto rms = [rows_per_point](double square, Eigen::Index rows) {
    return rows > 0 ? std::sqrt(square * rows_per_point / static_cast<double>(rows)) : 0.0;
  };
  comparison.rms_before = rms(square_before, rows_before);
  comparison.rms_after = rms(square_after, rows_after);
  const size_t n = rise.size();
  double mean = 0.0, spread = 0.0;
  for (double d : rise) mean += d / static_cast<double>(n);
  for (double d : rise) spread += (d - mean) * (d - mean);
  const double standard_error = n > 1 ? std::sqrt(spread / static_cast<double>(n - 1) / static_cast<double>(n)) : 0.0;
  if (!same_points || n < 2 || !(standard_error > 0.0)) {
    comparison.worse = rows_before > 0 && !(comparison.rms_after < comparison.rms_before);
    comparison.z = comparison.worse ? std::numeric_limits<double>::infinity() : 0.0;
    comparison.p = comparison.worse ? 0.0 : 1.0;
    return comparison;
  }
  comparison.z = mean / standard_error;
  const double two_sided = FDistributionUpperTail(comparison.z * comparison.z, 1, static_cast<int>(n) - 1);
  comparison.p = comparison.z > 0.0 ? 0.5 * two_sided : 1.0 - 0.5 * two_sided;
  return comparison;
}

std::vector<EquivalenceClass> ClassifyCandidates(const DiscoveryObservations& observations,
                                                 CandidateScores* scores) {
  std::vector<CandidateResult>& candidates = scores->candidates;
  AssignHolmAdjusted(&candidates);
  std::vector<size_t> named;
  for (size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].test.identifiable() && !candidates[i].candidate.generic) named.push_back(i);
  }
  std::vector<size_t> parent(candidates.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const std::function<size_t(size_t)> root = [&](size_t i) {
    return parent[i] == i ? i : parent[i] = root(parent[i]);
  };
  std::map<std::pair<size_t, size_t>, double> correlation;
  for (size_t a = 0; a < named.size(); ++a) {
    for (size_t b = a + 1; b < named.size(); ++b) {
      const double rho = scores->tester->SignatureCorrelation(candidates[named[a]].candidate.parameters,
                                                              candidates[named[b]].candidate.parameters);
      for (const auto& [self, other] : {std::pair(named[a], named[b]), std::pair(named[b], named[a])}) {
        CandidateResult& c = candidates[self];
        if (rho > c.nearest_correlation) {
          c.nearest_correlation = rho;
          c.nearest = candidates[other].candidate.name;
        }
      }
      if (rho > kClassCorrelation) {
        parent[root(named[a])] = root(named[b]);
        correlation[{named[a], named[b]}] = rho;
      }
    }
  }
  std::vector<EquivalenceClass> classes;
  std::map<size_t, int> class_of_root;
  for (size_t i : named) {
    const size_t r = root(i);
    bool alone = true;
    for (size_t j : named) alone &= j == i || root(j) != r;
    if (alone) continue;
    auto it = class_of_root.find(r);
    if (it == class_of_root.end()) {
      it = class_of_root.emplace(r, static_cast<int>(classes.size())).first;
      classes.emplace_back();
    }
    candidates[i].equivalence_class = it->second;
    classes[static_cast<size_t>(it->second)].members.push_back(candidates[i].candidate.name);
  }
  for (const auto& [pair, rho] : correlation) {
    EquivalenceClass& cls = classes[static_cast<size_t>(candidates[pair.first].equivalence_class)];
    cls.max_correlation = std::max(cls.max_correlation, rho);
    if (cls.separated_by.empty()) {
      cls.separated_by =
          observations.SeparatedBy(candidates[pair.first].candidate, candidates[pair.second].candidate);
    }
  }
  return classes;
}

StatusOr<DiscoveryReport> RunDiscoveryLoop(const DiscoveryObservations& kind,
                                           const ModelUnderTest& baseline,
                                           const DiscoveryLoopOptions& options,
                                           const DiscoveryProgress& progress) {
  const TimedObservations observations(kind);
  const auto started = std::chrono::steady_clock::now();
  std::string error;
  if (!options.IsValid(&error)) return Status::Error("discovery options: " + error);
  const auto say = [&](const std::string& line) {
    if (progress) progress(line);
  };
  const double shown = observations.DisplayScale();
  const std::string unit = " " + observations.DisplayUnit();
  const int rows_per_point = observations.RowsPerPoint();
  DiscoveryReport report;
  report.unit = observations.Unit();
  // The current model: its state (x^ and the enabled extensions), estimated set, fit.
  ModelUnderTest model = baseline;
  StatusOr<CalibrationResult> current = observations.Fit(model);
  if (!current.ok()) return Status::Error("baseline fit: " + current.message());
  model.state = current->state;
  StatusOr<Eigen::VectorXd> holdout_residuals = observations.HoldoutResiduals(model);
  if (!holdout_residuals.ok()) return holdout_residuals.status();
  const bool holds_out = holdout_residuals->size() > 0;
  double holdout_rms =
      CompareHoldout(*holdout_residuals, *holdout_residuals, current->sigma0, rows_per_point).rms_before;
  report.rms_fit_baseline = observations.FitRms(*current);
  report.diagnostics_baseline = observations.Diagnostics(model, *current);
  report.rms_holdout_baseline = holdout_rms;
  say(Format("baseline: sigma0 %.4f", current->sigma0 * shown) + unit +
      Format(", RMS fit %.4f", report.rms_fit_baseline * shown) + unit +
      Format(", held-out %.4f", holdout_rms * shown) + unit);
  if (observations.HandEyeOnly()) {
    report.notes.push_back(
        "hand-eye-only dataset (flange poses, no joint readings): the candidates of the joints "
        "and the kinematic parameters (elastic, cyclic, scale, drift) are left out; the camera, "
        "target and sensor candidates are tested");
    say("  " + report.notes.back());
  }
  // The decisions: K-fold cross-validated over the fit groups where every
  // fold can be fitted, else the held-out split.
  std::vector<int> fold_of_group;
  std::vector<Eigen::VectorXd> cv_current;
  bool cross_validate = false;
  if (options.decision_folds > 1) {
    const std::vector<int> stations = observations.FitGroupStations();
    std::map<int, int> per_station;
    for (int station : stations) ++per_station[station];
    bool enough = stations.size() >= static_cast<size_t>(options.decision_folds);
    for (const auto& [station, count] : per_station) enough &= count >= 2;
    std::string why = "needs a capture per fold and two per station";
    if (enough) {
      fold_of_group = AssignFolds(stations, options.decision_folds, options.decision_seed);
      StatusOr<std::vector<Eigen::VectorXd>> cv =
          observations.CrossValidatedPredictions(model, fold_of_group, options.decision_folds);
      if (cv.ok()) {
        cv_current = std::move(cv).value();
        cross_validate = true;
        report.decision_folds = options.decision_folds;
      } else {
        why = cv.message();
      }
    }
    if (!cross_validate) {
      report.notes.push_back("no cross-validated decisions (" + why + "): the held-out split decides");
      say("  " + report.notes.back());
    }
  }
  // Is `other` (fitted; its held-out test `holdout_test`) a worse predictor
  // than the current model? *cv_other receives its cross-validated predictions.
  struct Verdict {
    bool worse = false;
    bool cross_validated = false;
    HoldoutComparison cv;
    std::string why;
  };
  const auto judge = [&](const ModelUnderTest& other, const HoldoutComparison& holdout_test,
                         std::vector<Eigen::VectorXd>* cv_other) {
    Verdict verdict;
    if (cross_validate) {
      StatusOr<std::vector<Eigen::VectorXd>> cv =
          observations.CrossValidatedPredictions(other, fold_of_group, options.decision_folds);
      if (cv.ok()) {
        verdict.cross_validated = true;
        verdict.cv = CompareGroupPredictions(cv_current, *cv, rows_per_point);
        verdict.worse = verdict.cv.worse || verdict.cv.p < options.alpha;
        verdict.why = Format("%.0f-fold cross-validated RMS ", options.decision_folds) +
                      Format("%.4f -> %.4f", verdict.cv.rms_before * shown, verdict.cv.rms_after * shown) +
                      unit + Format(", t = %.2f, p = %.2g", verdict.cv.z, verdict.cv.p);
        *cv_other = std::move(cv).value();
        return verdict;
      }
      verdict.why = "cross-validation failed (" + cv.message() + "), ";
    }
    if (holds_out) {
      verdict.worse = holdout_test.worse || holdout_test.p < options.alpha;
      verdict.why += Format("held-out z = %.2f, p = %.2g", holdout_test.z, holdout_test.p);
    }
    return verdict;
  };
  // The effects in the model, as added: the answer, the candidate and the
  // values its parameters had before (restored when it is dropped).
  struct AddedEffect {
    std::string answer;
    Candidate candidate;
    std::vector<double> previous;
  };
  std::vector<AddedEffect> in_model;
  std::set<std::string> excluded;  // candidates whose refit failed, or dropped
  report.stop_reason = "iteration limit reached";
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    StatusOr<CandidateScores> scored = observations.Score(model);
    if (!scored.ok()) return scored.status();
    DiscoveryIteration step;
    step.index = iteration;
    step.classes = observations.Timed("classes", [&] { return ClassifyCandidates(observations, &*scored); });
    step.sigma0 = scored->sigma0;
    step.rms_fit = observations.FitRms(*current);
    step.rms_holdout = holdout_rms;
    step.candidates = scored->candidates;
    for (const CandidateResult& c : step.candidates) {
      if (!c.test.identifiable() && iteration == 0) report.unidentifiable.push_back(c.candidate.name);
    }
    // Eligible named candidates, best first.
    std::vector<const CandidateResult*> eligible;
    for (const CandidateResult& c : step.candidates) {
      if (c.candidate.generic || !c.test.identifiable() || excluded.count(c.candidate.name)) continue;
      if (c.p_holm < options.alpha && c.test.separability >= options.min_separability && c.in_range) {
        eligible.push_back(&c);
      }
    }
    std::sort(eligible.begin(), eligible.end(),
              [](const CandidateResult* a, const CandidateResult* b) { return Stronger(*a, *b); });
    // The strongest generic structure of this iteration (significant after Holm).
    const CandidateResult* strongest = nullptr;
    for (const CandidateResult& g : step.candidates) {
      if (!g.candidate.generic || !g.test.identifiable() || g.p_holm >= options.alpha) continue;
      if (strongest == nullptr || Stronger(g, *strongest)) strongest = &g;
    }
    // A candidate that leaves structure along its own variable does not
    // win, but another candidate of the same variable (a wider basis: the
    // gravity span of a joint's elasticity beside its point-mass proxy) may;
    // the variable is unexplained only when the iteration ends without a
    // winner, so that an entry never stands for structure a named effect
    // explains later.
    const CandidateResult* winner = nullptr;
    std::map<std::string, UnexplainedStructure> left_by_candidates;  // by variable
    for (const CandidateResult* c : eligible) {
      // Does it explain the structure along its own variable?
      const CandidateResult* generic = nullptr;
      for (const CandidateResult& g : step.candidates) {
        if (g.candidate.generic && g.candidate.variable == c->candidate.variable) generic = &g;
      }
      double F = 0.0, share = 0.0;
      if (generic != nullptr && generic->test.identifiable()) {
        const double p = IncrementP(*scored, *c, *generic, &F, &share);
        // Refused only when the structure it leaves is most of it: with
        // several effects at once every variable holds some of the others'
        // (item 2: name what explains most, test the rest afterwards).
        if (p < options.alpha && share < kExplainsMost) {
          if (!left_by_candidates.count(c->candidate.variable)) {
            left_by_candidates[c->candidate.variable] = {
                "unexplained." + c->candidate.variable, iteration, generic->test.T, generic->p_holm,
                c->candidate.name + " is significant but leaves structure along " +
                    c->candidate.variable + Format(" (increment F = %.1f, p = %.2g)", F, p)};
          }
          say("  " + c->candidate.name + " does not explain the structure along " +
              c->candidate.variable + Format(" (increment F = %.1f, p = %.2g)", F, p));
          continue;
        }
      }
      // And the strongest structure of any variable? If not, another candidate
      // (or unexplained.<that variable>) comes first; this one may come later.
      if (strongest != nullptr && strongest != generic &&
          IncrementP(*scored, *c, *strongest, &F, &share) < options.alpha && share < kExplainsMost) {
        continue;
      }
      winner = c;
      break;
    }
    if (winner == nullptr) {
      // Structure without a name: along the variables whose candidates leave
      // some, and generic structure no candidate was tried on.
      for (const auto& [variable, entry] : left_by_candidates) {
        report.unexplained.push_back(entry);
        say("  " + entry.name + ": " + entry.reason);
      }
      for (const CandidateResult& g : step.candidates) {
        if (!g.candidate.generic || g.p_holm >= options.alpha) continue;
        if (left_by_candidates.count(g.candidate.variable)) continue;
        report.unexplained.push_back({g.candidate.name, iteration, g.test.T, g.p_holm,
                                      "significant structure that no named effect explains"});
        say("  " + g.candidate.name + Format(": T = %.1f, p_holm = %.2g", g.test.T, g.p_holm));
      }
      step.decision = "no named candidate is significant, separable and in range";
      report.stop_reason = "no named candidate significant after Holm correction";
      report.iterations.push_back(std::move(step));
      break;
    }
    // Add it and refit: the directions the model leaves identifiable (the
    // score test's q), the others fixed as a datum, so that the refit is as
    // regular as the test that chose it.
    Candidate to_add = winner->candidate;
    std::string datum;
    if (winner->test.q < static_cast<int>(to_add.parameters.size())) {
      to_add.parameters = IdentifiableSubset(*scored->tester, to_add.parameters);
      for (const std::string& name : winner->candidate.parameters) {
        if (std::find(to_add.parameters.begin(), to_add.parameters.end(), name) == to_add.parameters.end()) {
          datum += (datum.empty() ? "" : ", ") + name;
        }
      }
      say("  " + winner->candidate.name + ": " + datum +
          " kept fixed (datum: not identifiable beside the model's parameters)");
    }
    ModelUnderTest extended = model;
    Status extend = observations.Extend(to_add, &extended);
    if (!extend.ok()) return extend;
    StatusOr<CalibrationResult> refit = observations.Fit(extended);
    step.winner = winner->candidate.name;
    if (!refit.ok()) {
      step.decision = "refit with " + winner->candidate.name + " failed: " + refit.message();
      say("  " + step.decision);
      excluded.insert(winner->candidate.name);
      report.iterations.push_back(std::move(step));
      continue;
    }
    extended.state = refit->state;
    StatusOr<Eigen::VectorXd> residuals_after = observations.HoldoutResiduals(extended);
    if (!residuals_after.ok()) return residuals_after.status();
    const HoldoutComparison holdout_test =
        CompareHoldout(*holdout_residuals, *residuals_after, refit->sigma0, rows_per_point);
    const double after = holdout_test.rms_after;
    for (const std::string& name : to_add.parameters) {
      const ParameterEstimate* estimate = FindEstimate(*refit, name);
      if (estimate == nullptr) continue;
      step.added.push_back({name, estimate->value, estimate->std, estimate->T, estimate->significant});
    }
    step.datum = datum;
    const double omega_before = current->sigma0 * current->sigma0 * current->redundancy;
    step.refit_drop = omega_before - refit->sigma0 * refit->sigma0 * refit->redundancy;
    step.rms_fit_after = observations.FitRms(*refit);
    step.rms_holdout_after = after;
    step.sigma0_after = refit->sigma0;
    say(Format("iteration %.0f: ", iteration + 1) + winner->candidate.name +
        Format(" T = %.1f, p_holm = %.2g, separability %.2f", winner->test.T, winner->p_holm,
               winner->test.separability) +
        Format("; held-out RMS %.4f -> %.4f", holdout_rms * shown, after * shown) + unit);
    step.holdout_z = holdout_test.z;
    step.holdout_p = holdout_test.p;
    // Refused only when the extended model predicts worse beyond the noise
    // (one-sided test at alpha, docs "The loop"): cross-validated, else held out.
    std::vector<Eigen::VectorXd> cv_after;
    const Verdict verdict = judge(extended, holdout_test, &cv_after);
    step.cross_validated = verdict.cross_validated;
    if (verdict.cross_validated) {
      step.cv_rms_before = verdict.cv.rms_before;
      step.cv_rms_after = verdict.cv.rms_after;
      step.cv_t = verdict.cv.z;
      step.cv_p = verdict.cv.p;
    }
    if (!verdict.why.empty()) say("  " + verdict.why);
    if (verdict.worse) {
      step.decision = "not added: the prediction got worse (" + verdict.why + ")";
      report.stop_reason = verdict.cross_validated ? "cross-validated prediction stopped improving"
                                                   : "held-out RMS stopped improving";
      report.iterations.push_back(std::move(step));
      break;
    }
    // Honest names: a winner whose class holds members that fit these data
    // as well is reported as the class; the model carries the winner's
    // parameters.
    std::string answer = winner->candidate.name;
    double closest = 0.0;
    if (winner->equivalence_class >= 0) {
      const EquivalenceClass& cls = step.classes[static_cast<size_t>(winner->equivalence_class)];
      for (const CandidateResult& mate : step.candidates) {
        if (&mate == winner || mate.equivalence_class != winner->equivalence_class) continue;
        // The mate belongs to the answer when these data cannot prefer the
        // winner to it: the winner adds nothing significant on top of the
        // mate (IncrementP at alpha), or the mate's span holds all but a
        // sliver of what the winner fits (fitted-signature correlation above
        // kAnswerCorrelation: a real lens is neither member's exact form, and
        // which one wins by a significant sliver says nothing of the
        // physics). Not enough: some combination of one like some of the
        // other (the class), or a member only through a third. A joint's
        // point-mass elasticity that fits 0.95 of what its gravity span fits
        // is no answer when the rest is significant.
        double F = 0.0;
        const double rho = scored->tester->FittedSignatureCorrelation(winner->candidate.parameters,
                                                                      mate.candidate.parameters);
        if (rho < kAnswerCorrelation && IncrementP(*scored, mate, *winner, &F) < options.alpha) continue;
        answer += kClassMemberSeparator + mate.candidate.name;
        closest = std::max(closest, rho);
      }
      if (answer != winner->candidate.name) {
        say("  " + answer + ": not separable with these data" +
            Format(" (fitted-signature correlation up to %.4f); fitted as ", closest) +
            winner->candidate.name + "; would be separated by " + cls.separated_by);
      }
    }
    step.decision = "added " + answer;
    if (!datum.empty()) step.decision += " (" + datum + " fixed: datum)";
    AddedEffect effect{answer, to_add, {}};
    for (const std::string& name : to_add.parameters) {
      const StatusOr<double> value = GetNamedValue(name, model.state);
      effect.previous.push_back(value.ok() ? *value : 0.0);
    }
    in_model.push_back(std::move(effect));
    model = extended;
    current = std::move(refit);
    holdout_rms = after;
    holdout_residuals = std::move(residuals_after);
    if (verdict.cross_validated) cv_current = std::move(cv_after);
    // The backward step: an earlier effect whose parameters the extended
    // model no longer finds significant (Gruen), and without which it
    // predicts no worse, is dropped; then the others are checked again.
    for (bool dropped_one = true; dropped_one;) {
      dropped_one = false;
      for (size_t e = 0; e + 1 < in_model.size() && !dropped_one; ++e) {
        const AddedEffect& earlier = in_model[e];
        bool significant = false;
        for (const std::string& name : earlier.candidate.parameters) {
          const ParameterEstimate* estimate = FindEstimate(*current, name);
          significant |= estimate != nullptr && estimate->significant;
        }
        if (significant) continue;
        ModelUnderTest reduced = model;
        for (size_t k = 0; k < earlier.candidate.parameters.size(); ++k) {
          const std::string& name = earlier.candidate.parameters[k];
          reduced.estimated.erase(std::remove(reduced.estimated.begin(), reduced.estimated.end(), name),
                                  reduced.estimated.end());
          if (!SetNamedValue(name, earlier.previous[k], &reduced.state).ok()) significant = true;
        }
        if (significant) continue;
        StatusOr<CalibrationResult> reduced_fit = observations.Fit(reduced);
        if (!reduced_fit.ok()) continue;
        reduced.state = reduced_fit->state;
        StatusOr<Eigen::VectorXd> reduced_holdout = observations.HoldoutResiduals(reduced);
        if (!reduced_holdout.ok()) return reduced_holdout.status();
        const HoldoutComparison reduced_test =
            CompareHoldout(*holdout_residuals, *reduced_holdout, reduced_fit->sigma0, rows_per_point);
        std::vector<Eigen::VectorXd> cv_reduced;
        const Verdict without = judge(reduced, reduced_test, &cv_reduced);
        if (without.worse) continue;
        const std::string reason = "made redundant by " + answer + " (Gruen's test no longer significant; " +
                                   (without.why.empty() ? std::string("no held-out captures") : without.why) + ")";
        say("  dropped " + earlier.answer + ": " + reason);
        report.dropped.push_back({earlier.answer, reason});
        step.dropped.push_back(earlier.answer);
        excluded.insert(earlier.candidate.name);
        in_model.erase(in_model.begin() + static_cast<std::ptrdiff_t>(e));
        model = reduced;
        current = std::move(reduced_fit);
        holdout_rms = reduced_test.rms_after;
        holdout_residuals = std::move(reduced_holdout);
        if (without.cross_validated) cv_current = std::move(cv_reduced);
        dropped_one = true;
      }
    }
    if (!step.dropped.empty()) {
      step.decision += "; dropped";
      for (const std::string& name : step.dropped) step.decision += " " + name;
    }
    report.iterations.push_back(std::move(step));
  }
  for (const AddedEffect& effect : in_model) report.named.push_back(effect.answer);
  // The other way: insignificant parameters proposed for fixing.
  if (options.propose_fixing) {
    std::vector<const ParameterEstimate*> weak;
    for (const ParameterEstimate& p : current->parameters) {
      if (p.estimated && !p.significant && FixableAtZero(p.name, current->state, observations.Sensor())) {
        weak.push_back(&p);
      }
    }
    std::sort(weak.begin(), weak.end(),
              [](const ParameterEstimate* a, const ParameterEstimate* b) { return a->T < b->T; });
    if (weak.size() > static_cast<size_t>(options.max_fix_trials)) weak.resize(options.max_fix_trials);
    for (const ParameterEstimate* p : weak) {
      ModelUnderTest fixed = model;
      fixed.estimated.erase(std::find(fixed.estimated.begin(), fixed.estimated.end(), p->name));
      if (!SetNamedValue(p->name, 0.0, &fixed.state).ok()) continue;
      StatusOr<CalibrationResult> refit = observations.Fit(fixed);
      if (!refit.ok()) continue;
      fixed.state = refit->state;
      StatusOr<Eigen::VectorXd> residuals = observations.HoldoutResiduals(fixed);
      if (!residuals.ok()) continue;
      const double rms = CompareHoldout(*residuals, *residuals, refit->sigma0, rows_per_point).rms_before;
      FixProposal proposal{p->name, p->T, rms, rms <= holdout_rms * (1.0 + options.fix_tolerance)};
      say("  fix " + p->name + Format(" (Gruen T = %.2f): held-out RMS %.4f", p->T, rms * shown) +
          unit + ", " + (proposal.proposed ? "proposed" : "kept"));
      report.fix_proposals.push_back(proposal);
    }
  }
  // Local structure the named effects leave (one entry per variable; a
  // generic basis's entry of the same variable gets where it is).
  for (UnexplainedStructure& local : observations.LocalStructure(model, *current, options.alpha)) {
    local.iteration = static_cast<int>(report.iterations.size());
    say("  " + local.name + ": " + local.reason);
    auto same = std::find_if(report.unexplained.begin(), report.unexplained.end(),
                             [&](const UnexplainedStructure& u) { return u.name == local.name; });
    if (same != report.unexplained.end()) {
      same->reason += "; " + local.reason;
    } else {
      report.unexplained.push_back(std::move(local));
    }
  }
  report.rms_fit_final = observations.FitRms(*current);
  report.diagnostics_final = observations.Diagnostics(model, *current);
  report.rms_holdout_final = holdout_rms;
  report.final_result = std::move(current).value();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  report.stage_times = observations.StageTimes();
  say(Format("stop: held-out RMS %.4f -> %.4f", report.rms_holdout_baseline * shown,
             report.rms_holdout_final * shown) +
      unit + Format(" in %.2f s; ", report.seconds) + report.stop_reason);
  std::vector<DiscoveryReport::StageTime> longest_first = report.stage_times;
  std::sort(longest_first.begin(), longest_first.end(),
            [](const auto& a, const auto& b) { return a.seconds > b.seconds; });
  std::string times;
  for (const DiscoveryReport::StageTime& t : longest_first) {
    times += (times.empty() ? "" : ", ") + t.stage + Format(" %.2f s (%.0f)", t.seconds, t.calls);
  }
  say("  time: " + times);
  return report;
}

bool SensorZeroMeansNoEffect(const SensorModel& sensor, const SystemState& state,
                             const std::string& component) {
  std::map<std::string, double> given;
  for (size_t i = 0; i < state.intrinsic_names.size() && i < state.intrinsics.size(); ++i) {
    if (state.intrinsic_names[i] != component) given[state.intrinsic_names[i]] = state.intrinsics[i];
  }
  std::vector<double> values;
  std::string error;
  if (!sensor.StartValues(given, &values, &error)) return false;
  const std::vector<ParameterInfo>& parameters = sensor.Parameters();
  for (size_t i = 0; i < parameters.size() && i < values.size(); ++i) {
    if (parameters[i].name == component) return values[i] == 0.0;
  }
  return false;
}

bool FixableAtZero(const std::string& name, const SystemState& state, const SensorModel* sensor) {
  ParameterName parsed;
  if (!ParseParameterName(name, &parsed)) return false;
  if (parsed.kind == "joint") return true;
  if (parsed.kind == "hand_eye" || parsed.kind == "world_base") return false;
  const bool interior = std::find(state.intrinsic_names.begin(), state.intrinsic_names.end(),
                                  parsed.component) != state.intrinsic_names.end();
  if (parsed.kind == "camera" && interior) {
    return sensor != nullptr && SensorZeroMeansNoEffect(*sensor, state, parsed.component);
  }
  return true;
}

}  // namespace robocal
