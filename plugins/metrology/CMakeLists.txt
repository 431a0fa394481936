# External metrology, the third sensor kind (docs/plugins.md "What a new
# sensor kind touches"): a laser tracker / total station measuring reflector
# positions, or a 6-DOF tracker measuring a tool body's pose.
#
#   robocal_plugin_metrology   the sensor plugin (its "sensor" object, parameter layout)
#   robocal_metrology          the kind: dataset and CSV readers, the cost on the pose
#                              chain, the Gauss-Markov calibration, simulator, evaluation,
#                              discovery observations
#   robocal_metrology_kind     its entry in the sensor-kind registry (OBJECT library, so
#                              that its static registration reaches the executable):
#                              `robocal simulate|calibrate|evaluate|discover` and
#                              `robocal import metrology-csv` hand its files to it
#   robocal_metrology_tests    its tests (Metrology*)
#
# The kind's cost is built on libcal's one pose chain and its adjustment ends
# in the one FinishResult; both are libcal-internal headers
# (libcal/adjustment/src), so this folder reads them from there, as the
# dataset's robot-section reader (libcal/scene/src/dataset_internal.h).
robocal_add_plugin(metrology
  SOURCES metrology_plugin.cc metrology_sensor.cc
  LIBRARIES nlohmann_json::nlohmann_json)

add_library(robocal_metrology STATIC
  metrology_sensor.cc
  metrology_noise.cc
  metrology_csv.cc
  metrology_dataset.cc
  metrology_cost.cc
  metrology_calibration.cc
  metrology_gross_errors.cc
  metrology_simulation.cc
  metrology_evaluation.cc
  metrology_discovery.cc
  metrology_figure.cc
)
# The registry entry; app/CMakeLists.txt links every target listed in the
# global property ROBOCAL_SENSOR_KINDS into robocal.
add_library(robocal_metrology_kind OBJECT metrology_kind.cc)
target_link_libraries(robocal_metrology_kind PUBLIC robocal_metrology)
robocal_enable_warnings(robocal_metrology_kind)
set_property(GLOBAL APPEND PROPERTY ROBOCAL_SENSOR_KINDS robocal_metrology_kind)
target_include_directories(robocal_metrology PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(robocal_metrology PRIVATE ${PROJECT_SOURCE_DIR}/libcal/adjustment/src
                           ${PROJECT_SOURCE_DIR}/libcal/scene/src)
target_link_libraries(robocal_metrology PUBLIC robocal::cal nlohmann_json::nlohmann_json)
robocal_enable_warnings(robocal_metrology)
robocal_exclude_from_ubsan(metrology_cost.cc)
# The kind's own scenarios: found here in the build tree, installed beside share/scenarios.
set_source_files_properties(metrology_simulation.cc PROPERTIES COMPILE_DEFINITIONS
  "ROBOCAL_METROLOGY_SCENARIO_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/scenarios\"")
if(DEFINED ROBOCAL_SHARE_INSTALL_DIR)
  install(FILES scenarios/metrology_tracker.json scenarios/metrology_6dof.json DESTINATION ${ROBOCAL_SHARE_INSTALL_DIR}/scenarios)
endif()

if(ROBOCAL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(robocal_metrology_tests
    tests/metrology_test_util.cc
    tests/test_metrology_cost.cc
    tests/test_metrology_recovery.cc
    tests/test_metrology_statistics.cc
    tests/test_metrology_gross_errors.cc
    tests/test_metrology_dataset.cc
    tests/test_metrology_csv.cc
    tests/test_metrology_evaluation.cc
    tests/test_metrology_discovery.cc
    tests/test_metrology_figure.cc
  )
  target_link_libraries(robocal_metrology_tests PRIVATE robocal_metrology GTest::gtest
                        GTest::gtest_main)
  target_include_directories(robocal_metrology_tests PRIVATE ${PROJECT_SOURCE_DIR}/libcal/adjustment/src
                             ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(robocal_metrology_tests PRIVATE
    "ROBOCAL_METROLOGY_TEST_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/tests\"")
  robocal_enable_warnings(robocal_metrology_tests)
  gtest_discover_tests(robocal_metrology_tests DISCOVERY_TIMEOUT 60)
endif()

# The command line end to end (ctest -R cli.metrology).
if(ROBOCAL_BUILD_TESTS)
  add_test(NAME cli.metrology
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/cli_metrology.sh $<TARGET_FILE:robocal>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endif()
