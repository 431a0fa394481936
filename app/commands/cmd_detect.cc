// robocal detect DATASET | IMAGE... (docs/cli.md, docs/targets.md):
// detects and identifies the target's control points in images and writes
//   - for a dataset: the dataset in its pre-extracted form (captures carry
//     "points" instead of "image"), <out>/<name>_points.json;
//   - for plain images: one points file per image, <out>/<stem>.points.json;
//   - an overlay per image (mark outlines in green, centres in blue, ids),
//     <out>/<stem>.overlay.png, like the paper's Fig. 17.
// Images are detected in parallel (--jobs), with a progress bar when stderr
// is a terminal. An image without the target is one line, not a failure; an
// image that cannot be read fails the run with exit code 2.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli_common.h"
#include "staged_folder.h"
#include "progress.h"
#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/image_observations.h"
#include "robocal/plugin_context.h"
#include "robocal/share_files.h"

namespace robocal::cli {
namespace {

namespace fs = std::filesystem;

struct TargetSource {
  std::string plugin;
  std::string config_json;
  std::string base_dir;
  std::string description;  // for messages
};

// --target FILE: a JSON definition with "plugin", or a YAML definition: a
// Kalibr AprilGrid (apriltag_board) or another board (opencv_boards). A bare
// name is looked up in share/targets/.
TargetSource TargetFromFile(const std::string& file) {
  std::string path = file;
  if (!fs::exists(path)) {
    StatusOr<std::string> shared = FindShareFile("targets/" + file);
    if (!shared.ok()) throw CommandError(kExitBadInput, file + ": target file not found");
    path = *shared;
  }
  TargetSource source;
  source.config_json = ValueOrThrow(ReadTextFile(path));
  source.base_dir = fs::absolute(path).parent_path().string();
  source.description = path;
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".yaml" || ext == ".yml") {
    // Kalibr's aprilgrid; its checkerboard and circlegrid and the other
    // YAML boards (docs/targets-opencv.md) are opencv_boards'.
    static const std::regex aprilgrid(R"((^|\n)\s*target_type\s*:\s*['"]?aprilgrid)");
    source.plugin = std::regex_search(source.config_json, aprilgrid) ? "apriltag_board" : "opencv_boards";
    return source;
  }
  try {
    const nlohmann::json j = nlohmann::json::parse(source.config_json);
    if (!j.is_object() || !j.contains("plugin") || !j["plugin"].is_string()) {
      throw CommandError(kExitBadInput, path + ": plugin: expected the name of the target plugin");
    }
    source.plugin = j["plugin"].get<std::string>();
  } catch (const nlohmann::json::exception& e) {
    throw CommandError(kExitBadInput, path + ": not valid JSON: " + e.what());
  }
  return source;
}

std::unique_ptr<PointTarget> CreateTarget(const TargetSource& source) {
  StatusOr<std::unique_ptr<PointTarget>> target =
      GlobalPluginRegistry().CreatePointTarget(source.plugin, source.config_json, source.base_dir);
  if (!target.ok()) throw CommandError(kExitBadInput, source.description + ": " + target.message());
  return std::move(target).value();
}

struct Job {
  std::string image_file;
  std::string output_stem;  // <out>/<stem> without extension
  // Results.
  bool readable = false;
  Detection detection;
};

