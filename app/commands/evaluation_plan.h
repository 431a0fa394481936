// The plan file of the real-robot evaluation (docs/evaluation.md "Real
// robot"), shared by `robocal evaluate plan | retarget | score` and
// `robocal simulate capture`:
//   stage "step4": every target carries the joints q1 to move to (step 4);
//   stage "step7": after `retarget`, also the joints q2 of the reference
//                  pose (step 7), or "skipped" with the reason.
// Image (or points-file) names per target: <model>_pose<NN>, NN from 01.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "robocal/dataset.h"
#include "robocal/evaluation.h"
#include "robocal/sensor_model.h"
#include "robocal/system_state.h"
#include "robocal/target_model.h"

namespace robocal::cli {

struct PlanTarget {
  std::string image;                     // stem, e.g. "calibrated_pose01"
  std::vector<double> joints_start;      // q1, rad (joint angles, see ReadEvaluationPlan)
  std::vector<double> joints_reference;  // q2, rad (stage step7, unless skipped)
  std::string skipped;                   // why no q2 (stage step7)
};

struct PlanModel {
  std::string name;  // "calibrated" or "nominal"
  std::vector<PlanTarget> targets;
};

struct EvaluationPlan {
  std::string stage = "step4";  // "step4" | "step7"
  std::string dataset;          // absolute path
  std::string result;           // absolute path of result.json
  double distance_m = 0.5;
  std::uint64_t seed = 1;
  std::vector<PlanModel> models;
};

// The file holds what the robot is moved by, the controller's joint
// readings r (degrees; docs/kinematics.md "Coupled joints"); PlanTarget the
// model's joint angles q = C r + q0 (the same values for a robot without
// coupling).
//
// Reads and checks a plan; CommandError(2) naming the file and the field.
// The joints stay readings until ToJointAngles: the plan names the dataset
// whose robot converts them.
EvaluationPlan ReadEvaluationPlan(const std::string& file);
// Checks that every target has robot.NumReadings() readings and converts
// them to joint angles.
void ToJointAngles(const RobotModel& robot, const std::string& file, EvaluationPlan* plan);
// Both, for a robot known beforehand.
EvaluationPlan LoadEvaluationPlan(const std::string& file, const RobotModel& robot);

// The plan as JSON text (readings in degrees, key "joints_start_deg" ...).
std::string EvaluationPlanJson(const EvaluationPlan& plan, const RobotModel& robot,
                               const std::string& next_step);

// The dataset's camera, control points and the two models of the plan.
struct EvaluationCell {
  Dataset dataset;
  std::unique_ptr<ProjectiveSensor> sensor;
  std::vector<ControlPoint> points;
  int printed_side = -1;
  SystemState calibrated;
};

// Loads dataset + result (CommandError(2) on bad input). With `fit_nominal`
// the image captures of an image-level dataset are detected (the nominal
// model is fitted to their points).
EvaluationCell LoadEvaluationCell(const std::string& dataset_file, const std::string& result_file,
                                  bool fit_nominal);

// "calibrated": the result's state; "nominal": nominal kinematics with
// hand-eye, world-base and camera fitted to the dataset (CalibrateNominalModel,
// deterministic, so every stage gets the same state).
SystemState ModelState(const EvaluationCell& cell, const std::string& name);

// The points recorded for one target in `dir`: <stem>.points.json (the
// format `robocal detect` writes) or an image <stem>.png|.jpg|.bmp|.tif
// detected with the dataset's target plugin. CommandError(2) naming the file
// and `field` when nothing is there, unreadable, or the target is not found.
std::vector<ImagePoint> LoadRecordedPoints(const EvaluationCell& cell, const std::string& dir,
                                           const std::string& stem, const std::string& field);

// Points file in the format of `robocal detect` (header + [id, x_px, y_px]).
std::string RecordedPointsJson(const std::vector<ImagePoint>& points, const std::string& source);

// One model's block of evaluation.json (E_RMS_px, E_T_m, E_R_rad, per_pose ...).
nlohmann::json ModelEvaluationJson(const ModelEvaluation& evaluation);

// The summary table of `robocal evaluate` on stdout.
void PrintEvaluationTable(const std::vector<const ModelEvaluation*>& evaluations);

// Registers `plan`, `retarget` and `score` under `robocal evaluate`
// (app/cmd_evaluate_real.cc).
void AddEvaluateRealSubcommands(CLI::App* evaluate);

}  // namespace robocal::cli
