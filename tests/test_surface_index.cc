// SurfaceIndex (surface_index.h) against brute force: Closest and Raycast
// over a mesh of thousands of triangles, random queries with a printed seed.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "robocal/surface_index.h"

namespace robocal {
namespace {

// A wavy height field z = h(x, y) over [-0.1, 0.1]^2 (n x n cells, two
// triangles each), every cell its own face, and every third face unused.
struct TestMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> triangle_face;
  std::vector<SurfaceIndex::Face> faces;
};

TestMesh WavyMesh(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.01, 0.01);
  TestMesh mesh;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = -0.1 + 0.2 * i / n, y = -0.1 + 0.2 * j / n;
      mesh.vertices.emplace_back(x, y, 0.02 * std::sin(30.0 * x) * std::cos(20.0 * y) + jitter(rng));
    }
  }
  const auto at = [n](int i, int j) { return i * (n + 1) + j; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      for (const Eigen::Vector3i& t : {Eigen::Vector3i(at(i, j), at(i + 1, j), at(i + 1, j + 1)),
                                       Eigen::Vector3i(at(i, j), at(i + 1, j + 1), at(i, j + 1))}) {
        const Eigen::Vector3d& a = mesh.vertices[t[0]];
        const Eigen::Vector3d normal =
            (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).normalized();
        mesh.triangle_face.push_back(static_cast<int>(mesh.faces.size()));
        mesh.faces.push_back({normal, normal.dot(a), mesh.faces.size() % 3 != 0});
        mesh.triangles.push_back(t);
      }
    }
  }
  return mesh;
}

// The brute-force answers the index must reproduce.
double BruteForceDistance(const TestMesh& mesh, const Eigen::Vector3d& p, bool used_only,
                          int* triangle) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (used_only && !mesh.faces[mesh.triangle_face[t]].used) continue;
    const Eigen::Vector3i& k = mesh.triangles[t];
    const double d = (ClosestPointOnTriangle(p, mesh.vertices[k[0]], mesh.vertices[k[1]],
                                             mesh.vertices[k[2]]) - p).norm();
    if (d < best) {
      best = d;
      *triangle = static_cast<int>(t);
    }
  }
  return best;
}

TEST(SurfaceIndexTest, ClosestPointOnTriangleIsNoFartherThanAnyPointOfTheTriangle) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), share(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Vector3d a(unit(rng), unit(rng), unit(rng)), b(unit(rng), unit(rng), unit(rng)),
        c(unit(rng), unit(rng), unit(rng)), p(2 * unit(rng), 2 * unit(rng), 2 * unit(rng));
    const Eigen::Vector3d q = ClosestPointOnTriangle(p, a, b, c);
    // q lies on the triangle: barycentric weights in [0, 1].
    const Eigen::Vector3d normal = (b - a).cross(c - a);
    EXPECT_NEAR(normal.normalized().dot(q - a), 0.0, 1e-12);
    const double distance = (q - p).norm();
    for (int k = 0; k < 200; ++k) {
      double r1 = share(rng), r2 = share(rng);
      if (r1 + r2 > 1.0) { r1 = 1.0 - r1; r2 = 1.0 - r2; }
      EXPECT_LE(distance, (a + r1 * (b - a) + r2 * (c - a) - p).norm() + 1e-12);
    }
  }
}