// Draws the outlines (green), centres (blue) and ids of a detection.
std::string OverlayPng(const cv::Mat& gray, const Detection& detection) {
  cv::Mat colour;
  cv::cvtColor(gray, colour, cv::COLOR_GRAY2BGR);
  constexpr int kShift = 4;  // subpixel drawing
  const double scale = 1 << kShift;
  auto to_point = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>(std::lround(p.x() * scale)), static_cast<int>(std::lround(p.y() * scale)));
  };
  for (size_t i = 0; i < detection.outlines.size(); ++i) {
    std::vector<cv::Point> polygon;
    for (const Eigen::Vector2d& p : detection.outlines[i]) polygon.push_back(to_point(p));
    cv::polylines(colour, polygon, true, cv::Scalar(0, 200, 0), 1, cv::LINE_AA, kShift);
  }
  const double font = std::clamp(gray.cols / 2500.0, 0.3, 0.8);
  for (const ImagePoint& p : detection.points) {
    const cv::Point c = to_point(p.p_i);
    const int arm = static_cast<int>(3 * scale);
    cv::line(colour, c - cv::Point(arm, 0), c + cv::Point(arm, 0), cv::Scalar(255, 0, 0), 1, cv::LINE_AA, kShift);
    cv::line(colour, c - cv::Point(0, arm), c + cv::Point(0, arm), cv::Scalar(255, 0, 0), 1, cv::LINE_AA, kShift);
    cv::putText(colour, std::to_string(p.id),
                cv::Point(static_cast<int>(p.p_i.x()) + 4, static_cast<int>(p.p_i.y()) - 4),
                cv::FONT_HERSHEY_SIMPLEX, font, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
  if (!detection.found) {
    cv::putText(colour, "no target: " + detection.message, cv::Point(10, 25), cv::FONT_HERSHEY_SIMPLEX,
                0.5, cv::Scalar(0, 0, 255), 1, cv::LINE_AA);
  }
  std::vector<std::uint8_t> png;
  cv::imencode(".png", colour, png);
  return std::string(png.begin(), png.end());
}

// Detects all jobs with robocal::DetectImages on `jobs` threads, one target
// object per thread (plugins need not make Detect thread-safe); each worker
// writes the overlay of its image right after detecting it.
void RunJobs(const TargetSource& source, std::vector<Job>* all, int jobs, bool quiet) {
  std::vector<std::unique_ptr<PointTarget>> targets;
  std::vector<const PointTarget*> target_pointers;
  for (int t = 0; t < jobs; ++t) {
    targets.push_back(CreateTarget(source));
    target_pointers.push_back(targets.back().get());
  }
  std::vector<std::string> files;
  for (const Job& job : *all) files.push_back(job.image_file);
  Progress progress("detect", static_cast<int>(all->size()), quiet);
  const auto on_detected = [&](size_t i, const GrayImage& image,
                               const ImageDetectionResult& result) -> Status {
    const Job& job = (*all)[i];
    if (!result.read.ok()) {  // reported once, at the end (exit code 2)
      progress.Step();
      return Status::Ok();
    }
    if (!result.detection.found) {
      progress.Line(job.image_file + ": no target found (" + result.detection.message + ")");
    }
    const cv::Mat gray(image.height, image.width, CV_8U, const_cast<std::uint8_t*>(image.pixels.data()));
    ROBOCAL_RETURN_IF_ERROR(WriteFileAtomically(job.output_stem + ".overlay.png", OverlayPng(gray, result.detection)));
    progress.Step();
    return Status::Ok();
  };
  std::vector<ImageDetectionResult> results =
      ValueOrThrow(DetectImages(target_pointers, files, on_detected), kExitFailure);
  for (size_t i = 0; i < all->size(); ++i) {
    (*all)[i].readable = results[i].read.ok();
    (*all)[i].detection = std::move(results[i].detection);
  }
}

// The points file of a plain image: one [id, x_px, y_px] per line.
std::string PointsJson(const Job& job, const TargetSource& source) {
  const nlohmann::json header = {{"image", fs::absolute(job.image_file).string()},
                                 {"target", source.description},
                                 {"found", job.detection.found},
                                 {"message", job.detection.message},
                                 {"points_format", "[id, x_px, y_px]"}};
  std::string text = header.dump(1);
  text.pop_back();  // the closing brace
  text.back() = ',';
  text += "\n \"points\": [";
  for (size_t i = 0; i < job.detection.points.size(); ++i) {
    const ImagePoint& p = job.detection.points[i];
    text += (i ? ",\n  " : "\n  ") + nlohmann::json({p.id, p.p_i.x(), p.p_i.y()}).dump();
  }
  text += job.detection.points.empty() ? "]\n}\n" : "\n ]\n}\n";
  return text;
}

void ThrowIfUnreadable(const std::vector<Job>& jobs) {
  int unreadable = 0;
  std::string first;
  for (const Job& job : jobs) {
    if (!job.readable) {
      if (unreadable++ == 0) first = job.image_file;
    }
  }
  if (unreadable > 0) {
    throw CommandError(kExitBadInput, first + ": cannot read the image" +
                                          (unreadable > 1 ? " (and " + std::to_string(unreadable - 1) +
                                                                " more images)"
                                                          : std::string()));
  }
}

std::string UniqueStem(const std::string& out, const std::string& file, std::map<std::string, int>* used) {
  std::string stem = fs::path(file).stem().string();
  const int n = (*used)[stem]++;
  if (n > 0) stem += "_" + std::to_string(n);
  return (fs::path(out) / stem).string();
}

struct DetectOptions {
  std::vector<std::string> inputs;
  std::string target_file;
  std::string out_dir = "detections";
  int jobs = 0;
  bool quiet = false;
};

// Throws CommandError unless every file the run writes may be written
// (CheckOutput): none is an input, a symlink or a non-regular file.
void CheckJobOutputs(const std::vector<Job>& all, const std::vector<std::string>& inputs) {
  for (const Job& job : all) {
    CheckOutput(job.output_stem + ".points.json", inputs);
    CheckOutput(job.output_stem + ".overlay.png", inputs);
  }
}

void RunDetectInto(const DetectOptions& options, StagedFolder* staged);

// The output folder is written as a whole (staged_folder.h): a failed run
// writes nothing, two runs into one folder never mix.
void RunDetect(const DetectOptions& options) {
  CheckOutput(options.out_dir, {}, OutputKind::kFolder);
  StagedFolder staged(options.out_dir);
  RunDetectInto(options, &staged);
}

// Each job's files go to the staging folder (their names as in the output).
void StageJobs(const StagedFolder& staged, std::vector<Job>* all) {
  for (Job& job : *all) {
    job.output_stem = (fs::path(staged.path()) / fs::path(job.output_stem).filename()).string();
  }
}

void RunDetectInto(const DetectOptions& options, StagedFolder* staged) {
  const int jobs = options.jobs > 0 ? options.jobs
                                    : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const bool is_dataset = options.inputs.size() == 1 && fs::path(options.inputs[0]).extension() == ".json";
  for (const std::string& input : options.inputs) {
    if (fs::path(input).extension() == ".json" && !is_dataset) {
      throw CommandError(kExitBadInput, input + ": a dataset must be the only input of robocal detect");
    }
  }
  if (!is_dataset) {
    for (const std::string& input : options.inputs) {
      if (!fs::is_regular_file(input)) throw CommandError(kExitBadInput, input + ": no such image file");
    }
  }
  std::map<std::string, int> used_stems;

  if (!is_dataset) {
    if (options.target_file.empty()) {
      throw CommandError(kExitBadInput, "detect: --target FILE is required for plain images");
    }
    const TargetSource source = TargetFromFile(options.target_file);
    CreateTarget(source);  // fail early on a bad definition
    std::vector<Job> all;
    for (const std::string& input : options.inputs) {
      Job job;
      job.image_file = input;
      job.output_stem = UniqueStem(options.out_dir, input, &used_stems);
      all.push_back(job);
    }
    std::vector<std::string> inputs = options.inputs;
    inputs.push_back(options.target_file);
    CheckJobOutputs(all, inputs);
    StageJobs(*staged, &all);
    RunJobs(source, &all, std::min<int>(jobs, all.size()), options.quiet);
    int found = 0;
    for (const Job& job : all) {
      if (!job.readable) continue;
      found += job.detection.found ? 1 : 0;
      ThrowIfError(WriteFileAtomically(job.output_stem + ".points.json", PointsJson(job, source)),
                   kExitFailure);
    }
    ThrowIfUnreadable(all);
    ThrowIfError(staged->Commit(), kExitFailure);
    std::cout << "detect: target found in " << found << " of " << all.size() << " images; output in "
              << options.out_dir << "\n";
    return;
  }

  Dataset dataset = ValueOrThrow(LoadDataset(options.inputs[0]));
  TargetSource source;
  if (!options.target_file.empty()) {
    source = TargetFromFile(options.target_file);
  } else {
    if (dataset.target.definition_file.empty() || dataset.target.plugin.empty()) {
      throw CommandError(kExitBadInput, dataset.path + ": target: expected a plugin and a definition file "
                                                       "to detect images (or pass --target FILE)");
    }
    source.plugin = dataset.target.plugin;
    source.config_json = ValueOrThrow(ReadTextFile(dataset.target.definition_file));
    source.base_dir = fs::path(dataset.target.definition_file).parent_path().string();
    source.description = dataset.target.definition_file;
  }
  CreateTarget(source);
  std::vector<Job> all;
  std::vector<std::pair<int, int>> where;  // (station, capture) of each job
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    for (size_t k = 0; k < dataset.stations[l].captures.size(); ++k) {
      const Capture& capture = dataset.stations[l].captures[k];
      if (capture.source != ObservationSource::kImage) continue;
      Job job;
      job.image_file = capture.image_file;
      job.output_stem = UniqueStem(options.out_dir, capture.image_file, &used_stems);
      all.push_back(job);
      where.emplace_back(static_cast<int>(l), static_cast<int>(k));
    }
  }
  if (all.empty()) throw CommandError(kExitBadInput, dataset.path + ": no capture has an image");
  const std::string out_file =
      (fs::path(options.out_dir) / (fs::path(dataset.path).stem().string() + "_points.json")).string();
  std::vector<std::string> inputs = DatasetInputFiles(options.inputs[0], &dataset);
  inputs.push_back(options.target_file);
  CheckJobOutputs(all, inputs);
  CheckOutput(out_file, inputs);
  StageJobs(*staged, &all);
  RunJobs(source, &all, std::min<int>(jobs, all.size()), options.quiet);
  ThrowIfUnreadable(all);
  // The detected dataset remembers where it came from: the truth of a
  // simulated cell belongs to it as well (docs/cli.md "Fingerprints").
  dataset.derived_from.insert(dataset.derived_from.begin(), DatasetFingerprint(dataset));
  // Captures without the target are left out of the pre-extracted dataset.
  std::vector<std::vector<bool>> keep(dataset.stations.size());
  for (size_t l = 0; l < dataset.stations.size(); ++l) keep[l].assign(dataset.stations[l].captures.size(), true);
  int found = 0;
  for (size_t j = 0; j < all.size(); ++j) {
    Capture& capture = dataset.stations[where[j].first].captures[where[j].second];
    if (all[j].detection.found) {
      capture.source = ObservationSource::kPoints;
      capture.points = all[j].detection.points;
      capture.point_weights.clear();
      ++found;
    } else {
      keep[where[j].first][where[j].second] = false;
    }
  }
  for (size_t l = 0; l < dataset.stations.size(); ++l) {
    std::vector<Capture> kept;
    for (size_t k = 0; k < dataset.stations[l].captures.size(); ++k) {
      if (keep[l][k]) kept.push_back(std::move(dataset.stations[l].captures[k]));
    }
    dataset.stations[l].captures = std::move(kept);
  }
  ThrowIfError(SaveDataset(dataset, (fs::path(staged->path()) / fs::path(out_file).filename()).string()),
               kExitFailure);
  ThrowIfError(staged->Commit(), kExitFailure);
  std::cout << "detect: target found in " << found << " of " << all.size() << " images; wrote " << out_file
            << " and the overlays in " << options.out_dir << "\n";
}

}  // namespace

void AddDetectCommand(CLI::App& app) {
  auto options = std::make_shared<DetectOptions>();
  CLI::App* command = app.add_subcommand(
      "detect", "Detect and identify the target's control points in images (dataset or plain images)");
  command->add_option("inputs", options->inputs, "a dataset JSON file, or image files")->required();
  command->add_option("--target", options->target_file,
                      "target definition (required for plain images; overrides the dataset's)");
  command->add_option("--out", options->out_dir, "output folder (default: detections)");
  command->add_flag("--quiet", options->quiet, "no progress bar or progress lines");
  command->add_option("--jobs", options->jobs, "images detected in parallel (default: all cores)")
      ->check(kFiniteNonNegativeNumber);
  command->footer(
      "Examples:\n"
      "  robocal detect cell/dataset.json --out cell/detected\n"
      "  robocal detect img/*.png --target share/targets/halcon_160x120.json --jobs 2\n"
      "An image without the target gives one line \"IMAGE: no target found (reason)\";\n"
      "an unreadable image fails the run with exit code 2.");
  command->callback([options] { RunDetect(*options); });
}

}  // namespace robocal::cli
