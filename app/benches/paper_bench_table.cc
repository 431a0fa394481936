#include "paper_bench_table.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "progress.h"
#include "robocal/rigid3.h"

namespace robocal::cli {
namespace {

constexpr double kDeg = M_PI / 180.0;

bool IsLength(const std::string& name) {
  const std::string suffix = name.substr(name.find('.') + 1);
  return suffix == "d" || suffix == "a";
}

void Average(BenchLevelResult* result) {
  const double n = std::max(1, result->runs);
  for (double* value :
       {&result->joint_length_error, &result->joint_angle_error, &result->fixed_length_error,
        &result->fixed_angle_error, &result->hand_eye_translation_error,
        &result->hand_eye_rotation_error, &result->joint_length_sigma, &result->joint_angle_sigma,
        &result->hand_eye_translation_sigma, &result->hand_eye_rotation_sigma, &result->sigma0,
        &result->nominal_E_RMS, &result->nominal_E_T, &result->nominal_E_R,
        &result->calibrated_E_RMS, &result->calibrated_E_T, &result->calibrated_E_R,
        &result->matching_seconds_per_scan}) {
    *value /= n;
  }
}

std::string CsvHeader(const BenchUnits& units) {
  const std::string& u = units.observation;
  return "experiment,fixed_at,noise_" + u + ",error_factor,poses,runs,failed,"
         "joint_length_mae_m,joint_angle_mae_rad,fixed_length_mae_m,fixed_angle_mae_rad,"
         "hand_eye_translation_error_m,"
         "hand_eye_rotation_error_rad,joint_length_sigma_m,joint_angle_sigma_rad,"
         "hand_eye_translation_sigma_m,hand_eye_rotation_sigma_rad,sigma0_" + u + ","
         "nominal_E_RMS_" + u + ",nominal_E_T_m,nominal_E_R_rad,calibrated_E_RMS_" + u + ","
         "calibrated_E_T_m,calibrated_E_R_rad," +
         (units.matching_time ? "matching_s_per_scan," : "") + "seconds\n";
}

std::string CsvRow(const BenchLevelResult& r, const BenchUnits& units) {
  char line[1024];
  std::snprintf(line, sizeof(line),
                "%d,%s,%g,%g,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,"
                "%.6g,%.6g,%.6g,%.6g,%.6g,",
                r.level.experiment, FixedAtName(r.level.fixed_at), r.level.noise,
                r.level.error_factor, r.level.poses, r.runs, r.failed, r.joint_length_error,
                r.joint_angle_error, r.fixed_length_error, r.fixed_angle_error,
                r.hand_eye_translation_error, r.hand_eye_rotation_error,
                r.joint_length_sigma, r.joint_angle_sigma, r.hand_eye_translation_sigma,
                r.hand_eye_rotation_sigma, r.sigma0, r.nominal_E_RMS, r.nominal_E_T,
                r.nominal_E_R, r.calibrated_E_RMS, r.calibrated_E_T, r.calibrated_E_R);
  std::string row = line;
  if (units.matching_time) {
    std::snprintf(line, sizeof(line), "%.4f,", r.matching_seconds_per_scan);
    row += line;
  }
  std::snprintf(line, sizeof(line), "%.3f\n", r.seconds);
  return row + line;
}

void PrintHeader(const BenchUnits& units) {
  const std::string& u = units.observation;
  std::printf("exp fixed   noise factor poses runs | mean abs error (estimated): len[mm] ang[deg] "
              "HEt[mm] HEr[deg] | sigma: len[mm] ang[deg] | nominal E_RMS[%s] E_T[mm] E_R[deg] | "
              "calibrated E_RMS E_T E_R%s\n",
              u.c_str(), units.matching_time ? " | match[s/scan]" : "");
}

std::string RowText(const BenchLevelResult& r, const BenchUnits& units) {
  char row[512];
  std::snprintf(row, sizeof(row),
                "%3d %-7s %5.1f %5.1f %4d %4d | %7.4f %7.4f %7.4f %7.4f | %7.4f %7.4f | %7.3f "
                "%6.3f %6.4f | %7.3f %6.3f %6.4f",
                r.level.experiment, FixedAtName(r.level.fixed_at), r.level.noise,
                r.level.error_factor, r.level.poses, r.runs, r.joint_length_error * 1e3,
                r.joint_angle_error / kDeg, r.hand_eye_translation_error * 1e3,
                r.hand_eye_rotation_error / kDeg, r.joint_length_sigma * 1e3,
                r.joint_angle_sigma / kDeg, r.nominal_E_RMS, r.nominal_E_T * 1e3,
                r.nominal_E_R / kDeg, r.calibrated_E_RMS, r.calibrated_E_T * 1e3,
                r.calibrated_E_R / kDeg);
  std::string text = row;
  if (units.matching_time) {
    std::snprintf(row, sizeof(row), " | %6.3f", r.matching_seconds_per_scan);
    text += row;
  }
  return text;
}

}  // namespace

void AddParameterErrors(const CalibrationResult& result, const SystemState& truth,
                        double sigma0_scale, BenchLevelResult* sums) {
  // Parameter errors against the truth (all offsets, estimated or fixed).
  // Index 0: estimated, 1: fixed.
  double length_error[2] = {0, 0}, angle_error[2] = {0, 0}, length_sigma = 0, angle_sigma = 0;
  int lengths[2] = {0, 0}, angles[2] = {0, 0};
  Eigen::Vector3d hand_eye_sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d hand_eye_angle_sigma = Eigen::Vector3d::Zero();
  for (const ParameterEstimate& estimate : result.parameters) {
    if (estimate.name.rfind("joint", 0) == 0) {
      SystemState copy = truth;
      const double error = std::abs(estimate.value - *FindNamedValue(estimate.name, &copy));
      const int kind = estimate.estimated ? 0 : 1;
      if (IsLength(estimate.name)) {
        length_error[kind] += error;
        ++lengths[kind];
        if (estimate.estimated) length_sigma += estimate.std;
      } else {
        angle_error[kind] += error;
        ++angles[kind];
        if (estimate.estimated) angle_sigma += estimate.std;
      }
    } else if (estimate.name.rfind("hand_eye.", 0) == 0) {
      static const std::vector<std::string> kComponents = {"tx", "ty", "tz", "alpha", "beta", "gamma"};
      for (int k = 0; k < 6; ++k) {
        if (estimate.name == "hand_eye." + kComponents[k]) {
          (k < 3 ? hand_eye_sigma : hand_eye_angle_sigma)(k % 3) = estimate.std;
        }
      }
    }
  }
  const Rigid3d estimated_T_s_t = result.state.T_s_t(), true_T_s_t = truth.T_s_t();
  sums->joint_length_error += length_error[0] / std::max(1, lengths[0]);
  sums->joint_angle_error += angle_error[0] / std::max(1, angles[0]);
  sums->fixed_length_error += length_error[1] / std::max(1, lengths[1]);
  sums->fixed_angle_error += angle_error[1] / std::max(1, angles[1]);
  sums->joint_length_sigma += length_sigma / std::max(1, lengths[0]);
  sums->joint_angle_sigma += angle_sigma / std::max(1, angles[0]);
  sums->hand_eye_translation_error += (estimated_T_s_t.translation - true_T_s_t.translation).norm();
  sums->hand_eye_rotation_error +=
      RotationAngleBetween(estimated_T_s_t.rotation, true_T_s_t.rotation);
  sums->hand_eye_translation_sigma += hand_eye_sigma.norm();
  sums->hand_eye_rotation_sigma += hand_eye_angle_sigma.norm();
  sums->sigma0 += result.sigma0 * sigma0_scale;
}

std::string RunBenchLevels(const std::string& title, const std::vector<BenchLevel>& levels,
                           int repeats, const BenchUnits& units, const BenchRepeat& repeat,
                           const BenchRunOptions& options) {
  std::string csv = CsvHeader(units);
  if (levels.empty()) return csv;
  std::printf("%s\n", title.c_str());
  PrintHeader(units);
  std::fflush(stdout);
  Progress progress(options.label, static_cast<int>(levels.size()) * repeats, options.quiet);
  for (const BenchLevel& level : levels) {
    BenchLevelResult result;
    result.level = level;
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < repeats; ++k) {
      std::string message;
      if (repeat(level, static_cast<std::uint64_t>(k + 1), &result, &message)) {
        ++result.runs;
      } else {
        ++result.failed;
        // std::cerr, not stderr: robocal captures fd 2 (library output) unless --verbose.
        std::cerr << "  experiment " << level.experiment << " seed " << k + 1
                  << " failed: " << message << std::endl;
      }
      progress.Step();
    }
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    Average(&result);
    progress.Line(RowText(result, units));
    csv += CsvRow(result, units);
    if (options.results != nullptr) options.results->push_back(result);
  }
  return csv;
}

}  // namespace robocal::cli
