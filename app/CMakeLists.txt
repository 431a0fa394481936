# app/: the robocal command-line front end and, in report/, the VTK offscreen
# report renderer as its own library.
add_subdirectory(report)

add_executable(robocal
  robocal_main.cc
  cli_common.cc
  cmd_simulate.cc
  cmd_detect.cc
  cmd_calibrate.cc
  cmd_evaluate.cc
  cmd_evaluate_real.cc
  evaluation_plan.cc
  cmd_simulate_capture.cc
  cmd_report.cc
  cmd_discover.cc
  cmd_bench.cc
  bench_paper_camera.cc
  bench_detect.cc
  bench_detect_apriltag.cc
  cmd_plugins.cc
  cmd_validate.cc
  cmd_export.cc
)
target_link_libraries(robocal PRIVATE cal robocal_report CLI11::CLI11 nlohmann_json::nlohmann_json ${OpenCV_LIBS})
robocal_enable_warnings(robocal)
install(TARGETS robocal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
