// Gross errors in metrology datasets (metrology_gross_errors.h): swapped
// joint readings and a reflector that was not where the tracker aimed are
// found and named, and the estimate is then that of the clean captures; a
// clean cell loses nothing; a tracker declared ten times too precise gets a
// sigma_0 warning rather than every capture rejected.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "metrology_gross_errors.h"
#include "metrology_test_util.h"

namespace robocal::metrology {
namespace {

MetrologySimulation Simulate(const std::string& scenario_name, std::uint64_t seed,
                             double noise_factor = 1.0) {
  MetrologySimulationOptions options;
  options.seed = seed;
  options.noise_factor = noise_factor;
  StatusOr<MetrologySimulation> simulation =
      SimulateMetrology(testing::ShippedScenario(scenario_name), options);
  EXPECT_TRUE(simulation.ok()) << simulation.status().message();
  return simulation.ok() ? *simulation : MetrologySimulation{};
}

StatusOr<MetrologyCalibration> Calibrate(const MetrologyDataset& dataset, bool reject) {
  StatusOr<MetrologyProblemInput> input = MetrologyProblemOf(dataset, {}, {});
  if (!input.ok()) return input.status();
  OutlierRejectionOptions rejection;
  rejection.enabled = reject;
  return CalibrateMetrologyScreened(*input, AdjustmentOptions{}, rejection);
}

// max_k |x^_k - x~_k| / sigma_k over the estimated parameters, sigma_k that
// of `clean` (the fit of the captures without the gross errors; a fit's own
// sigma grows with its sigma_0^ and would hide how far it is off).
double WorstErrorInSigma(const CalibrationResult& result, const SystemState& truth,
                         const CalibrationResult& clean) {
  double worst = 0.0;
  for (const ParameterEstimate& p : result.parameters) {
    if (!p.estimated) continue;
    for (const ParameterEstimate& c : clean.parameters) {
      if (c.name != p.name || !(c.std > 0.0)) continue;
      worst = std::max(worst, std::abs(p.value - *GetNamedValue(p.name, truth)) / c.std);
    }
  }
  return worst;
}

std::set<std::string> RejectedLabels(const CalibrationResult& result) {
  std::set<std::string> labels;
  for (const RejectedCapture& capture : result.rejected_captures) labels.insert(capture.label);
  return labels;
}

void ExpectSwappedReadingsRejected(const std::string& scenario_name) {
  MetrologySimulation simulation = Simulate(scenario_name, 7);
  const StatusOr<MetrologyCalibration> clean = Calibrate(simulation.dataset, false);
  ASSERT_TRUE(clean.ok()) << clean.status().message();
  std::vector<MetrologyCapture>& captures = simulation.dataset.captures;
  ASSERT_GT(captures.size(), 12u);
  std::swap(captures[3].joints, captures[11].joints);
  const StatusOr<MetrologyCalibration> plain = Calibrate(simulation.dataset, false);
  const StatusOr<MetrologyCalibration> screened = Calibrate(simulation.dataset, true);
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  ASSERT_TRUE(screened.ok()) << screened.status().message();
  const double plain_worst = WorstErrorInSigma(plain->result, simulation.truth, clean->result);
  const double screened_worst = WorstErrorInSigma(screened->result, simulation.truth, clean->result);
  std::printf("[metrology] %s, joints of captures 3 and 11 swapped: worst error %.1f sigma without "
              "the test, %.2f sigma with it; sigma0 %.3g -> %.3g\n",
              scenario_name.c_str(), plain_worst, screened_worst, plain->result.sigma0,
              screened->result.sigma0);
  EXPECT_GT(plain_worst, 10.0) << "the swap must bend an unscreened fit";
  EXPECT_EQ(RejectedLabels(screened->result),
            (std::set<std::string>{captures[3].label, captures[11].label}));
  EXPECT_TRUE(screened->result.rejected_points.empty());
  EXPECT_LT(screened_worst, 4.5);
  EXPECT_LT(screened->result.sigma0, 1.3);
  // The figure's residuals cover every capture, the rejected ones marked.
  int marked = 0;
  for (const MetrologyResidual& r : screened->residuals) marked += r.rejected ? 1 : 0;
  EXPECT_EQ(marked, scenario_name == "metrology_6dof"
                        ? 2
                        : static_cast<int>(captures[3].reflectors.size() + captures[11].reflectors.size()));
  const std::string& first_note = screened->result.notes.front();
  EXPECT_NE(first_note.find("gross errors:"), std::string::npos) << first_note;
}

TEST(MetrologyGrossErrors, SwappedJointReadingsOfTrackerPointsAreRejectedByName) {
  ExpectSwappedReadingsRejected("metrology_tracker");
}

TEST(MetrologyGrossErrors, SwappedJointReadingsOfSixDofPosesAreRejectedByName) {
  ExpectSwappedReadingsRejected("metrology_6dof");
}

// One reflector of one capture 2 mm off (the beam caught another reflector,
// or a bumped nest): that reflector position alone is left out.
TEST(MetrologyGrossErrors, OneBadReflectorPositionIsLeftOutAlone) {
  MetrologySimulation simulation = Simulate("metrology_tracker", 8);
  MetrologyCapture& capture = simulation.dataset.captures[5];
  ASSERT_GE(capture.reflectors.size(), 2u);
  capture.p_w[0] += Eigen::Vector3d(0.0012, -0.0009, 0.0013);
  const StatusOr<MetrologyCalibration> screened = Calibrate(simulation.dataset, true);
  ASSERT_TRUE(screened.ok()) << screened.status().message();
  ASSERT_EQ(screened->result.rejected_points.size(), 1u);
  EXPECT_TRUE(screened->result.rejected_captures.empty());
  EXPECT_EQ(screened->result.rejected_points[0].capture, 5);
  EXPECT_EQ(screened->result.rejected_points[0].point_id, capture.reflectors[0]);
  const StatusOr<MetrologyCalibration> plain = Calibrate(simulation.dataset, false);
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  EXPECT_LT(WorstErrorInSigma(screened->result, simulation.truth, plain->result), 4.5);
  // InlierCaptures leaves that reflector out and keeps the capture's others.
  const std::vector<MetrologyCapture> inliers =
      InlierCaptures(simulation.dataset.captures, screened->result);
  ASSERT_EQ(inliers.size(), simulation.dataset.captures.size());
  EXPECT_EQ(inliers[5].reflectors.size(), capture.reflectors.size() - 1);
}

// Clean cells over 20 seeds per kind: nothing rejected (the test's level is
// alpha = 0.001 over all observations of a fit, so a false alarm in 40 fits
// has a probability of about 4 %; the seeds are fixed).
TEST(MetrologyGrossErrors, CleanCellsLoseNothing) {
  for (const std::string scenario : {"metrology_tracker", "metrology_6dof"}) {
    int rejected = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const MetrologySimulation simulation = Simulate(scenario, seed);
      const StatusOr<MetrologyCalibration> screened = Calibrate(simulation.dataset, true);
      ASSERT_TRUE(screened.ok()) << screened.status().message();
      rejected += static_cast<int>(screened->result.rejected_captures.size() +
                                   screened->result.rejected_points.size());
    }
    EXPECT_EQ(rejected, 0) << scenario;
  }
}

// The tracker's real noise ten times its stated sigma: Pope's test (sigma_0
// from the data) keeps every capture, and the sigma_0 warning says the
// stated precision is wrong.
TEST(MetrologyGrossErrors, AStatedSigmaTenTimesTooSmallWarnsInsteadOfRejecting) {
  const MetrologySimulation simulation = Simulate("metrology_tracker", 3, /*noise_factor=*/10.0);
  const StatusOr<MetrologyCalibration> screened = Calibrate(simulation.dataset, true);
  ASSERT_TRUE(screened.ok()) << screened.status().message();
  EXPECT_TRUE(screened->result.rejected_captures.empty());
  EXPECT_TRUE(screened->result.rejected_points.empty());
  EXPECT_NEAR(screened->result.sigma0, 10.0, 1.5);
  bool warned = false;
  for (const std::string& note : screened->result.notes) {
    warned = warned || note.find("significantly above the stated") != std::string::npos;
  }
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace robocal::metrology
