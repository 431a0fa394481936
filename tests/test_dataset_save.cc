// SaveDataset: write -> LoadDataset gives the same dataset back, and the
// write is atomic (docs/dataset-format.md "Writing").
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "dataset_test_util.h"
#include "robocal/dataset.h"
#include "robocal/file_io.h"
#include "robocal/robot_io.h"

namespace robocal {
namespace {

using dataset_test::ScratchFolder;
using dataset_test::TestDataFile;
using dataset_test::WriteText;

// A dataset that uses every field SaveDataset writes: a prismatic joint,
// control points with and without radius, weights, time stamps, station
// names, an image capture (with detected points, which are not written),
// and job options.
Dataset EveryFieldDataset(const std::filesystem::path& folder) {
  Dataset dataset;
  const StatusOr<RobotModel> robot = LoadRobotModelByName("ur5e_on_linear_track");
  EXPECT_TRUE(robot.ok()) << robot.message();
  if (robot.ok()) dataset.robot = *robot;
  dataset.sensor.plugin = "camera";
  dataset.sensor.image_width = 2448;
  dataset.sensor.image_height = 2440;
  dataset.sensor.distortion = "polynomial";
  dataset.sensor.start = {{"c", 0.012}, {"K1", 0.0}, {"K2", 0.0}, {"K3", 0.0}, {"P1", 0.0},
                          {"P2", 0.0},  {"sx", 3.45e-6}, {"sy", 3.45e-6}, {"cx", 1224.0},
                          {"cy", 1220.0}};
  dataset.sensor.config_json = R"({"plugin": "camera", "newton_tolerance_m": 1e-12})";
  dataset.target.plugin = "halcon_circles";
  dataset.target.definition_file = WriteText(folder / "targets" / "plate.json", "{}\n");
  for (int id = 0; id < 12; ++id) {
    ControlPoint point;
    point.id = 100 + id;
    point.p_w = Eigen::Vector3d(0.01 * (id % 4) + 1e-17, 0.0123456789012345 * (id / 4), 0.0);
    point.radius = id % 2 == 0 ? 0.0025 : 0.0;
    dataset.target.control_points.push_back(point);
  }
  const std::string image = WriteText(folder / "images" / "0001.pgm", "P5 1 1 255\n\x80");
  for (int l = 0; l < 2; ++l) {
    Station station;
    station.name = l == 0 ? "left" : "";
    for (int k = 0; k < 3; ++k) {
      Capture capture;
      capture.joints = std::vector<double>{0.123456789 * k, 0.1, -1.7 + l, -1.4, -1.6, 1.5 + k, 0.05};
      if (k == 1) capture.time_s = 12.5 + l;
      capture.source = k == 2 ? ObservationSource::kImage : ObservationSource::kPoints;
      if (k == 2) capture.image_file = image;
      for (int j = 0; j < 5; ++j) {
        ImagePoint point;
        point.id = 100 + (j + k) % 12;
        point.p_i = Eigen::Vector2d(100.0 / 3.0 * (j + 1), 1234.56789012345 - j * M_PI);
        capture.points.push_back(point);
        if (k == 0) capture.point_weights.push_back(0.25 + j);
      }
      station.captures.push_back(capture);
    }
    dataset.stations.push_back(station);
  }
  dataset.options.fix = {"joint2.beta", "camera.sy"};
  dataset.options.free = {"joint1.theta"};
  return dataset;
}

void ExpectSameRobot(const RobotModel& a, const RobotModel& b) {
  EXPECT_EQ(a.name, b.name);
  ASSERT_EQ(a.NumJoints(), b.NumJoints());
  for (int i = 0; i < a.NumJoints(); ++i) {
    EXPECT_EQ(a.joints[i].type, b.joints[i].type) << i;
    EXPECT_EQ(a.joints[i].d, b.joints[i].d) << i;
    EXPECT_EQ(a.joints[i].a, b.joints[i].a) << i;
    EXPECT_NEAR(a.joints[i].theta, b.joints[i].theta, 1e-15) << i;  // written in degrees
    EXPECT_NEAR(a.joints[i].alpha, b.joints[i].alpha, 1e-15) << i;
    EXPECT_NEAR(a.joints[i].beta, b.joints[i].beta, 1e-15) << i;
  }
}

TEST(DatasetSave, RoundTripKeepsEveryField) {
  const std::filesystem::path folder = ScratchFolder();
  const Dataset original = EveryFieldDataset(folder);
  const std::string path = (folder / "saved.json").string();
  const Status saved = SaveDataset(original, path);
  ASSERT_TRUE(saved.ok()) << saved.message();
  const StatusOr<Dataset> back = LoadDataset(path);
  ASSERT_TRUE(back.ok()) << back.message();

  ExpectSameRobot(original.robot, back->robot);
  EXPECT_EQ(back->sensor.plugin, "camera");
  EXPECT_EQ(back->sensor.image_width, 2448);
  EXPECT_EQ(back->sensor.image_height, 2440);
  EXPECT_EQ(back->sensor.distortion, "polynomial");
  EXPECT_EQ(back->sensor.start, original.sensor.start);
  // Plugin-specific keys of the sensor object survive.
  EXPECT_EQ(nlohmann::json::parse(back->sensor.config_json).at("newton_tolerance_m"), 1e-12);
  EXPECT_EQ(back->target.plugin, "halcon_circles");
  EXPECT_EQ(back->target.definition_file, original.target.definition_file);
  ASSERT_EQ(back->target.control_points.size(), original.target.control_points.size());
  for (size_t i = 0; i < original.target.control_points.size(); ++i) {
    EXPECT_EQ(back->target.control_points[i].id, original.target.control_points[i].id);
    EXPECT_EQ(back->target.control_points[i].p_w, original.target.control_points[i].p_w);
    EXPECT_EQ(back->target.control_points[i].radius, original.target.control_points[i].radius);
  }
  ASSERT_EQ(back->stations.size(), 2u);
  EXPECT_EQ(back->stations[0].name, "left");
  EXPECT_EQ(back->stations[1].name, "");
  for (size_t l = 0; l < 2; ++l) {
    ASSERT_EQ(back->stations[l].captures.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      const Capture& a = original.stations[l].captures[k];
      const Capture& b = back->stations[l].captures[k];
      EXPECT_EQ(*a.joints, *b.joints);  // SI, bit-exact
      EXPECT_EQ(a.time_s, b.time_s);
      EXPECT_EQ(a.source, b.source);
      if (a.source == ObservationSource::kImage) {
        // Written as "image": the detected points are not written.
        EXPECT_EQ(a.image_file, b.image_file);
        EXPECT_TRUE(b.points.empty());
        continue;
      }
      ASSERT_EQ(a.points.size(), b.points.size());
      for (size_t j = 0; j < a.points.size(); ++j) {
        EXPECT_EQ(a.points[j].id, b.points[j].id);
        EXPECT_EQ(a.points[j].p_i, b.points[j].p_i);
      }
      EXPECT_EQ(a.point_weights, b.point_weights);
    }
  }
  EXPECT_EQ(back->options.fix, original.options.fix);
  EXPECT_EQ(back->options.free, original.options.free);

  // Files below the dataset's folder are written relative to it.
  const nlohmann::json text = nlohmann::json::parse(*ReadTextFile(path));
  EXPECT_EQ(text.at("target").at("definition"), "targets/plate.json");
  EXPECT_EQ(text.at("stations").at(0).at("captures").at(2).at("image"), "images/0001.pgm");
}

TEST(DatasetSave, RoundTripOfTheExamplesIsAFixedPoint) {
  const std::filesystem::path folder = ScratchFolder();
  for (const char* name : {"minimal_points_dataset.json", "hand_eye_only_dataset.json",
                           "cloud_dataset.json"}) {
    const StatusOr<Dataset> first = LoadDataset(TestDataFile(name));
    ASSERT_TRUE(first.ok()) << first.message();
    const std::string once = (folder / (std::string("once_") + name)).string();
    const std::string twice = (folder / (std::string("twice_") + name)).string();
    ASSERT_TRUE(SaveDataset(*first, once).ok());
    const StatusOr<Dataset> second = LoadDataset(once);
    ASSERT_TRUE(second.ok()) << second.message();
    ASSERT_TRUE(SaveDataset(*second, twice).ok());
    EXPECT_EQ(*ReadTextFile(once), *ReadTextFile(twice)) << name;
    EXPECT_EQ(second->NumCaptures(), first->NumCaptures());
    EXPECT_EQ(second->NumPoints(), first->NumPoints());
    EXPECT_EQ(second->HandEyeOnly(), first->HandEyeOnly());
    for (size_t k = 0; k < first->stations[0].captures.size(); ++k) {
      const Capture& a = first->stations[0].captures[k];
      const Capture& b = second->stations[0].captures[k];
      EXPECT_EQ(a.cloud_file, b.cloud_file);  // absolute: outside the folder
      if (a.T_b_t) {
        // Written as (tx, ty, tz, alpha_deg, beta_deg, gamma_deg).
        EXPECT_LT((a.T_b_t->rotation - b.T_b_t->rotation).norm(), 1e-14);
        EXPECT_LT((a.T_b_t->translation - b.T_b_t->translation).norm(), 1e-15);
      } else {
        ASSERT_TRUE(b.joints.has_value());
        for (size_t i = 0; i < a.joints->size(); ++i) {
          EXPECT_EQ((*a.joints)[i], (*b.joints)[i]);
        }
      }
    }
  }
}

TEST(DatasetSave, FailedWriteLeavesNothingBehind) {
  const std::filesystem::path folder = ScratchFolder();
  const StatusOr<Dataset> dataset = LoadDataset(TestDataFile("minimal_points_dataset.json"));
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  const std::string missing_folder = (folder / "no_such_folder" / "out.json").string();
  const Status status = SaveDataset(*dataset, missing_folder);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message().rfind(missing_folder + ": cannot open for writing", 0), 0u)
      << status.message();
  EXPECT_TRUE(std::filesystem::is_empty(folder));
}

TEST(DatasetSave, OverwritesAtomicallyWithoutTemporaryFiles) {
  const std::filesystem::path folder = ScratchFolder();
  const StatusOr<Dataset> dataset = LoadDataset(TestDataFile("minimal_points_dataset.json"));
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  const std::string path = WriteText(folder / "out.json", "old content");
  ASSERT_TRUE(SaveDataset(*dataset, path).ok());
  ASSERT_TRUE(LoadDataset(path).ok());
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().filename(), "out.json");
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(FileIo, ReadTextFileNamesTheFile) {
  const std::filesystem::path folder = ScratchFolder();
  const StatusOr<std::string> missing = ReadTextFile((folder / "nope.txt").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.message(), (folder / "nope.txt").string() + ": cannot open: No such file or directory");
  const StatusOr<std::string> directory = ReadTextFile(folder.string());
  ASSERT_FALSE(directory.ok());
  EXPECT_EQ(directory.message(), folder.string() + ": cannot open: is a directory");
  const std::string path = WriteText(folder / "a.txt", "line 1\nline 2\n");
  EXPECT_EQ(*ReadTextFile(path), "line 1\nline 2\n");
}

}  // namespace
}  // namespace robocal
