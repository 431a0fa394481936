// Point-cloud files (point_cloud_io.h): binary PLY round trip, PLY and PCD
// as other tools write them, and bad files: one message naming the file,
// nothing printed by PCL.
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "robocal/point_cloud_io.h"

namespace robocal {
namespace {

class PointCloudIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("robocal_cloud_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& bytes) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  // Reads `path` expecting a failure whose message names the file and
  // contains `what`, and nothing on stderr.
  void ExpectFailure(const std::string& path, const std::string& what) {
    ::testing::internal::CaptureStderr();
    ::testing::internal::CaptureStdout();
    const auto cloud = ReadPointCloud(path);
    const std::string out = ::testing::internal::GetCapturedStdout();
    const std::string err = ::testing::internal::GetCapturedStderr();
    ASSERT_FALSE(cloud.ok()) << path;
    EXPECT_EQ(cloud.message().rfind(path + ": ", 0), 0u) << cloud.message();
    EXPECT_NE(cloud.message().find(what), std::string::npos) << cloud.message();
    EXPECT_EQ(cloud.message().find('\n'), std::string::npos) << cloud.message();
    EXPECT_EQ(err, "") << "PCL printed to stderr";
    EXPECT_EQ(out, "") << "PCL printed to stdout";
  }
  std::filesystem::path dir_;
};

TEST_F(PointCloudIoTest, BinaryPlyRoundTripIsBitExact) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal(0.0, 0.3);
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k < 5000; ++k) points.emplace_back(normal(rng), normal(rng), 0.5 + normal(rng));
  const std::string path = (dir_ / "cloud.ply").string();
  ASSERT_TRUE(WritePointCloudPly(path, points).ok());
  PointCloudReadInfo info;
  const auto read = ReadPointCloud(path, &info);
  ASSERT_TRUE(read.ok()) << read.message();
  ASSERT_EQ(read->size(), points.size());
  for (size_t k = 0; k < points.size(); ++k) EXPECT_EQ((*read)[k], points[k]) << k;
  EXPECT_EQ(info.points_in_file, points.size());
  EXPECT_EQ(info.invalid_dropped, 0u);
  // No temporary left beside it.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir_)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST_F(PointCloudIoTest, ReadsAsciiPlyAndPcdAndDropsNaN) {
  const std::string ply = Write("ascii.ply",
                                "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                "property float y\nproperty float z\nproperty uchar red\n"
                                "end_header\n0.5 0.25 1 0\n-1 2 3 7\n");
  const auto from_ply = ReadPointCloud(ply);
  ASSERT_TRUE(from_ply.ok()) << from_ply.message();
  ASSERT_EQ(from_ply->size(), 2u);
  EXPECT_EQ((*from_ply)[0], Eigen::Vector3d(0.5, 0.25, 1.0));
  EXPECT_EQ((*from_ply)[1], Eigen::Vector3d(-1.0, 2.0, 3.0));
  // NaN points (holes of an organised cloud) are dropped and counted.
  const std::string with_nan = (dir_ / "nan.ply").string();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(WritePointCloudPly(with_nan, {Eigen::Vector3d(nan, nan, nan), Eigen::Vector3d(1, 2, 3),
                                            Eigen::Vector3d(0, nan, 1)})
                  .ok());
  PointCloudReadInfo info;
  const auto valid = ReadPointCloud(with_nan, &info);
  ASSERT_TRUE(valid.ok()) << valid.message();
  ASSERT_EQ(valid->size(), 1u);
  EXPECT_EQ((*valid)[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(info.points_in_file, 3u);
  EXPECT_EQ(info.invalid_dropped, 2u);
  const std::string pcd = Write("cloud.pcd",
                                "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                                "POINTS 2\nDATA ascii\n0.125 0.5 0.75\n1 2 4\n");
  const auto from_pcd = ReadPointCloud(pcd);
  ASSERT_TRUE(from_pcd.ok()) << from_pcd.message();
  ASSERT_EQ(from_pcd->size(), 2u);
  EXPECT_EQ((*from_pcd)[1], Eigen::Vector3d(1.0, 2.0, 4.0));
}

TEST_F(PointCloudIoTest, BadFilesGiveOneLineNamingTheFile) {
  ExpectFailure((dir_ / "missing.ply").string(), "cannot open");
  ExpectFailure(Write("empty.ply", ""), "empty file");
  ExpectFailure(Write("empty.pcd", ""), "empty file");
  ExpectFailure(Write("text.ply", "this is not a point cloud\n"), "not a PLY file");
  ExpectFailure(Write("garbage.pcd", "garbage\x01\x02 more garbage\n"), "PCD header");
  const std::string pcd_header =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 100\nHEIGHT 1\n"
      "POINTS 100\nDATA binary\n";
  ExpectFailure(Write("truncated.pcd", pcd_header + std::string(600, '\0')), "truncated");
  ExpectFailure(Write("bad_size.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                "one entry per field");
  ExpectFailure(Write("no_data.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\n"), "no DATA");
  // Found by fuzzing (fuzz/corpus/point_cloud/pcd-float-field-of-size-3):
  // PCL reads a float of 3 bytes as garbage and allocated 100 TB.
  ExpectFailure(Write("float_size_3.pcd",
                      "FIELDS x y z\nSIZE 3 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                "field 1 has TYPE F and SIZE 3; expected SIZE 4 or 8");
  ExpectFailure(Write("int_size_3.pcd",
                      "FIELDS x y z\nSIZE 4 4 3\nTYPE F F U\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                "field 3 has TYPE U and SIZE 3; expected SIZE 1, 2, 4 or 8");
  // Also found by fuzzing (pcd-repeated-bare-size): PCL dereferenced null.
  ExpectFailure(Write("bare_size.pcd", "SIZE\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                "line 1: expected one entry per field after SIZE");
  ExpectFailure(Write("twice.pcd",
                      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                "line 5: WIDTH given twice");
  // Found by fuzzing (pcd-blank-line-in-the-header): PCL dereferenced null.
  ExpectFailure(Write("blank_line.pcd",
                      "\r\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n"),
                "line 1: expected a keyword or a '#' comment at the start of the line");
  // Found by fuzzing (fuzz/corpus/point_cloud/ply-vertex-count-beyond-the-file):
  // PCL allocated the declared rows (7.5 GB) before reading any.
  ExpectFailure(Write("huge_count.ply",
                      "ply\nformat ascii 1.0\nelement vertex 4999999999999999\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n0 0 0\n"),
                "truncated (the header declares 4999999999999999 rows");
  ExpectFailure(Write("huge_binary.ply",
                      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n" + std::string(24, '\0')),
                "truncated");
  ExpectFailure(Write("bad_count.ply",
                      "ply\nformat ascii 1.0\nelement vertex -3\nproperty float x\nend_header\n"),
                "line 3: expected \"element NAME COUNT\"");
  // Found by fuzzing (ply-element-without-properties): PCL looped over 5e15 empty rows.
  ExpectFailure(Write("no_property.ply",
                      "ply\nformat ascii 1.0\nelement junk 4999999999999999\nelement vertex 1\n"
                      "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n"),
                "an element declares rows but no property");
  ExpectFailure(Write("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 1\n"), "no end_header");
  ExpectFailure(Write("cloud.xyz", "1 2 3\n"), "expected a point-cloud file ending in .ply or .pcd");
  ExpectFailure(Write("no_xyz.ply",
                      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\n"
                      "property float b\nend_header\n1 2\n"),
                "x, y, z");
  ExpectFailure(Write("all_nan.ply",
                      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\nnan nan nan\n"),
                "no valid points");
  // A binary PLY cut in the middle of its data.
  std::vector<Eigen::Vector3d> points(100, Eigen::Vector3d(0.1, 0.2, 0.3));
  const std::string whole = (dir_ / "whole.ply").string();
  ASSERT_TRUE(WritePointCloudPly(whole, points).ok());
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ExpectFailure(Write("truncated.ply", bytes.substr(0, bytes.size() - 1000)), "");
  ExpectFailure(Write("header_only.ply", bytes.substr(0, bytes.find("end_header"))), "");
}

// PCL's readers crash on some garbage (a PCD header of random bytes did);
// mutated headers and cut data must give a cloud or one error line, never a
// crash or console output.
TEST_F(PointCloudIoTest, MutatedFilesGiveACloudOrOneLine) {
  std::mt19937_64 rng(17);
  const std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                          "WIDTH 10\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 10\nDATA binary\n" +
                          std::string(120, '\x01');
  const std::string ply_path = (dir_ / "base.ply").string();
  ASSERT_TRUE(WritePointCloudPly(ply_path, std::vector<Eigen::Vector3d>(10, Eigen::Vector3d(1, 2, 3))).ok());
  std::ifstream in(ply_path, std::ios::binary);
  const std::string ply((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t ply_header = ply.find("end_header") + 11;
  for (int trial = 0; trial < 60; ++trial) {
    const bool is_pcd = trial % 2 == 0;
    std::string bytes = is_pcd ? pcd : ply;
    const size_t header = is_pcd ? pcd.find("DATA") + 12 : ply_header;
    std::uniform_int_distribution<size_t> position(3, header - 1);
    std::uniform_int_distribution<int> printable(32, 126);
    if (trial % 3 == 0) {
      bytes.resize(std::uniform_int_distribution<size_t>(3, bytes.size() - 1)(rng));
    } else {
      for (int k = 0; k < 3; ++k) bytes[position(rng)] = static_cast<char>(printable(rng));
    }
    const std::string path = Write("mutated" + std::to_string(trial) + (is_pcd ? ".pcd" : ".ply"), bytes);
    ::testing::internal::CaptureStderr();
    const auto cloud = ReadPointCloud(path);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << path;
    if (!cloud.ok()) {
      EXPECT_EQ(cloud.message().rfind(path + ": ", 0), 0u) << cloud.message();
      EXPECT_EQ(cloud.message().find('\n'), std::string::npos) << cloud.message();
    }
  }
}

TEST_F(PointCloudIoTest, WriteFailureLeavesNothing) {
  const std::string path = (dir_ / "no_such_folder" / "cloud.ply").string();
  EXPECT_FALSE(WritePointCloudPly(path, {Eigen::Vector3d::Zero()}).ok());
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(BoundingBoxExtentTest, IsMaxMinusMinPerAxis) {
  EXPECT_EQ(BoundingBoxExtent({}), Eigen::Vector3d::Zero());
  EXPECT_EQ(BoundingBoxExtent({Eigen::Vector3d(1, -2, 3), Eigen::Vector3d(-1, 4, 3.5)}),
            Eigen::Vector3d(2, 6, 0.5));
}

}  // namespace
}  // namespace robocal