TEST(SurfaceIndexTest, ClosestAgreesWithBruteForceOnRandomQueries) {
  const TestMesh mesh = WavyMesh(40, 11);  // 3200 triangles
  const SurfaceIndex index(mesh.vertices, mesh.triangles, mesh.triangle_face, mesh.faces);
  ASSERT_EQ(index.NumTriangles(), 3200);
  std::mt19937_64 rng(12);  // seed printed by the test name's data: 12
  std::uniform_real_distribution<double> xy(-0.15, 0.15), z(-0.06, 0.06);
  for (int query = 0; query < 2000; ++query) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    for (bool used_only : {false, true}) {
      int expected_triangle = -1;
      const double expected = BruteForceDistance(mesh, p, used_only, &expected_triangle);
      SurfaceIndex::ClosestOptions options;
      options.used_faces_only = used_only;
      const auto hit = index.Closest(p, options);
      ASSERT_TRUE(hit.has_value());
      EXPECT_NEAR(hit->distance, expected, 1e-15) << "query " << query;
      EXPECT_NEAR((hit->closest_point - p).norm(), hit->distance, 1e-15);
      EXPECT_EQ(hit->face, mesh.triangle_face[hit->triangle]);
      if (used_only) {
        EXPECT_TRUE(mesh.faces[hit->face].used);
      }
      const SurfaceIndex::Face& face = mesh.faces[hit->face];
      EXPECT_NEAR(hit->plane_distance, face.normal_w.dot(p) - face.offset, 1e-15);
      // With a max distance just below / above the true one.
      options.max_distance = expected * 0.999;
      EXPECT_FALSE(index.Closest(p, options).has_value()) << "query " << query;
      options.max_distance = expected * 1.001 + 1e-12;
      EXPECT_TRUE(index.Closest(p, options).has_value()) << "query " << query;
    }
  }
}

TEST(SurfaceIndexTest, RaycastAgreesWithBruteForceOnRandomRays) {
  const TestMesh mesh = WavyMesh(40, 21);
  const SurfaceIndex index(mesh.vertices, mesh.triangles, mesh.triangle_face, mesh.faces);
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0;
  for (int query = 0; query < 2000; ++query) {
    const Eigen::Vector3d origin(0.3 * unit(rng), 0.3 * unit(rng), 0.3 + 0.2 * unit(rng));
    const Eigen::Vector3d target(0.12 * unit(rng), 0.12 * unit(rng), 0.05 * unit(rng));
    const Eigen::Vector3d direction = (target - origin) * (query % 2 == 0 ? 1.0 : 3.7);
    // Brute force: the smallest t > 0 over all triangles, by solving
    // origin + t d = a + u (b - a) + v (c - a) with a 3 x 3 solve.
    double expected = std::numeric_limits<double>::infinity();
    int expected_triangle = -1;
    for (size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Eigen::Vector3d& a = mesh.vertices[mesh.triangles[t][0]];
      Eigen::Matrix3d system;
      system << -direction, mesh.vertices[mesh.triangles[t][1]] - a,
          mesh.vertices[mesh.triangles[t][2]] - a;
      if (std::abs(system.determinant()) < 1e-18) continue;
      const Eigen::Vector3d tuv = system.inverse() * (origin - a);
      if (tuv[0] > 0.0 && tuv[1] >= 0.0 && tuv[2] >= 0.0 && tuv[1] + tuv[2] <= 1.0 &&
          tuv[0] < expected) {
        expected = tuv[0];
        expected_triangle = static_cast<int>(t);
      }
    }
    const auto hit = index.Raycast(origin, direction);
    ASSERT_EQ(hit.has_value(), expected_triangle >= 0) << "query " << query;
    if (!hit) continue;
    ++hits;
    EXPECT_NEAR(hit->t, expected, 1e-9) << "query " << query;
    EXPECT_EQ(hit->face, mesh.triangle_face[hit->triangle]);
    // t_max just before the hit: nothing.
    EXPECT_FALSE(index.Raycast(origin, direction, 0.0, expected * (1 - 1e-9)).has_value());
  }
  EXPECT_GT(hits, 1000);  // most rays aim at the surface's box
}

TEST(SurfaceIndexTest, RefusesInconsistentInput) {
  const TestMesh mesh = WavyMesh(2, 1);
  std::vector<int> short_faces(mesh.triangle_face.begin(), mesh.triangle_face.end() - 1);
  EXPECT_THROW(SurfaceIndex(mesh.vertices, mesh.triangles, short_faces, mesh.faces),
               std::logic_error);
  std::vector<Eigen::Vector3i> bad = mesh.triangles;
  bad[0][1] = 1000;
  EXPECT_THROW(SurfaceIndex(mesh.vertices, bad, mesh.triangle_face, mesh.faces), std::logic_error);
}

}  // namespace
}  // namespace robocal
