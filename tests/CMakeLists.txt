# The test suite: one GoogleTest executable with explicit sources grouped by
# concept, plus command-line tests (tests/cli/*.sh) run through ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

set(TEST_CORE_SOURCES
  test_rigid3.cc
)
set(TEST_KINEMATICS_SOURCES
)
set(TEST_CAMERA_SOURCES
)
set(TEST_PLUGIN_SOURCES
)
set(TEST_DATASET_SOURCES
)
set(TEST_ADJUSTMENT_SOURCES
)
set(TEST_SIMULATION_SOURCES
)
set(TEST_DETECTION_SOURCES
)
set(TEST_RENDERING_SOURCES
)

add_executable(robocal_tests
  ${TEST_CORE_SOURCES}
  ${TEST_KINEMATICS_SOURCES}
  ${TEST_CAMERA_SOURCES}
  ${TEST_PLUGIN_SOURCES}
  ${TEST_DATASET_SOURCES}
  ${TEST_ADJUSTMENT_SOURCES}
  ${TEST_SIMULATION_SOURCES}
  ${TEST_DETECTION_SOURCES}
  ${TEST_RENDERING_SOURCES}
)
target_link_libraries(robocal_tests PRIVATE cal GTest::gtest GTest::gtest_main
                      ${OpenCV_LIBS} nlohmann_json::nlohmann_json)
target_compile_definitions(robocal_tests PRIVATE
  ROBOCAL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ROBOCAL_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  ROBOCAL_BINARY_DIR="${PROJECT_BINARY_DIR}")
robocal_enable_warnings(robocal_tests)
# The plugins must be built before the tests that load them.
add_dependencies(robocal_tests robocal_plugin_camera robocal_plugin_structured_light
  robocal_plugin_halcon_circles robocal_plugin_apriltag_board robocal_plugin_cad_frustum)
gtest_discover_tests(robocal_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "ROBOCAL_PLUGIN_PATH=")

# Command-line tests: tests/cli/<name>.sh, each run as `bash script ROBOCAL_EXE`.
set(CLI_TESTS
)
foreach(script ${CLI_TESTS})
  get_filename_component(test_name ${script} NAME_WE)
  add_test(NAME cli.${test_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script} $<TARGET_FILE:robocal>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
