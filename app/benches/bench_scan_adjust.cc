// robocal bench scan-adjust (docs/adjustment.md "Performance"): the speed of
// the Gauss-Helmert adjustment (CalibrateScans) at the paper's real size,
// 2 stations x 15 scans x 500 points of the CAD frustum wedge, UR3e with
// Table-1 joint errors, 0.5 mm isotropic noise, exact correspondences and
// re-assigned ones. Points are drawn uniformly on the used faces that face
// the sensor (no ray casting: this benchmarks the adjustment, not the scan
// simulator). Prints a table, writes CSV.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "bench_commands.h"
#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/parameter_blocks.h"
#include "robocal/plugin_context.h"
#include "robocal/plugin_registry.h"
#include "robocal/robot_io.h"
#include "robocal/scan_calibration.h"
#include "robocal/scan_evaluation.h"
#include "robocal/share_files.h"
#include "robocal/surface_target_index.h"

namespace robocal::cli {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct ScanBenchArguments {
  int repeats = 5;
  int stations = 2;
  int scans = 15;     // per station
  int points = 500;   // per scan
  double noise_mm = 0.5;
  std::string out = "bench-scan-adjust";
};

Pose6d Pose(double tx, double ty, double tz, double a_deg, double b_deg, double g_deg) {
  Pose6d p;
  p << tx, ty, tz, a_deg * kDeg, b_deg * kDeg, g_deg * kDeg;
  return p;
}

struct Cell {
  SystemState truth;
  std::unique_ptr<PointSensor> sensor;
  std::unique_ptr<SurfaceTarget> target;
};

Cell MakeCell(const ScanBenchArguments& arguments, std::mt19937_64* rng) {
  Cell cell;
  const std::string json = R"({"plugin": "structured_light", "precision": )"
                           R"({"model": "isotropic", "sigma_mm": )" +
                           std::to_string(arguments.noise_mm > 0 ? arguments.noise_mm : 0.5) + "}}";
  cell.sensor = ValueOrThrow(GlobalPluginRegistry().CreatePointSensor("structured_light", json));
  const std::string target_file = ValueOrThrow(FindShareFile("targets/frustum_wedge.json"));
  cell.target = ValueOrThrow(GlobalPluginRegistry().CreateSurfaceTarget(
      "cad_frustum", ValueOrThrow(ReadTextFile(target_file)), ""));
  SystemState& truth = cell.truth;
  truth.robot = ValueOrThrow(LoadRobotModelByName("ur3e"));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double amplitude[5] = {0.05 * kDeg, 0.2e-3, 0.2e-3, 0.05 * kDeg, 0.05 * kDeg};
  for (int i = 0; i < truth.robot.NumJoints(); ++i) {
    for (int k = 0; k < 5; ++k) truth.offsets.push_back(amplitude[k] * unit(*rng));
  }
  truth.hand_eye = Pose(0.05, 0.08, 0.10, 5, 355, 0);
  for (int l = 0; l < arguments.stations; ++l) {
    truth.world_base.push_back(Pose(0.162 - 0.06 * l, -0.340 + 0.08 * l, 0.035, 347, 357, 15 + 40 * l));
  }
  truth.sensor_plugin = cell.sensor->Name();
  SetIntrinsicLayout(*cell.sensor, &truth);
  std::fill(truth.intrinsics.begin(), truth.intrinsics.end(), 0.0);
  return cell;
}

// Points uniform (by area) on the used faces seen from the front at T_s_w.
ScanObservations SampleScan(const Cell& cell, const Rigid3d& T_s_w, int points, double noise_m,
                            std::mt19937_64* rng) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const SurfaceTarget& target = *cell.target;
  std::vector<std::pair<int, double>> triangles;  // (triangle, face) by area
  std::vector<int> face_of;
  double total = 0.0;
  for (size_t f = 0; f < target.Faces().size(); ++f) {
    if (!target.Faces()[f].used_for_calibration) continue;
    for (int t : target.Faces()[f].triangles) {
      const Eigen::Vector3i& v = target.Triangles()[static_cast<size_t>(t)];
      const double area = 0.5 * (target.Vertices()[v(1)] - target.Vertices()[v(0)])
                                    .cross(target.Vertices()[v(2)] - target.Vertices()[v(0)])
                                    .norm();
      triangles.push_back({t, area});
      face_of.push_back(static_cast<int>(f));
      total += area;
    }
  }
  const Eigen::Vector3d sensor_w = T_s_w.Inverse().translation;
  ScanObservations scan;
  scan.T_s_w = T_s_w;
  for (int tries = 0; tries < 50 * points && static_cast<int>(scan.points_s.size()) < points; ++tries) {
    double pick = total * uniform(*rng);
    size_t i = 0;
    while (i + 1 < triangles.size() && pick > triangles[i].second) pick -= triangles[i++].second;
    const Eigen::Vector3i& v = target.Triangles()[static_cast<size_t>(triangles[i].first)];
    double a = uniform(*rng), b = uniform(*rng);
    if (a + b > 1.0) { a = 1.0 - a; b = 1.0 - b; }
    const Eigen::Vector3d& p0 = target.Vertices()[v(0)];
    const Eigen::Vector3d p_w = p0 + a * (target.Vertices()[v(1)] - p0) + b * (target.Vertices()[v(2)] - p0);
    const SurfaceFace& face = target.Faces()[static_cast<size_t>(face_of[i])];
    if (face.normal_w.dot((sensor_w - p_w).normalized()) < std::sin(15 * kDeg)) continue;
    Eigen::Vector3d m = T_s_w * p_w;
    if (noise_m > 0.0) m += noise_m * Eigen::Vector3d(gauss(*rng), gauss(*rng), gauss(*rng));
    scan.points_s.push_back(m);
    scan.faces.push_back(face_of[i]);
  }
  return scan;
}

