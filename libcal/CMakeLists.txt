# libcal: the calibration library. Depends on Eigen, Ceres, SuiteSparse (through
# Ceres), OpenCV and nlohmann-json only; never on VTK, PCL, AprilTag or Qt
# (docs/architecture.md). Sources are listed explicitly, grouped by concept.

set(CAL_CORE_SOURCES
  src/rigid3.cc
)
set(CAL_KINEMATICS_SOURCES
  src/robot_model.cc
  src/kinematics.cc
  src/kinematics_jacobian.cc
  src/robot_io.cc
  src/parameter_selection.cc
  src/inverse_kinematics.cc
)
set(CAL_PLUGIN_SOURCES
  src/plugin_registry.cc
)
set(CAL_DATASET_SOURCES
  src/file_io.cc
  src/json_node.cc
  src/dataset.cc
  src/dataset_robot.cc
  src/dataset_sections.cc
  src/dataset_stations.cc
  src/dataset_save.cc
)
set(CAL_ADJUSTMENT_SOURCES
  src/parameter_name.cc
  src/parameter_blocks.cc
  src/builtin_parameter_blocks.cc
  src/adjustment_problem.cc
  src/f_distribution.cc
  src/reprojection_cost.cc
  src/adjustment_statistics.cc
  src/degeneracy.cc
  src/gauss_markov.cc
  src/initialization.cc
  src/result_io.cc
)
set(CAL_SIMULATION_SOURCES
  src/system_state.cc
  src/scenario_io.cc
  src/simulator.cc
  src/truth_io.cc
  src/model_inverse_kinematics.cc
  src/plate_pose.cc
  src/evaluation.cc
  src/nominal_model.cc
)
set(CAL_DETECTION_SOURCES
  src/ellipse_fit.cc
  src/circle_bias.cc
  src/homography_renderer.cc
  src/image_observations.cc
)
set(CAL_RENDERING_SOURCES
  src/image_renderer.cc
)

add_library(cal
  ${CAL_CORE_SOURCES}
  ${CAL_KINEMATICS_SOURCES}
  ${CAL_PLUGIN_SOURCES}
  ${CAL_DATASET_SOURCES}
  ${CAL_ADJUSTMENT_SOURCES}
  ${CAL_SIMULATION_SOURCES}
  ${CAL_DETECTION_SOURCES}
  ${CAL_RENDERING_SOURCES}
)
add_library(robocal::cal ALIAS cal)
set_target_properties(cal PROPERTIES OUTPUT_NAME robocal_cal)
target_include_directories(cal PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(cal
  PUBLIC Eigen3::Eigen Ceres::ceres
  PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
target_compile_definitions(cal PRIVATE
  ROBOCAL_SOURCE_SHARE_DIR="${PROJECT_SOURCE_DIR}/share"
  ROBOCAL_BUILD_PLUGIN_DIR="${ROBOCAL_PLUGIN_BUILD_DIR}"
  ROBOCAL_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
  ROBOCAL_INSTALL_PLUGIN_DIR="${ROBOCAL_PLUGIN_INSTALL_DIR}"
  ROBOCAL_INSTALL_SHARE_DIR="${ROBOCAL_SHARE_INSTALL_DIR}")
robocal_enable_warnings(cal)
