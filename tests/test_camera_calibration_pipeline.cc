// The one camera-calibration pipeline (camera_calibration.h): start values and
// defaults come from the plugins, fix/free from the dataset then the job, and
// every failure says where it stopped.
#include "robocal/camera_calibration.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "robocal/plugin_context.h"

namespace robocal {
namespace {

Dataset SimulatedDataset(std::uint64_t seed) {
  const Scenario scenario = LoadDefaultScenario().value();
  SimulationOptions options;
  options.seed = seed;
  options.poses = 10;
  return Simulate(scenario, options).value().dataset;
}

bool Estimated(const CalibrationResult& result, const std::string& name) {
  return std::find(result.estimated_names.begin(), result.estimated_names.end(), name) !=
         result.estimated_names.end();
}

TEST(CameraCalibrationPipeline, RunsTheDefaultCellWithThePluginsDefaults) {
  Dataset dataset = SimulatedDataset(3);
  PipelineStage stage = PipelineStage::kInput;
  const StatusOr<CameraCalibrationRun> run =
      RunCameraCalibration(&dataset, CameraCalibrationJob(), &stage);
  ASSERT_TRUE(run.ok()) << run.message();
  EXPECT_EQ(stage, PipelineStage::kDone);
  EXPECT_TRUE(run->result.converged);
  EXPECT_EQ(run->input.sensor, run->sensor.get());
  // The camera plugin keeps sy fixed; the parameter selection 18 offsets.
  EXPECT_FALSE(Estimated(run->result, "camera.sy"));
  EXPECT_TRUE(Estimated(run->result, "camera.kappa"));
  EXPECT_EQ(run->result.num_unknowns, 18 + 6 + 6 + 5);
  EXPECT_FALSE(run->bias.has_value());  // simulated points are projected centres
}

TEST(CameraCalibrationPipeline, FixFreeFromTheDatasetThenTheJob) {
  Dataset dataset = SimulatedDataset(4);
  dataset.options.fix = {"joint2.a", "camera.kappa", "camera.sx"};  // c, sx, sy: one is redundant
  dataset.options.free = {"camera.sy"};
  CameraCalibrationJob job;
  job.free = {"joint2.a"};  // the job overrides the dataset
  const StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&dataset, job);
  ASSERT_TRUE(run.ok()) << run.message();
  std::string names;
  for (const std::string& name : run->result.estimated_names) names += name + " ";
  EXPECT_TRUE(Estimated(run->result, "joint2.a")) << names;
  EXPECT_FALSE(Estimated(run->result, "camera.kappa"));
  EXPECT_TRUE(Estimated(run->result, "camera.sy"));
  EXPECT_FALSE(Estimated(run->result, "camera.sx"));
}

TEST(CameraCalibrationPipeline, BadInputStopsAtTheInputStageNamingTheField) {
  Dataset dataset = SimulatedDataset(5);
  dataset.path = "cell/dataset.json";
  {
    Dataset copy = dataset;
    copy.sensor.start.erase("c");
    PipelineStage stage = PipelineStage::kDone;
    const StatusOr<CameraCalibrationRun> run =
        RunCameraCalibration(&copy, CameraCalibrationJob(), &stage);
    ASSERT_FALSE(run.ok());
    EXPECT_EQ(stage, PipelineStage::kInput);
    EXPECT_EQ(run.message(),
              "cell/dataset.json: sensor.start.c: expected a start value (from the data sheet)");
  }
  {
    Dataset copy = dataset;
    copy.options.fix = {"camera.focal"};
    PipelineStage stage = PipelineStage::kDone;
    const StatusOr<CameraCalibrationRun> run =
        RunCameraCalibration(&copy, CameraCalibrationJob(), &stage);
    ASSERT_FALSE(run.ok());
    EXPECT_EQ(stage, PipelineStage::kInput);
    EXPECT_NE(run.message().find("cell/dataset.json: calibration.fix/free: unknown parameter "
                                 "\"camera.focal\""),
              std::string::npos)
        << run.message();
  }
  {
    CameraCalibrationJob job;
    job.fix = {"joint2.a"};
    job.free = {"joint2.a"};
    PipelineStage stage = PipelineStage::kDone;
    Dataset copy = dataset;
    const StatusOr<CameraCalibrationRun> run = RunCameraCalibration(&copy, job, &stage);
    ASSERT_FALSE(run.ok());
    EXPECT_EQ(stage, PipelineStage::kInput);
    EXPECT_NE(run.message().find("--fix/--free: parameter \"joint2.a\" is in both"),
              std::string::npos)
        << run.message();
  }
}

TEST(CameraCalibrationPipeline, TooFewPosesStopAtInitialisationOrAdjustment) {
  Dataset dataset = SimulatedDataset(6);
  dataset.stations[0].captures.resize(2);
  PipelineStage stage = PipelineStage::kDone;
  const StatusOr<CameraCalibrationRun> run =
      RunCameraCalibration(&dataset, CameraCalibrationJob(), &stage);
  ASSERT_FALSE(run.ok());
  EXPECT_TRUE(stage == PipelineStage::kInitialization || stage == PipelineStage::kAdjustment)
      << run.message();
}

}  // namespace
}  // namespace robocal
