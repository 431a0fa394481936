#include "robocal/degeneracy.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"
#include "robocal/calibration.h"

namespace robocal {
namespace {

TEST(Degeneracy, RegularMatrixIsInverted) {
  Eigen::MatrixXd A(4, 2);
  A << 1, 0, 0, 1e-3, 1, 1e-3, 2, 0;  // columns of very different scale
  const Eigen::MatrixXd N = A.transpose() * A;
  const NormalMatrixAnalysis analysis = AnalyseNormalMatrix(N, {"x", "y"});
  ASSERT_TRUE(analysis.undetermined.empty());
  EXPECT_LT((analysis.inverse * N - Eigen::Matrix2d::Identity()).norm(), 1e-12);
  EXPECT_GT(analysis.relative_min_eigenvalue, 0.1);  // scaling removes the unit mismatch
}

TEST(Degeneracy, NullSpaceIsNamed) {
  // Columns: a, b = 2 a (scaled), c independent. Null vector of the scaled
  // matrix: (1, -1, 0) / sqrt(2).
  Eigen::MatrixXd A(5, 3);
  A << 1, 2, 0, 2, 4, 1, 0, 0, 3, 1, 2, -1, 3, 6, 0;
  const NormalMatrixAnalysis analysis =
      AnalyseNormalMatrix(A.transpose() * A, {"joint2.theta", "hand_eye.gamma", "camera.c"});
  ASSERT_EQ(analysis.undetermined.size(), 1u);
  EXPECT_EQ(analysis.undetermined[0], "0.71*joint2.theta - 0.71*hand_eye.gamma");
  const Status status = DegeneracyError(analysis, kDefaultDegeneracyThreshold);
  EXPECT_NE(status.message().find("degenerate pose set: undetermined parameter combinations: "
                                  "0.71*joint2.theta - 0.71*hand_eye.gamma"),
            std::string::npos)
      << status.message();
}

TEST(Degeneracy, ParameterWithoutInfluenceIsNamed) {
  Eigen::MatrixXd N = Eigen::MatrixXd::Identity(3, 3);
  N(2, 2) = 0.0;
  const NormalMatrixAnalysis analysis = AnalyseNormalMatrix(N, {"a", "b", "joint6.d"});
  ASSERT_EQ(analysis.undetermined.size(), 1u);
  EXPECT_NE(analysis.undetermined[0].find("joint6.d"), std::string::npos);
}

TEST(Degeneracy, CombinationTextKeepsDominantTerms) {
  Eigen::VectorXd v(4);
  v << -0.05, 0.6, -0.8, 0.01;
  EXPECT_EQ(DescribeCombination(v, {"a", "b", "c", "d"}), "0.80*c - 0.60*b");
}

// Paper Section 5.5: camera centres on a sphere, optical axes through its
// centre (the plate centre). The adjustment must refuse it and name the
// combinations; random poses of the same cell are regular.
TEST(Degeneracy, SpherePoseSetIsReportedAsDegenerate) {
  testing::SceneOptions options;
  options.seed = 4;
  options.num_stations = 1;
  options.poses_per_station = 15;
  options.sphere = true;
  const testing::SyntheticScene scene = testing::MakeSyntheticScene(options);
  CalibrationProblemInput input;
  input.start = testing::PerturbedStart(scene, 0.002, 0.01, 9);
  input.estimated = scene.estimated;
  input.captures = scene.captures;
  input.control_points = scene.control_points;
  input.sensor = &scene.camera;
  const StatusOr<CalibrationResult> result = Calibrate(input, CalibrationOptions());
  ASSERT_FALSE(result.ok()) << "sigma0 " << result->sigma0;
  std::printf("%s\n", result.message().c_str());
  EXPECT_EQ(result.message().rfind("degenerate pose set: undetermined parameter combinations: ", 0),
            0u);
  EXPECT_NE(result.message().find('*'), std::string::npos);

  options.sphere = false;
  const testing::SyntheticScene random_scene = testing::MakeSyntheticScene(options);
  input.captures = random_scene.captures;
  input.start = testing::PerturbedStart(random_scene, 0.002, 0.01, 9);
  const StatusOr<CalibrationResult> regular = Calibrate(input, CalibrationOptions());
  EXPECT_TRUE(regular.ok()) << regular.message();
}

}  // namespace
}  // namespace robocal
