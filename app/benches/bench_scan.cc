// robocal bench scan (docs/simulation.md "Benchmarks"): the speed of the scan
// simulator at full Zivid Two resolution (1944 x 1200 rays) and of the
// SurfaceIndex queries. Prints a table and writes DIR/scan_bench.csv.
#include <chrono>
#include <ctime>
#include <cstdio>
#include <random>
#include <sstream>

#include "bench_commands.h"
#include "cli_common.h"
#include "robocal/file_io.h"
#include "robocal/plugin_context.h"
#include "robocal/scan_simulator.h"
#include "robocal/share_files.h"
#include "robocal/simulator.h"
#include "robocal/surface_target_index.h"

namespace robocal::cli {
namespace {

struct ScanBenchArguments {
  int repeats = 5;
  int threads = 2;
  std::string out = "bench_out";
};

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A wavy height field of 2 n^2 triangles over 0.2 x 0.2 m, one face per
// triangle: a mesh large enough for the tree to matter.
SurfaceIndex HeightField(int n) {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> triangle_face;
  std::vector<SurfaceIndex::Face> faces;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = -0.1 + 0.2 * i / n, y = -0.1 + 0.2 * j / n;
      vertices.emplace_back(x, y, 0.02 * std::sin(30.0 * x) * std::cos(20.0 * y));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j;
      for (const Eigen::Vector3i& t :
           {Eigen::Vector3i(a, a + n + 1, a + n + 2), Eigen::Vector3i(a, a + n + 2, a + 1)}) {
        const Eigen::Vector3d normal =
            (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]).normalized();
        triangle_face.push_back(static_cast<int>(faces.size()));
        faces.push_back({normal, normal.dot(vertices[t[0]]), true});
        triangles.push_back(t);
      }
    }
  }
  return SurfaceIndex(vertices, triangles, triangle_face, faces);
}

struct QueryRates {
  double closest_per_s = 0.0;
  double raycast_per_s = 0.0;
};

QueryRates MeasureQueries(const SurfaceIndex& index, int queries) {
  std::mt19937_64 rng(1);
  const Eigen::Vector3d lo = index.BoxMin(), hi = index.BoxMax();
  const Eigen::Vector3d margin = 0.2 * (hi - lo) + Eigen::Vector3d::Constant(0.01);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> points(static_cast<size_t>(queries));
  for (Eigen::Vector3d& p : points) {
    for (int k = 0; k < 3; ++k) p[k] = lo[k] - margin[k] + unit(rng) * (hi[k] - lo[k] + 2 * margin[k]);
  }
  QueryRates rates;
  double checksum = 0.0;
  auto start = std::chrono::steady_clock::now();
  for (const Eigen::Vector3d& p : points) checksum += index.Closest(p)->distance;
  rates.closest_per_s = queries / SecondsSince(start);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  start = std::chrono::steady_clock::now();
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d origin = p + Eigen::Vector3d(0.0, 0.0, 0.5);
    if (auto hit = index.Raycast(origin, centre + 0.3 * (p - centre) - origin)) checksum += hit->t;
  }
  rates.raycast_per_s = queries / SecondsSince(start);
  if (checksum == -1.0) std::printf(" ");  // keeps the loops from being optimised away
  return rates;
}

