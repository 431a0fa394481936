// The one discovery loop (discovery_loop.h) on a linear observation kind,
// l = A x + e with e ~ N(0, sigma^2 I), where every fit is a closed-form
// least-squares solve written in this file: forward selection of several
// effects at once, the backward step that drops an effect a later one made
// redundant, the cross-validated decision, and the group comparison's null
// distribution over seeds.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "robocal/discovery_loop.h"
#include "robocal/f_distribution.h"
#include "robocal/pinhole_sensor.h"
#include "plugin_test_util.h"
#include "robocal/system_state.h"

namespace robocal {
namespace {

constexpr int kRowsPerGroup = 4;

// Twelve named values of a SystemState (hand_eye and world_base[0]) as the
// unknowns x; fit groups of kRowsPerGroup rows on two stations.
class LinearObservations final : public DiscoveryObservations {
 public:
  LinearObservations(Eigen::MatrixXd A_fit, Eigen::VectorXd l_fit, Eigen::MatrixXd A_holdout,
                     Eigen::VectorXd l_holdout, std::vector<Candidate> candidates)
      : A_fit_(std::move(A_fit)), l_fit_(std::move(l_fit)), A_holdout_(std::move(A_holdout)),
        l_holdout_(std::move(l_holdout)), candidates_(std::move(candidates)) {
    for (const NamedValue& value : FlattenState(EmptyState())) names_.push_back(value.name);
    names_.resize(12);
  }

  static SystemState EmptyState() {
    SystemState state;
    state.world_base = {Pose6d::Zero()};
    return state;
  }
  const std::vector<std::string>& names() const { return names_; }

  StatusOr<CalibrationResult> Fit(const ModelUnderTest& model) const override {
    return FitRows(model, std::vector<bool>(static_cast<size_t>(A_fit_.rows()), true));
  }

  StatusOr<CandidateScores> Score(const ModelUnderTest& model) const override {
    const std::vector<int> estimated = Indices(model.estimated);
    std::vector<int> other;
    for (int k = 0; k < 12; ++k) {
      if (std::find(estimated.begin(), estimated.end(), k) == estimated.end()) other.push_back(k);
    }
    const Eigen::MatrixXd A_x = Columns(A_fit_, estimated), A_o = Columns(A_fit_, other);
    const Eigen::VectorXd v = A_fit_ * Values(model.state) - l_fit_;
    Linearization lin;
    lin.N = A_x.transpose() * A_x;
    lin.g = A_x.transpose() * v;
    lin.weighted_square_sum = v.squaredNorm();
    lin.residuals = {v};
    lin.other = other;
    lin.N_xo = A_x.transpose() * A_o;
    lin.N_oo = A_o.transpose() * A_o;
    lin.g_o = A_o.transpose() * v;
    CandidateScores scores;
    scores.redundancy = static_cast<int>(A_fit_.rows()) - static_cast<int>(estimated.size());
    scores.tester = std::make_unique<ScoreTester>(lin, names_, scores.redundancy);
    scores.sigma0 = std::sqrt(scores.tester->Sigma0Squared());
    const std::set<std::string> in_model(model.estimated.begin(), model.estimated.end());
    for (const Candidate& candidate : candidates_) {
      if (in_model.count(candidate.parameters.front())) continue;
      CandidateResult result;
      result.candidate = candidate;
      result.test = scores.tester->Test(candidate.parameters);
      scores.candidates.push_back(std::move(result));
    }
    return scores;
  }

  StatusOr<Eigen::VectorXd> HoldoutResiduals(const ModelUnderTest& model) const override {
    return Eigen::VectorXd(A_holdout_ * Values(model.state) - l_holdout_);
  }

  Status Extend(const Candidate& candidate, ModelUnderTest* model) const override {
    for (const std::string& name : candidate.parameters) model->estimated.push_back(name);
    std::vector<std::string> ordered;
    for (const std::string& name : names_) {
      if (std::count(model->estimated.begin(), model->estimated.end(), name)) ordered.push_back(name);
    }
    model->estimated = ordered;
    return Status::Ok();
  }

  std::string SeparatedBy(const Candidate&, const Candidate&) const override { return "more rows"; }
  double FitRms(const CalibrationResult& result) const override { return result.rms_px; }
  int RowsPerPoint() const override { return 1; }
  std::string Unit() const override { return "u"; }
  bool HandEyeOnly() const override { return false; }

