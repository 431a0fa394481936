# app/: the robocal command-line front end, grouped like libcal into one
# folder and one target each, layered by their link lists:
#   cli/       robocal_cli       CLI helpers shared by every command (errors -> exit codes,
#                                atomic outputs, staged output folders, option helpers); the
#                                Add*Command declarations
#   commands/  robocal_commands  the subcommands (simulate, detect, calibrate, evaluate, ...)
#   benches/   robocal_benches   `robocal bench ...` (paper experiments, detectors vs OpenCV)
#   report/    robocal_report    the VTK offscreen report renderer (own Xvfb)
#   robocal_main.cc              the executable: registers the commands and benches
add_subdirectory(report)

add_library(robocal_cli STATIC cli/cli_common.cc cli/library_output.cc cli/progress.cc
            cli/staged_folder.cc)
target_include_directories(robocal_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(robocal_cli PUBLIC cal CLI11::CLI11 nlohmann_json::nlohmann_json)
robocal_enable_warnings(robocal_cli)

add_library(robocal_commands STATIC
  commands/cmd_simulate.cc
  commands/cmd_simulate_capture.cc
  commands/cmd_detect.cc
  commands/cmd_calibrate.cc
  commands/cmd_evaluate.cc
  commands/evaluate_scans.cc
  commands/cmd_evaluate_real.cc
  commands/evaluation_plan.cc
  commands/cmd_report.cc
  commands/cmd_discover.cc
  commands/cmd_plugins.cc
  commands/cmd_validate.cc
  commands/cmd_export.cc
  commands/cmd_import.cc
)
target_include_directories(robocal_commands PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/commands)
target_link_libraries(robocal_commands PRIVATE robocal_cli robocal_report ${OpenCV_LIBS})
robocal_enable_warnings(robocal_commands)

add_library(robocal_benches STATIC
  benches/cmd_bench.cc
  benches/bench_paper_camera.cc
  benches/paper_bench_table.cc
  benches/paper_bench_curves.cc
  benches/bench_paper_3d.cc
  benches/bench_paper_3d_real.cc
  benches/bench_detect.cc
  benches/bench_detect_apriltag.cc
  benches/bench_detect_apriltag_range.cc
  benches/bench_detect_boards.cc
  benches/bench_scan_adjust.cc
  benches/bench_scan.cc
  benches/bench_scan_matching.cc
  # Random paper-3d views through the scan simulator (bench scan-matching).
  ${PROJECT_SOURCE_DIR}/tests/support/synthetic_scan_views.cc
  benches/bench_discover.cc
  benches/bench_discover_summary.cc
  # The independent truth generator (Eigen, std, nlohmann-json only) and its bench.
  benches/independent_world.cc
  benches/bench_independent_world.cc
)
target_include_directories(robocal_benches PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/benches
                           ${PROJECT_SOURCE_DIR}/tests)
# opencv_aruco (OpenCV's ArUco detector, libopencv-contrib-dev): the AprilTag range bench and the board bench.
target_link_libraries(robocal_benches PRIVATE robocal_cli robocal_report ${OpenCV_LIBS} opencv_aruco)
robocal_enable_warnings(robocal_benches)

add_executable(robocal robocal_main.cc)
# The sensor kinds with files of their own (robocal/sensor_kind_registry.h),
# each an OBJECT library its folder lists in ROBOCAL_SENSOR_KINDS.
get_property(robocal_sensor_kinds GLOBAL PROPERTY ROBOCAL_SENSOR_KINDS)
target_link_libraries(robocal PRIVATE robocal_commands robocal_benches robocal_cli
                      ${robocal_sensor_kinds})
robocal_enable_warnings(robocal)
install(TARGETS robocal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
