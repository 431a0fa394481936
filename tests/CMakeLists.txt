# The test suite: one GoogleTest executable with explicit sources grouped by
# concept, plus command-line tests (tests/cli/*.sh) run through ctest.
find_package(GTest REQUIRED)
# urdfdom (liburdfdom-dev): an independent URDF reader for test_urdf_robot.cc.
find_package(urdfdom REQUIRED)
include(GoogleTest)

# Shared helpers (tests/support/): gradient checks; cli_preamble.sh for tests/cli.
set(TEST_SUPPORT_SOURCES
  support/gradient_check.cc
  support/parameter_errors.cc
  test_paths.cc
)
set(TEST_CORE_SOURCES
  test_rigid3.cc
)
set(TEST_KINEMATICS_SOURCES
  test_kinematics.cc
  test_kinematics_by_hand.cc
  test_parameter_selection.cc
  test_inverse_kinematics.cc
  test_robot_io.cc
  test_joint_coupling.cc  # coupled joints: q = C r + q0
  test_urdf_robot.cc
  test_export.cc
)
# Import of other tools' data sets (renders and calibrates a simulated cell).
set(TEST_INTEROP_SOURCES
  hand_eye_cell_test_util.cc
  test_industrial_calibration_import.cc
  test_poses_csv_import.cc
)
set(TEST_CAMERA_SOURCES
  test_camera_model.cc
)
set(TEST_PLUGIN_SOURCES
  test_plugin_registry.cc
  test_sensor_kind_registry.cc
  test_cad_frustum_plugin.cc
  test_report_render.cc
  test_report_figures.cc
  test_discovery_figures.cc
  test_report_scans.cc
  test_progress.cc
)
set(TEST_DATASET_SOURCES
  test_dataset.cc
  test_dataset_errors.cc
  test_dataset_save.cc
  test_dataset_schema.cc
  test_output_paths.cc
)
set(TEST_ADJUSTMENT_SOURCES
  support/synthetic_scene.cc
  support/discovery_baseline.cc
  test_f_distribution.cc
  test_reprojection_cost.cc
  test_calibration.cc
  test_parameter_blocks.cc
  test_extension_block.cc
  test_camera_calibration_pipeline.cc
  test_run_calibration.cc
  test_gross_errors.cc
  test_capture_level_test.cc  # issue 25: a whole image shifted, rotated, rescaled
  test_discovery_cross_validation.cc  # issue 21: one-step cross-validation against refits
  test_data_snooping.cc
  test_convergence.cc
  test_adjustment_pinning.cc
  test_compressed_term_cost.cc  # issue 25 item 6: the solve holds n + 1 rows per term
  test_pointwise_robust_cost.cc  # issue 25 item 6: the robust start without a pose chain per point
  test_degeneracy.cc
  test_initialization.cc
  test_result_io.cc
  support/synthetic_scan_scene.cc
  test_scan_plane_cost.cc
  test_scan_calibration.cc
  test_scan_calibration_statistics.cc
  test_scan_point_selection.cc
  test_discovery.cc
  test_discovery_loop.cc
  test_gravity_regressor.cc
  test_local_structure.cc
  test_discovery_effects.cc
  # The independent truth generator of bench independent-world.
  test_independent_world.cc
  ${PROJECT_SOURCE_DIR}/app/benches/independent_world.cc
)
set(TEST_SIMULATION_SOURCES
  simulation_test_util.cc
  test_system_state.cc
  test_simulator.cc
  test_evaluation.cc
  test_calibration_statistics.cc
  test_urdf_recovery.cc  # robots from URDF: 7-axis arms, the SCARA
  test_coupled_recovery.cc  # coupled joints through the dataset file
  test_scan_evaluation.cc
)
set(TEST_DETECTION_SOURCES
  halcon_circles_test_util.cc
  test_halcon_circles.cc
  test_halcon_circles_border.cc
  test_halcon_circles_real.cc  # tests/data/ros-industrial-10x10
  test_image_pipeline.cc
)
set(TEST_SCAN_SOURCES
  test_surface_index.cc
  test_point_cloud_io.cc
  test_cad_mesh_files.cc
  test_scan_simulator.cc
)
set(TEST_MATCHING_SOURCES
  support/synthetic_scan.cc
  support/synthetic_scan_views.cc
  test_scan_matching.cc
  test_scan_pipeline_robustness.cc  # the whole 3D pipeline: 2 mm noise, free depth scale
  test_scan_noise_from_data.cc  # the sensor sigma from the scans (issue 25)
)
set(TEST_RENDERING_SOURCES
  test_image_renderer.cc
  test_apriltag_board.cc
  test_apriltag_range.cc  # beside OpenCV's ArUco detector: opencv_aruco below
  test_opencv_boards.cc
)

