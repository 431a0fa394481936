// Shared helpers of the dataset tests: the example datasets of tests/data and
// a scratch folder per test.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include "test_paths.h"

namespace robocal::dataset_test {

inline std::string TestDataFile(const std::string& name) {
  return std::string(robocal::test_paths::DataDir()) + "/" + name;
}

inline nlohmann::json ReadJsonFile(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
}

// A fresh, empty folder named after the running test.
inline std::filesystem::path ScratchFolder() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path folder = std::filesystem::path(::testing::TempDir()) /
                                       (std::string("robocal_") + info->test_suite_name() + "_" +
                                        info->name());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline std::string WriteText(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path) << text;
  return path.string();
}

}  // namespace robocal::dataset_test