  std::vector<int> FitGroupStations() const override {
    std::vector<int> stations;
    for (int g = 0; g < A_fit_.rows() / kRowsPerGroup; ++g) stations.push_back(g % 2);
    return stations;
  }

  StatusOr<CalibrationResult> FitLeavingOut(const ModelUnderTest& model,
                                            const std::vector<bool>& left_out) const override {
    std::vector<bool> rows(static_cast<size_t>(A_fit_.rows()));
    for (size_t i = 0; i < rows.size(); ++i) rows[i] = !left_out[i / kRowsPerGroup];
    return FitRows(model, rows);
  }

  StatusOr<std::vector<Eigen::VectorXd>> PredictFitGroups(
      const ModelUnderTest& model, const std::vector<bool>& selected) const override {
    const Eigen::VectorXd v = A_fit_ * Values(model.state) - l_fit_;
    std::vector<Eigen::VectorXd> groups(selected.size());
    for (size_t g = 0; g < selected.size(); ++g) {
      if (selected[g]) groups[g] = v.segment(static_cast<int>(g) * kRowsPerGroup, kRowsPerGroup);
    }
    return groups;
  }

 private:
  std::vector<int> Indices(const std::vector<std::string>& names) const {
    std::vector<int> indices;
    for (int k = 0; k < 12; ++k) {
      if (std::count(names.begin(), names.end(), names_[k])) indices.push_back(k);
    }
    return indices;
  }
  static Eigen::MatrixXd Columns(const Eigen::MatrixXd& A, const std::vector<int>& columns) {
    Eigen::MatrixXd out(A.rows(), static_cast<int>(columns.size()));
    for (size_t c = 0; c < columns.size(); ++c) out.col(static_cast<int>(c)) = A.col(columns[c]);
    return out;
  }
  Eigen::VectorXd Values(const SystemState& state) const {
    Eigen::VectorXd x(12);
    for (int k = 0; k < 12; ++k) x(k) = GetNamedValue(names_[k], state).value();
    return x;
  }

  // Least squares over the rows with use[i], the estimated values free and
  // the others fixed at model.state; Gruen's test of each estimate.
  StatusOr<CalibrationResult> FitRows(const ModelUnderTest& model, const std::vector<bool>& use) const {
    const std::vector<int> estimated = Indices(model.estimated);
    int n = 0;
    for (bool u : use) n += u ? 1 : 0;
    Eigen::MatrixXd A(n, static_cast<int>(estimated.size()));
    Eigen::VectorXd y(n);
    const Eigen::VectorXd x0 = Values(model.state);
    Eigen::VectorXd fixed_part = A_fit_ * x0;
    for (int k : estimated) fixed_part -= A_fit_.col(k) * x0(k);
    for (int i = 0, row = 0; i < A_fit_.rows(); ++i) {
      if (!use[static_cast<size_t>(i)]) continue;
      for (size_t c = 0; c < estimated.size(); ++c) A(row, static_cast<int>(c)) = A_fit_(i, estimated[c]);
      y(row++) = l_fit_(i) - fixed_part(i);
    }
    const Eigen::MatrixXd N = A.transpose() * A;
    const Eigen::VectorXd x = N.ldlt().solve(A.transpose() * y);
    CalibrationResult result;
    result.state = model.state;
    for (size_t c = 0; c < estimated.size(); ++c) {
      if (!SetNamedValue(names_[estimated[c]], x(static_cast<int>(c)), &result.state).ok()) {
        return Status::Error("cannot set " + names_[estimated[c]]);
      }
    }
    result.redundancy = n - static_cast<int>(estimated.size());
    const double square_sum = (A * x - y).squaredNorm();
    result.sigma0 = std::sqrt(square_sum / result.redundancy);
    result.rms_px = std::sqrt(square_sum / n);
    const Eigen::MatrixXd covariance = result.sigma0 * result.sigma0 * N.inverse();
    const double threshold = FDistributionQuantile(0.99, 1, result.redundancy);
    for (int k = 0; k < 12; ++k) {
      ParameterEstimate estimate;
      estimate.name = names_[k];
      estimate.value = GetNamedValue(names_[k], result.state).value();
      const auto at = std::find(estimated.begin(), estimated.end(), k);
      if (at != estimated.end()) {
        const int c = static_cast<int>(at - estimated.begin());
        estimate.estimated = true;
        estimate.std = std::sqrt(covariance(c, c));
        estimate.T = estimate.value * estimate.value / covariance(c, c);
        estimate.significant = estimate.T > threshold;
      }
      result.parameters.push_back(estimate);
      if (estimate.estimated) result.estimated_names.push_back(estimate.name);
    }
    return result;
  }