// CPU seconds of the whole process (every thread): on a machine shared with
// other jobs the wall-clock time measures the queue, this the work.
double ProcessCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

void RunScanBench(const ScanBenchArguments& arguments) {
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  ThrowIfError(EnsureDirectory(arguments.out));
  std::string csv =
      "repeat,correspondences,scans,points,unknowns,outer_iterations,iterations,total_s,"
      "jacobian_s,solve_s,covariance_s,cpu_s,sigma0_mm\n";
  std::printf("Gauss-Helmert scan adjustment: %d stations x %d scans x %d points, %.2f mm noise\n",
              arguments.stations, arguments.scans, arguments.points, arguments.noise_mm);
  std::printf("repeat correspondences  points  n_x outer iter  total[s] jacobian[s] solve[s] "
              "covariance[s] cpu[s] sigma0[mm]\n");
  double worst = 0.0, worst_cpu = 0.0;
  for (int repeat = 1; repeat <= arguments.repeats; ++repeat) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(repeat));
    const Cell cell = MakeCell(arguments, &rng);
    ScanCalibrationInput input;
    input.sensor = cell.sensor.get();
    input.faces = cell.target->Faces();
    for (int l = 0; l < arguments.stations; ++l) {
      ScanEvaluationOptions draw;
      draw.poses = arguments.scans;
      draw.station = l;
      draw.seed = static_cast<std::uint64_t>(100 * repeat + l);
      draw.centre_w = Eigen::Vector3d(0.0, 0.0, -0.015);
      const std::vector<Rigid3d> flange = ValueOrThrow(
          DrawScanEvaluationPoses(cell.truth, cell.sensor->MinRange(), cell.sensor->MaxRange(), draw),
          kExitFailure);
      for (size_t j = 0; j < flange.size(); ++j) {
        // The joints that reach the drawn flange pose with the true robot.
        const std::vector<double> q = ValueOrThrow(
            StartJoints(cell.truth, flange[j], draw.seed, static_cast<int>(j)), kExitFailure);
        const Rigid3d T_s_w = SensorFromWorld(cell.truth.T_s_t(), cell.truth.T_b_t(q), cell.truth.T_b_w(l));
        ScanObservations scan = SampleScan(cell, T_s_w, arguments.points, arguments.noise_mm * 1e-3, &rng);
        scan.station = l;
        scan.joints = q;
        input.scans.push_back(std::move(scan));
      }
    }
    // Start: estimated offsets 0 (the fixed ones at the truth), hand-eye 2 mm off.
    input.start = cell.truth;
    input.estimated = DefaultFreeParameterNames(input.start, true);
    for (const std::string& name : input.estimated) {
      if (name.rfind("joint", 0) == 0) *FindNamedValue(name, &input.start) = 0.0;
    }
    input.start.hand_eye.head<3>() += Eigen::Vector3d(2e-3, -1e-3, 1e-3);
    int points = 0;
    for (const ScanObservations& scan : input.scans) points += static_cast<int>(scan.points_s.size());
    const auto index = std::make_shared<const SurfaceIndex>(MakeSurfaceIndex(*cell.target));
    const double edge_margin = DefaultEdgeMargin(FacePolygons(*index), (arguments.noise_mm > 0 ? arguments.noise_mm : 0.5) * 1e-3, 3.0);
    for (const bool exact : {true, false}) {
      ScanCalibrationInput run = input;
      if (!exact) {
        for (ScanObservations& scan : run.scans) scan.faces.clear();
        // The pipeline's rule (scan_pipeline.h): the nearest used face within
        // 10 mm, interior by the default edge margin (3.05 mm at 0.5 mm).
        run.assign_face = InteriorFaceAssignment(index, 0.01, edge_margin);
      }
      const double cpu_start = ProcessCpuSeconds();
      const CalibrationResult result =
          ValueOrThrow(CalibrateScans(run, ScanCalibrationOptions()), kExitFailure);
      const double cpu_s = ProcessCpuSeconds() - cpu_start;
      const char* kind = exact ? "given" : "re-assigned";
      std::printf("%6d %-15s %7d %4d %5d %4d %9.3f %11.3f %8.3f %13.3f %6.3f %10.4f\n", repeat,
                  kind, points, result.num_unknowns, result.outer_iterations,
                  result.iterations, result.timings.total_s, result.timings.jacobian_s,
                  result.timings.solve_s, result.timings.covariance_s, cpu_s, result.sigma0 * 1e3);
      if (exact) worst = std::max(worst, result.timings.total_s);
      worst_cpu = std::max(worst_cpu, cpu_s);
      if (!exact) {
        std::printf("       faces changed per outer iteration:");
        for (int changed : result.correspondence_changes) std::printf(" %d", changed);
        std::printf("\n");
      }
      std::ostringstream row;
      row << repeat << "," << kind << "," << run.scans.size() << "," << points << ","
          << result.num_unknowns << "," << result.outer_iterations << ","
          << result.iterations << "," << result.timings.total_s << "," << result.timings.jacobian_s
          << "," << result.timings.solve_s << "," << result.timings.covariance_s << "," << cpu_s
          << "," << result.sigma0 * 1e3 << "\n";
      csv += row.str();
    }
  }
  std::printf("slowest adjustment with covariance (given correspondences): %.3f s wall-clock "
              "(target <= 0.5 s); largest CPU time of any run %.3f s (all threads)\n",
              worst, worst_cpu);
  ThrowIfError(WriteFileAtomically(arguments.out + "/scan_adjust.csv", csv), kExitFailure);
  std::printf("wrote %s/scan_adjust.csv\n", arguments.out.c_str());
}

}  // namespace

void AddBenchScanAdjustCommand(CLI::App& bench) {
  auto arguments = std::make_shared<ScanBenchArguments>();
  CLI::App* command = bench.add_subcommand(
      "scan-adjust",
      "Speed of the Gauss-Helmert scan adjustment at the paper's size (30 scans x 500 points)");
  command->add_option("--repeats", arguments->repeats, "repeats (seeds 1..N)")
      ->check(kFinitePositiveNumber)
      ->capture_default_str();
  command->add_option("--stations", arguments->stations, "object placements")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  command->add_option("--scans", arguments->scans, "scans per station")
      ->check(CLI::Range(3, 200))
      ->capture_default_str();
  command->add_option("--points", arguments->points, "points per scan")
      ->check(CLI::Range(10, 100000))
      ->capture_default_str();
  command->add_option("--noise-mm", arguments->noise_mm, "isotropic point noise, mm")
      ->check(kFiniteNonNegativeNumber)
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for the CSV file")
      ->capture_default_str();
  command->callback([arguments] { RunScanBench(*arguments); });
}

}  // namespace robocal::cli