void RunScanBench(const ScanBenchArguments& arguments) {
  CheckOutput(arguments.out, {}, OutputKind::kFolder);
  const std::string definition_file =
      ValueOrThrow(FindShareFile("targets/frustum_wedge.json"), kExitBadInput);
  const std::string definition = ValueOrThrow(ReadTextFile(definition_file), kExitBadInput);
  const std::unique_ptr<SurfaceTarget> target = ValueOrThrow(
      GlobalPluginRegistry().CreateSurfaceTarget(
          "cad_frustum", definition, definition_file.substr(0, definition_file.find_last_of('/'))),
      kExitNotImplemented);
  const std::unique_ptr<PointSensor> sensor = ValueOrThrow(
      GlobalPluginRegistry().CreatePointSensor(
          "structured_light",
          "{\"plugin\": \"structured_light\", \"precision\": {\"model\": \"isotropic\", "
          "\"sigma_mm\": 0.5}}"),
      kExitNotImplemented);
  const SurfaceIndex object = MakeSurfaceIndex(*target);
  ScanOptions options;
  options.threads = arguments.threads;
  options.table.z_w = -0.04;
  options.table.half_x = 0.25;
  options.table.half_y = 0.2;
  options.outlier_fraction = 0.001;
  PoseSampling sampling;
  sampling.printed_side = 1;
  sampling.max_tilt = 60.0 * M_PI / 180.0;
  sampling.min_distance = 0.35;
  sampling.max_distance = 0.5;
  sampling.aim_jitter = 0.02;
  std::mt19937_64 rng(1);

  std::ostringstream csv;
  csv << "case,repeat,rays,points,shadowed,grazing,seconds,cpu_seconds,rays_per_second\n";
  std::printf("robocal bench scan: %d x %d rays, %d threads\n", options.geometry.width_px,
              options.geometry.height_px, options.threads);
  // Wall-clock and CPU time (all threads): on a shared machine the first
  // also holds the waiting for a core.
  std::printf("%8s %10s %10s %10s %10s %9s %9s %12s\n", "repeat", "rays", "points", "shadowed",
              "grazing", "seconds", "cpu s", "Mrays/s");
  double total_seconds = 0.0;
  for (int k = 0; k < arguments.repeats; ++k) {
    const Rigid3d T_s_w = SampleCameraPose(sampling, Eigen::Vector3d(0.0, 0.0, -0.02), &rng);
    options.seed = static_cast<std::uint64_t>(k + 1);
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    const SimulatedScan scan = SimulateScan(object, T_s_w, *sensor, options);
    const double seconds = SecondsSince(start);
    const double cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    total_seconds += seconds;
    std::printf("%8d %10lld %10zu %10lld %10lld %9.3f %9.3f %12.2f\n", k + 1, scan.rays,
                scan.points_s.size(), scan.shadowed, scan.grazing, seconds, cpu_seconds,
                scan.rays / seconds * 1e-6);
    csv << "scan," << k + 1 << "," << scan.rays << "," << scan.points_s.size() << ","
        << scan.shadowed << "," << scan.grazing << "," << seconds << "," << cpu_seconds << ","
        << scan.rays / seconds << "\n";
  }
  std::printf("mean scan time: %.3f s\n\n", total_seconds / arguments.repeats);

  std::printf("%-28s %10s %16s %16s %10s\n", "SurfaceIndex", "triangles", "Closest/s",
              "Raycast/s", "build s");
  csv << "\nindex,triangles,closest_per_second,raycast_per_second,build_seconds\n";
  const auto report = [&csv](const std::string& name, const SurfaceIndex& index,
                             double build_seconds) {
    const QueryRates rates = MeasureQueries(index, 200000);
    std::printf("%-28s %10d %16.0f %16.0f %10.4f\n", name.c_str(), index.NumTriangles(),
                rates.closest_per_s, rates.raycast_per_s, build_seconds);
    csv << name << "," << index.NumTriangles() << "," << rates.closest_per_s << ","
        << rates.raycast_per_s << "," << build_seconds << "\n";
  };
  report("frustum_wedge", object, 0.0);
  const auto start = std::chrono::steady_clock::now();
  const SurfaceIndex field = HeightField(100);
  report("height field 100 x 100 x 2", field, SecondsSince(start));
  ThrowIfError(EnsureDirectory(arguments.out));
  ThrowIfError(WriteFileAtomically(arguments.out + "/scan_bench.csv", csv.str()), kExitFailure);
  std::printf("wrote %s/scan_bench.csv\n", arguments.out.c_str());
}

}  // namespace

void AddBenchScanCommand(CLI::App& bench) {
  auto arguments = std::make_shared<ScanBenchArguments>();
  CLI::App* command = bench.add_subcommand(
      "scan",
      "Speed of the scan simulator (1944 x 1200 rays of the CAD frustum) and of the "
      "SurfaceIndex queries");
  command->add_option("--repeats", arguments->repeats, "scans from random poses")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  command->add_option("--threads", arguments->threads, "threads of the scan simulator")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  command->add_option("--out", arguments->out, "output folder for scan_bench.csv")
      ->capture_default_str();
  command->callback([arguments] { RunScanBench(*arguments); });
}

}  // namespace robocal::cli