  Eigen::MatrixXd A_fit_;
  Eigen::VectorXd l_fit_;
  Eigen::MatrixXd A_holdout_;
  Eigen::VectorXd l_holdout_;
  std::vector<Candidate> candidates_;
  std::vector<std::string> names_;
};

// A cell of `groups` fit groups and a quarter as many held out: columns 0, 1
// always estimated; x_true as given; candidate k frees column k (k >= 2).
struct LinearCell {
  std::unique_ptr<LinearObservations> observations;
  ModelUnderTest baseline;
};

LinearCell MakeCell(std::uint64_t seed, int groups, const Eigen::VectorXd& x_true,
                    const std::vector<std::pair<int, Eigen::VectorXd>>& replaced_columns = {}) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto draw = [&](int rows) {
    Eigen::MatrixXd A(rows, 12);
    for (int i = 0; i < rows; ++i) {
      for (int k = 0; k < 12; ++k) A(i, k) = normal(random);
    }
    return A;
  };
  const int fit_rows = groups * kRowsPerGroup, holdout_rows = groups;
  Eigen::MatrixXd A_fit = draw(fit_rows), A_holdout = draw(holdout_rows);
  for (const auto& [column, make] : replaced_columns) {
    // Column `column` = make(0) * col(make(1)) + make(2) * col(make(3)) + make(4) * fresh noise.
    for (Eigen::MatrixXd* A : {&A_fit, &A_holdout}) {
      Eigen::VectorXd fresh(A->rows());
      for (int i = 0; i < A->rows(); ++i) fresh(i) = normal(random);
      A->col(column) = make(0) * A->col(static_cast<int>(make(1))) +
                       make(2) * A->col(static_cast<int>(make(3))) + make(4) * fresh;
    }
  }
  const auto observe = [&](const Eigen::MatrixXd& A) {
    Eigen::VectorXd l = A * x_true;
    for (int i = 0; i < l.size(); ++i) l(i) += normal(random);
    return l;
  };
  const Eigen::VectorXd l_fit = observe(A_fit), l_holdout = observe(A_holdout);
  LinearCell cell;
  std::vector<Candidate> candidates;
  const SystemState state = LinearObservations::EmptyState();
  std::vector<std::string> names;
  for (const NamedValue& value : FlattenState(state)) names.push_back(value.name);
  for (int k = 2; k < 12; ++k) {
    candidates.push_back({"c" + std::to_string(k), "", {names[static_cast<size_t>(k)]}, "v", false, ""});
  }
  cell.observations = std::make_unique<LinearObservations>(A_fit, l_fit, A_holdout, l_holdout, candidates);
  cell.baseline.state = state;
  cell.baseline.estimated = {names[0], names[1]};
  return cell;
}

TEST(DiscoveryLoop, NamesTwoAndThreeSimultaneousEffects) {
  // 60 groups (240 rows), sigma 1: effects of 0.45 on columns 3, 7 (and 9)
  // give lambda = 0.45^2 * 240 = 49 each. All named, nothing else, in at
  // least 90 % of 40 seeds per case.
  for (const std::vector<int>& truth : {std::vector<int>{3, 7}, std::vector<int>{3, 7, 9}}) {
    int all_named = 0, extra = 0;
    const int seeds = 40;
    for (int seed = 0; seed < seeds; ++seed) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
      x(0) = 1.0;
      x(1) = -2.0;
      for (int k : truth) x(k) = 0.45;
      LinearCell cell = MakeCell(100 + seed, 60, x);
      DiscoveryLoopOptions options;
      options.propose_fixing = false;
      StatusOr<DiscoveryReport> report = RunDiscoveryLoop(*cell.observations, cell.baseline, options);
      ASSERT_TRUE(report.ok()) << report.message();
      EXPECT_EQ(report->decision_folds, 5);
      std::set<std::string> named(report->named.begin(), report->named.end());
      int right = 0;
      for (int k : truth) right += named.count("c" + std::to_string(k)) ? 1 : 0;
      all_named += right == static_cast<int>(truth.size()) ? 1 : 0;
      extra += static_cast<int>(named.size()) - right;
    }
    std::printf("%zu effects: all named in %d of %d seeds, %d extra names\n", truth.size(), all_named,
                seeds, extra);
    EXPECT_GE(all_named, 36);
    EXPECT_LE(extra, 4);
  }
}

