// The one calibration entry (run_calibration.h): it runs the camera pipeline
// for a camera as RunCameraCalibration does, records the job's fingerprint,
// hands the job's options to either kind the same way (issue 22 b: the
// sigma-step tolerance never reached the scan adjustment), and refuses a
// camera dataset with point clouds in one message.
#include "robocal/run_calibration.h"

#include <gtest/gtest.h>

#include "robocal/plugin_context.h"

namespace robocal {
namespace {

Dataset SimulatedCameraDataset(std::uint64_t seed) {
  SimulationOptions options;
  options.seed = seed;
  options.poses = 10;
  return Simulate(LoadDefaultScenario().value(), options).value().dataset;
}

TEST(RunCalibration, CameraDatasetRunsTheCameraPipelineWithTheJobsFingerprint) {
  Dataset dataset = SimulatedCameraDataset(7);
  Dataset copy = dataset;
  CalibrationJob job;
  job.fix = {"camera.kappa"};
  job.dataset_fingerprint = "fnv1a64:0123456789abcdef";
  PipelineStage stage = PipelineStage::kInput;
  const StatusOr<CalibrationRun> run = RunCalibration(&dataset, job, &stage);
  ASSERT_TRUE(run.ok()) << run.message();
  EXPECT_EQ(stage, PipelineStage::kDone);
  ASSERT_EQ(run->kind, SensorKind::kCamera);
  ASSERT_TRUE(run->camera.has_value());
  EXPECT_FALSE(run->scan.has_value());
  EXPECT_EQ(run->Result().dataset_fingerprint, job.dataset_fingerprint);
  EXPECT_EQ(run->NumAdjustedCaptures(), 10);

  const StatusOr<CameraCalibrationRun> direct = RunCameraCalibration(&copy, CameraJobOf(job));
  ASSERT_TRUE(direct.ok()) << direct.message();
  ASSERT_EQ(direct->result.parameters.size(), run->Result().parameters.size());
  for (size_t k = 0; k < direct->result.parameters.size(); ++k) {
    EXPECT_EQ(direct->result.parameters[k].value, run->Result().parameters[k].value)
        << direct->result.parameters[k].name;
    if (run->Result().parameters[k].name == "camera.kappa") {
      EXPECT_FALSE(run->Result().parameters[k].estimated) << "the job's --fix was dropped";
    }
  }
}

TEST(RunCalibration, TheJobsOptionsReachEveryKind) {
  CalibrationJob job;
  job.fix = {"joint2.beta"};
  job.free = {"camera.sy"};
  job.adjustment.sigma_step_tolerance = 0.25;
  job.adjustment.max_iterations = 17;
  job.camera.bias_correction = false;
  job.scan.global_scans_per_station = 4;
  const CameraCalibrationJob camera = CameraJobOf(job);
  const ScanCalibrationJob scan = ScanJobOf(job);
  for (const AdjustmentOptions* options : {&camera.options, &scan.options.adjustment}) {
    EXPECT_EQ(options->sigma_step_tolerance, 0.25);
    EXPECT_EQ(options->max_iterations, 17);
  }
  EXPECT_EQ(camera.fix, job.fix);
  EXPECT_EQ(scan.fix, job.fix);
  EXPECT_EQ(camera.free, job.free);
  EXPECT_EQ(scan.free, job.free);
  EXPECT_FALSE(camera.bias_correction);
  EXPECT_EQ(scan.global_scans_per_station, 4);
  // The scan pipeline's own default point selection is kept.
  EXPECT_EQ(scan.options.selection.rule, ScanPointRule::kGaussian);
}

TEST(RunCalibration, CameraDatasetWithPointCloudsIsRefusedInOneMessage) {
  Dataset dataset = SimulatedCameraDataset(8);
  dataset.path = "cell/dataset.json";
  dataset.stations[0].captures[0].source = ObservationSource::kCloud;
  dataset.stations[0].captures[0].cloud_file = "scan.ply";
  const StatusOr<SensorKind> kind = DatasetSensorKind(dataset);
  ASSERT_FALSE(kind.ok());
  EXPECT_NE(kind.message().find("cell/dataset.json: sensor: "), std::string::npos) << kind.message();
  EXPECT_NE(kind.message().find("is a camera, but the dataset has point-cloud captures"),
            std::string::npos)
      << kind.message();
  PipelineStage stage = PipelineStage::kDone;
  const StatusOr<CalibrationRun> run = RunCalibration(&dataset, CalibrationJob(), &stage);
  ASSERT_FALSE(run.ok());
  EXPECT_EQ(run.message(), kind.message());
  EXPECT_EQ(stage, PipelineStage::kInput);
}

}  // namespace
}  // namespace robocal