add_executable(robocal_tests
  ${TEST_SUPPORT_SOURCES}
  ${TEST_CORE_SOURCES}
  ${TEST_KINEMATICS_SOURCES}
  ${TEST_CAMERA_SOURCES}
  ${TEST_PLUGIN_SOURCES}
  ${TEST_DATASET_SOURCES}
  ${TEST_ADJUSTMENT_SOURCES}
  ${TEST_SIMULATION_SOURCES}
  ${TEST_DETECTION_SOURCES}
  ${TEST_RENDERING_SOURCES}
  ${TEST_INTEROP_SOURCES}
  ${TEST_SCAN_SOURCES}
  ${TEST_MATCHING_SOURCES}
)
target_link_libraries(robocal_tests PRIVATE cal GTest::gtest GTest::gtest_main
                      ${OpenCV_LIBS} opencv_aruco nlohmann_json::nlohmann_json yaml-cpp ${CMAKE_DL_LIBS}
                      ${urdfdom_LIBRARIES})
target_include_directories(robocal_tests SYSTEM PRIVATE ${urdfdom_INCLUDE_DIRS})
# The absolute folders of this checkout go into test_paths.cc only: every other
# test source then compiles identically in every clone (ccache hits).
set(ROBOCAL_TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
set_source_files_properties(test_paths.cc PROPERTIES COMPILE_DEFINITIONS
  "ROBOCAL_TEST_DATA_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/data\";ROBOCAL_SHARED_DIR=\"${PROJECT_SOURCE_DIR}/../shared\";ROBOCAL_BINARY_DIR=\"${PROJECT_BINARY_DIR}\";ROBOCAL_TEST_PLUGIN_DIR=\"${ROBOCAL_TEST_PLUGIN_DIR}\"")
robocal_enable_warnings(robocal_tests)
# The plugins must be built before the tests that load them.
add_dependencies(robocal_tests robocal_plugin_camera robocal_plugin_structured_light
  robocal_plugin_halcon_circles robocal_plugin_apriltag_board robocal_plugin_cad_frustum
  robocal_plugin_opencv_boards)
gtest_discover_tests(robocal_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "ROBOCAL_PLUGIN_PATH=")

# An independent reader of the exported files (tinyxml2, yaml-cpp,
# cv::FileStorage; no libcal code) for cli.export_hand_eye_only.
add_executable(robocal_export_reader support/export_reader.cc)
target_link_libraries(robocal_export_reader PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json
                      yaml-cpp tinyxml2::tinyxml2 ${OpenCV_LIBS})
robocal_enable_warnings(robocal_export_reader)
add_dependencies(robocal_tests robocal_export_reader)

# Command-line tests: tests/cli/<name>.sh, each run as `bash script ROBOCAL_EXE`.
set(CLI_TESTS
  simulate_evaluate.sh
  dataset_errors.sh
  help_and_failures.sh
  plugins_list.sh
  plugin_template.sh
  report_render.sh
  report_page.sh
  report_parallel.sh
  concurrent_outputs.sh
  report_scans.sh
  detect_images.sh
  calibrate_run.sh
  image_pipeline.sh
  bench_detect_apriltag.sh
  evaluate_real_flow.sh
  export.sh
  stdout_output.sh
  output_safety.sh
  import_industrial_calibration.sh
  install_run.sh
  deb_package.sh
  simulate_3d.sh
  plugins_on_demand.sh
  stderr_one_line.sh
  fingerprints.sh
  validate_agrees.sh
  discover_flow.sh
  discover_images.sh
  bench_discover_csv.sh
  discover_time_scan.sh
  scan_pipeline.sh
  scan_pipeline_noise_free.sh
  bench_paper_3d_real.sh
  urdf_robot.sh
  board_pipeline.sh
)
foreach(script ${CLI_TESTS})
  get_filename_component(test_name ${script} NAME_WE)
  add_test(NAME cli.${test_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script} $<TARGET_FILE:robocal>
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # In the sanitized tree the scripts that repeat a check over many seeds or
  # rounds run a few (tests/support/cli_preamble.sh, $sanitized_tree).
  if(ROBOCAL_SANITIZE)
    set_tests_properties(cli.${test_name} PROPERTIES ENVIRONMENT "ROBOCAL_TEST_SANITIZED_TREE=1")
  endif()
endforeach()
# The import example of docs/interop.md on the real ROS-Industrial set, then
# every export of its hand-eye-only result, read back by robocal_export_reader.
add_test(NAME cli.export_hand_eye_only
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/export_hand_eye_only.sh $<TARGET_FILE:robocal>
                 $<TARGET_FILE:robocal_export_reader>
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# Without Chromium the page test exits 77: reported as skipped, not passed.
set_tests_properties(cli.report_page PROPERTIES SKIP_RETURN_CODE 77)
# 20 rounds of two reports at once (issue 10): about 1 min of CPU.
set_tests_properties(cli.report_parallel PROPERTIES LABELS slow)
# Two runs at once of every command into one output (issue 25): 4 rounds in
# the suite (2 in the sanitized tree), so that CI stays in its budget; the
# 20 rounds of the acceptance run with
# `bash tests/cli/concurrent_outputs.sh build/app/robocal` (about 20 min).
if(ROBOCAL_SANITIZE)
  set_tests_properties(cli.concurrent_outputs PROPERTIES LABELS slow
    ENVIRONMENT "ROBOCAL_TEST_SANITIZED_TREE=1;ROBOCAL_CONCURRENT_ROUNDS=2")
else()
  set_tests_properties(cli.concurrent_outputs PROPERTIES LABELS slow
    ENVIRONMENT "ROBOCAL_CONCURRENT_ROUNDS=4")
endif()
# The sanitizer run (scripts/test-sanitized.sh, docs/testing.md) leaves out
# the tests labelled no_sanitizer; none is at present (a test that needs the
# label gets its reason here).

# The libcal module layering (docs/architecture.md): robocal_add_module()
# refuses a dependency on a module at or above the own level, and a module's
# include path holds only the headers of the modules it links. The script
# compiles probes with the include path and definitions of these modules.
set(ROBOCAL_LAYERING_FLAGS_DIR ${CMAKE_CURRENT_BINARY_DIR}/module_layering)
foreach(module util kinematics pointcloud plugin scene adjustment simulation evaluation matching pipeline)
  set(includes "$<TARGET_PROPERTY:robocal_cal_${module},INCLUDE_DIRECTORIES>")
  set(definitions "$<TARGET_PROPERTY:robocal_cal_${module},COMPILE_DEFINITIONS>")
  file(GENERATE OUTPUT ${ROBOCAL_LAYERING_FLAGS_DIR}/${module}.flags
       CONTENT "$<$<BOOL:${includes}>:-I$<JOIN:${includes},\n-I>\n>$<$<BOOL:${definitions}>:-D$<JOIN:${definitions},\n-D>\n>")
endforeach()
add_test(NAME cli.module_layering
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/module_layering.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CXX_COMPILER} ${ROBOCAL_LAYERING_FLAGS_DIR}
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})

# Test-only plugins that the host must refuse (tests/test_plugin_registry.cc);
# kept out of the plugin folder so that `robocal plugins` never sees them.
foreach(test_plugin bad_abi old_abi bad_build_tag misnamed)
  robocal_add_plugin(${test_plugin} SOURCES plugins/${test_plugin}_plugin.cc
                     OUTPUT_DIRECTORY ${ROBOCAL_TEST_PLUGIN_DIR} NO_INSTALL)
  add_dependencies(robocal_tests robocal_plugin_${test_plugin})
endforeach()
# A plugin that crashes in its entry point, in a folder of its own
# (tests/cli/plugins_on_demand.sh puts it on ROBOCAL_PLUGIN_PATH).
robocal_add_plugin(crashing SOURCES plugins/crashing_plugin.cc
                   OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/crashing_plugin NO_INSTALL)
add_dependencies(robocal_tests robocal_plugin_crashing)
# tests/test_report_render.cc renders through app/report.
target_link_libraries(robocal_tests PRIVATE robocal_report robocal_cli tinyxml2::tinyxml2)