TEST(DiscoveryLoop, BackwardStepDropsAnEffectThatLaterOnesMadeRedundant) {
  // Column 11 = col 3 + col 7 + 0.8 * noise: it looks most like the truth
  // x3 = x7 = 1.2 (correlation 0.87 against 0.71 for c3 or c7 alone) and is
  // added first; what it leaves (lambda about 170) brings in c3 and c7, and
  // once both are in, its own value
  // is 0 and the backward step drops it. Over 30 seeds: the final names are
  // exactly {c3, c7} with c11 dropped in at least 90 %.
  int exact = 0, first_was_mix = 0;
  const int seeds = 30;
  for (int seed = 0; seed < seeds; ++seed) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
    x(3) = 1.2;
    x(7) = 1.2;
    Eigen::VectorXd mix(5);
    mix << 1.0, 3, 1.0, 7, 0.8;
    LinearCell cell = MakeCell(500 + seed, 60, x, {{11, mix}});
    DiscoveryLoopOptions options;
    options.propose_fixing = false;
    StatusOr<DiscoveryReport> report = RunDiscoveryLoop(*cell.observations, cell.baseline, options);
    ASSERT_TRUE(report.ok()) << report.message();
    const std::set<std::string> named(report->named.begin(), report->named.end());
    first_was_mix += !report->iterations.empty() && report->iterations[0].winner == "c11" ? 1 : 0;
    const bool dropped_mix = std::any_of(report->dropped.begin(), report->dropped.end(),
                                         [](const auto& d) { return d.first == "c11"; });
    exact += named == std::set<std::string>{"c3", "c7"} && dropped_mix ? 1 : 0;
  }
  std::printf("c11 added first in %d of %d seeds; final {c3, c7} with c11 dropped in %d\n",
              first_was_mix, seeds, exact);
  EXPECT_GE(first_was_mix, 27);
  EXPECT_GE(exact, 27);
}

TEST(DiscoveryLoop, NullDataNamesNothingAndDecisionsAreCrossValidated) {
  // No effect: at most 2 of 60 seeds name anything (Holm at 1 %).
  int false_names = 0;
  for (int seed = 0; seed < 60; ++seed) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
    LinearCell cell = MakeCell(900 + seed, 40, x);
    DiscoveryLoopOptions options;
    options.propose_fixing = false;
    StatusOr<DiscoveryReport> report = RunDiscoveryLoop(*cell.observations, cell.baseline, options);
    ASSERT_TRUE(report.ok()) << report.message();
    false_names += report->named.empty() ? 0 : 1;
  }
  std::printf("null: a name in %d of 60 seeds\n", false_names);
  EXPECT_LE(false_names, 2);
  // One effect: the deciding test is the cross-validated one, and it says
  // the prediction improved.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
  x(5) = 0.5;
  LinearCell cell = MakeCell(77, 40, x);
  DiscoveryLoopOptions options;
  options.propose_fixing = false;
  StatusOr<DiscoveryReport> report = RunDiscoveryLoop(*cell.observations, cell.baseline, options);
  ASSERT_TRUE(report.ok());
  ASSERT_FALSE(report->iterations.empty());
  const DiscoveryIteration& first = report->iterations.front();
  EXPECT_EQ(first.winner, "c5");
  EXPECT_TRUE(first.cross_validated);
  EXPECT_LT(first.cv_rms_after, first.cv_rms_before);
  EXPECT_LT(first.cv_t, -2.0);
  // With decision_folds = 0 the held-out split decides.
  options.decision_folds = 0;
  report = RunDiscoveryLoop(*cell.observations, cell.baseline, options);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->decision_folds, 0);
  EXPECT_FALSE(report->iterations.front().cross_validated);
}

