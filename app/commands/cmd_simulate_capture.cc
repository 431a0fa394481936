// robocal simulate capture (docs/evaluation.md "Dry run"): what the TRUE cell
// of a simulation would record at the joint targets of an evaluation plan,
// i.e. the simulator playing the real robot for `robocal evaluate retarget |
// score`. For each target of the plan (q1 in stage "step4", q2 in stage
// "step7") the true camera pose is
//   T_s_w = T_s_t,S * FK_S(q)^-1 * T_b_w,S       (eq. 19 with the truth S)
// and the visible marks pi(T_s_w p_w, i_S) (+ optional Gaussian noise) are
// written as <out>/<image>.points.json (the format of `robocal detect`), or,
// with --images, rendered as <out>/<image>.png with the dataset's target.
#include <filesystem>
#include <iostream>
#include <random>

#include "cli_common.h"
#include "staged_folder.h"
#include "cmd_simulate_capture.h"
#include "evaluation_plan.h"
#include "robocal/image_observations.h"
#include "robocal/image_renderer.h"
#include "robocal/nominal_model.h"
#include "robocal/plugin_context.h"
#include "robocal/simulator.h"
#include "robocal/truth_io.h"

namespace robocal::cli {
namespace {

namespace fs = std::filesystem;

struct CaptureArguments {
  std::string truth;
  std::string dataset;
  std::string joints;
  std::string out;
  bool images = false;
  double noise_px = 0.0;
  std::uint64_t seed = 1;
};

void RunCapture(const CaptureArguments& arguments) {
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  const Dataset dataset = ValueOrThrow(LoadDataset(arguments.dataset), kExitBadInput);
  const EvaluationPlan plan = LoadEvaluationPlan(arguments.joints, dataset.robot);
  const std::unique_ptr<ProjectiveSensor> sensor = ValueOrThrow(DatasetCamera(dataset), kExitBadInput);
  const std::vector<ControlPoint> points = ValueOrThrow(DatasetControlPoints(dataset), kExitBadInput);
  const TruthInfo truth_info = ValueOrThrow(LoadTruth(arguments.truth), kExitBadInput);
  SystemState truth = StateLayoutFor(dataset, *sensor);
  ThrowIfError(ApplyNamedValues(truth_info.parameters, arguments.truth, &truth), kExitBadInput);
  std::unique_ptr<PointTarget> target;
  if (arguments.images) target = ValueOrThrow(CreateDatasetTarget(dataset), kExitBadInput);

  // Everything is computed before the first file is written.
  std::vector<std::pair<std::string, std::string>> text_files;  // path, content
  std::vector<std::pair<std::string, GrayImage>> image_files;
  PixelRayCache cache;
  const bool at_reference = plan.stage == "step7";
  for (size_t m = 0; m < plan.models.size(); ++m) {
    for (size_t j = 0; j < plan.models[m].targets.size(); ++j) {
      const PlanTarget& entry = plan.models[m].targets[j];
      if (at_reference && !entry.skipped.empty()) continue;
      const std::vector<double>& q = at_reference ? entry.joints_reference : entry.joints_start;
      if (static_cast<int>(q.size()) != truth.robot.NumJoints()) {
        throw CommandError(kExitBadInput, arguments.joints + ": models[" + std::to_string(m) +
                                              "].targets[" + std::to_string(j) + "]: expected " +
                                              std::to_string(truth.robot.NumJoints()) + " joints");
      }
      const Rigid3d T_s_w = SensorFromWorld(truth.T_s_t(), truth.T_b_t(q), truth.T_b_w(0));
      const std::string stem = (fs::path(arguments.out) / entry.image).string();
      if (arguments.images) {
        RenderOptions options;
        options.noise_seed = arguments.seed + 1000 * m + j;
        image_files.emplace_back(stem + ".png",
                                 ValueOrThrow(RenderTargetImage(*target, *sensor, truth.intrinsics,
                                                                T_s_w, options, &cache),
                                              kExitFailure));
      } else {
        std::seed_seq sequence{arguments.seed, static_cast<std::uint64_t>(m),
                               static_cast<std::uint64_t>(j)};
        std::mt19937_64 rng(sequence);
        const std::vector<ImagePoint> seen =
            ProjectVisiblePoints(*sensor, truth.intrinsics, T_s_w, points, arguments.noise_px, &rng);
        text_files.emplace_back(stem + ".points.json",
                                RecordedPointsJson(seen, "robocal simulate capture " + entry.image));
      }
    }
  }
  std::vector<std::string> inputs = DatasetInputFiles(arguments.dataset, &dataset);
  inputs.insert(inputs.end(), {arguments.truth, arguments.joints});
  for (const auto& [path, text] : text_files) CheckOutput(path, inputs);
  for (const auto& [path, image] : image_files) CheckOutput(path, inputs);
  // Written as a whole: two runs into one folder never mix (staged_folder.h).
  StagedFolder staged(arguments.out);
  const auto in_staging = [&](const std::string& path) {
    return (fs::path(staged.path()) / fs::path(path).lexically_relative(arguments.out)).string();
  };
  for (const auto& [path, text] : text_files) {
    ThrowIfError(WriteFileAtomically(in_staging(path), text), kExitFailure);
  }
  for (const auto& [path, image] : image_files) {
    ThrowIfError(WritePng(image, in_staging(path)), kExitFailure);
  }
  ThrowIfError(staged.Commit(), kExitFailure);
  std::cout << "robocal simulate capture: " << text_files.size() + image_files.size()
            << (arguments.images ? " image(s)" : " points file(s)") << " at the "
            << (at_reference ? "reference joints q2" : "start joints q1") << " in " << arguments.out
            << "\n";
}

}  // namespace

void AddSimulateCaptureCommand(CLI::App* simulate) {
  auto arguments = std::make_shared<CaptureArguments>();
  CLI::App* command = simulate->add_subcommand(
      "capture",
      "What the true simulated cell records at the joint targets of an evaluation plan (dry run of "
      "`robocal evaluate retarget | score`, docs/evaluation.md)");
  command->add_option("--truth", arguments->truth, "truth.json of `robocal simulate`")->required();
  command->add_option("--dataset", arguments->dataset, "dataset.json of the same simulation")
      ->required();
  command->add_option("--joints", arguments->joints,
                      "plan.json (captures at q1) or plan2.json (at q2) of `robocal evaluate`")
      ->required();
  command->add_option("--out", arguments->out, "output folder")->required();
  command->add_flag("--images", arguments->images,
                    "render PNGs with the dataset's target plugin instead of points files");
  AddNonNegativeOption(command, "--noise-px", &arguments->noise_px,
                       "points files: sigma of the Gaussian pixel noise");
  command->add_option("--seed", arguments->seed, "seed of the noise")->capture_default_str();
  command->callback([arguments] { RunCapture(*arguments); });
}

}  // namespace robocal::cli
