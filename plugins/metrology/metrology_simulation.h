// Simulated external-metrology cells (scenario format "robocal-metrology-
// scenario": plugins/metrology/scenarios/metrology_tracker.json and
// metrology_6dof.json, installed into share/scenarios; docs/dataset-format.md
// "External metrology"). The TRUE system: joint offsets uniform in
// +-(paper Table 1 amplitude x error factor) on the parameters the
// calibration estimates by default (DefaultEstimatedOffsets; the others
// are absorbed by the poses and reflector offsets, so truth keeps them 0),
// the scenario's tracker poses, body pose and reflector offsets, and an
// optional hidden model extension (for discovery tests). Each capture:
// random joints q = home + U(-spread, spread), the true chain (with the
// extension), the measurement of metrology_model.h, plus noise drawn from
// the sensor's stated sigma (metrology_noise.h: l = f(x) + L z, z ~ N(0, I)).
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "metrology_dataset.h"
#include "robocal/scenario_io.h"
#include "robocal/status.h"
#include "robocal/system_state.h"

namespace robocal::metrology {

struct MetrologyScenario {
  std::string path;
  std::string name;
  RobotModel robot;
  MetrologyConfig sensor;                  // reflectors' start_mm are the dataset's start values
  std::vector<std::string> station_names;
  std::vector<Pose6d> world_base;          // true T_b_w per station (the tracker in the base)
  Pose6d hand_eye = Pose6d::Zero();        // true T_s_t (tracker_6dof)
  std::vector<Eigen::Vector3d> reflectors_t;  // true r_k (tracker_points)
  std::vector<double> home;                // joints, SI
  double spread = 0.6;                     // rad (prismatic: m) around home
  int captures_per_station = 20;
  int holdout_per_station = 10;            // extra captures for held-out evaluation
  JointErrorAmplitudes joint_errors;
};

struct MetrologySimulationOptions {
  std::uint64_t seed = 1;
  double noise_factor = 1.0;   // x the sensor's sigma (0: noise-free)
  double error_factor = 1.0;   // x Table 1 amplitudes
  int captures_per_station = -1;  // -1: the scenario's
  // A hidden extension in the truth: kind name -> values (e.g.
  // {"joint_elasticity", {...}}), enabled only in the truth.
  std::map<std::string, std::vector<double>> hidden_extensions;
};

struct MetrologySimulation {
  SystemState truth;          // the true system (its extensions included)
  MetrologyDataset dataset;   // the fit captures
  MetrologyDataset holdout;   // the held-out captures (same sensor, start, stations)
};

constexpr const char* kMetrologyScenarioFormatName = "robocal-metrology-scenario";

// This folder's scenarios/ in the build tree (installed into share/scenarios).
const char* MetrologyScenarioFolder();

StatusOr<MetrologyScenario> LoadMetrologyScenario(const std::string& path);
// A scenario by name ("metrology_tracker", "metrology_6dof": share/scenarios
// when installed, else this folder's scenarios/) or a file path.
StatusOr<MetrologyScenario> FindMetrologyScenario(const std::string& name_or_path);

StatusOr<MetrologySimulation> SimulateMetrology(const MetrologyScenario& scenario,
                                                const MetrologySimulationOptions& options);

}  // namespace robocal::metrology