TEST(DiscoveryLoop, GroupComparisonIsUniformUnderTheNullAndSeesARealGain) {
  // before_j, after_j: the same noise draw plus a symmetric change of equal
  // expected square sum; p over 2000 draws is uniform (5 % below 0.05).
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  int below = 0;
  const int draws = 2000;
  for (int d = 0; d < draws; ++d) {
    std::vector<Eigen::VectorXd> before(30), after(30);
    for (size_t j = 0; j < before.size(); ++j) {
      before[j] = Eigen::VectorXd(4);
      after[j] = Eigen::VectorXd(4);
      for (int i = 0; i < 4; ++i) {
        before[j](i) = normal(random);
        after[j](i) = normal(random);
      }
    }
    below += CompareGroupPredictions(before, after, 1).p < 0.05 ? 1 : 0;
  }
  const double rate = static_cast<double>(below) / draws;
  std::printf("null: p < 0.05 in %.3f of %d draws\n", rate, draws);
  EXPECT_NEAR(rate, 0.05, 0.015);
  // A model that removes a signal of 1 per row predicts better: t << 0.
  std::vector<Eigen::VectorXd> before(30), after(30);
  for (size_t j = 0; j < before.size(); ++j) {
    after[j] = Eigen::VectorXd(4);
    for (int i = 0; i < 4; ++i) after[j](i) = normal(random);
    before[j] = after[j] + Eigen::VectorXd::Ones(4);
  }
  const HoldoutComparison gain = CompareGroupPredictions(before, after, 1);
  EXPECT_LT(gain.z, -5.0);
  EXPECT_GT(gain.p, 0.999);
  EXPECT_FALSE(gain.worse);
}

// The fixing proposals ask the sensor which of its parameters are 0 for "no
// effect" (its own start value), so no list of distortion names is kept in
// discovery: every model of the camera plugin, and any other sensor, is right.
TEST(FixProposals, TheSensorSaysWhichInteriorParametersMayBeFixedAtZero) {
  for (const std::string model : {"division", "polynomial"}) {
    SCOPED_TRACE(model);
    std::string error;
    const std::unique_ptr<ProjectiveSensor> camera = testing::CreateBuiltSensor(
        "camera", R"({"distortion": ")" + model + R"(", "image_size_px": [1280, 1024]})", &error);
    ASSERT_NE(camera, nullptr) << error;
    SystemState state;
    for (const ParameterInfo& parameter : camera->Parameters()) {
      state.intrinsic_names.push_back(parameter.name);
      state.intrinsics.push_back(parameter.name == "c" ? 8e-3 : parameter.name == "sx" ? 5.2e-6
                                 : parameter.name == "sy" ? 5.2e-6 : parameter.name == "cx" ? 640.0
                                 : parameter.name == "cy" ? 512.0 : 1.0);
    }
    const std::set<std::string> distortion =
        model == "division" ? std::set<std::string>{"kappa"}
                            : std::set<std::string>{"K1", "K2", "K3", "P1", "P2"};
    for (const std::string& name : state.intrinsic_names) {
      EXPECT_EQ(FixableAtZero("camera." + name, state, camera.get()), distortion.count(name) == 1)
          << name;
      EXPECT_FALSE(FixableAtZero("camera." + name, state, nullptr)) << name;
    }
    EXPECT_TRUE(FixableAtZero("joint2.theta", state, camera.get()));
    EXPECT_TRUE(FixableAtZero("joint2.elastic.k", state, camera.get()));
    EXPECT_FALSE(FixableAtZero("hand_eye.tx", state, camera.get()));
    EXPECT_FALSE(FixableAtZero("world_base[0].alpha", state, camera.get()));
  }
  // A pinhole in pixel units has no parameter whose 0 means no effect.
  const PinholeSensor pinhole(640, 480);
  SystemState state;
  state.intrinsic_names = {"f", "cx", "cy"};
  state.intrinsics = {500.0, 320.0, 240.0};
  for (const std::string& name : state.intrinsic_names) {
    EXPECT_FALSE(FixableAtZero("camera." + name, state, &pinhole)) << name;
  }
}

}  // namespace
}  // namespace robocal
