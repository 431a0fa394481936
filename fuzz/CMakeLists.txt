# fuzz/: fuzz targets for the readers of files a user hands robocal
# (docs/testing.md "Fuzzing"). Each target fuzz_<name>.cc defines
# LLVMFuzzerTestOneInput and is built
#   always:              robocal_fuzz_<name>_replay, with replay_main.cc, and
#                        the ctest fuzz.<name> replays corpus/<name>/ through
#                        it (in the sanitizer tree too);
#   with ROBOCAL_FUZZ:   robocal_fuzz_<name>, linked with libFuzzer (clang
#                        only; scripts/fuzz.sh TARGET SECONDS configures it).
set(ROBOCAL_FUZZ_CORPUS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

add_library(robocal_fuzz_input STATIC fuzz_input.cc)
target_include_directories(robocal_fuzz_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
robocal_enable_warnings(robocal_fuzz_input)

# robocal_add_fuzz_target(<name> [SOURCES <more sources>...] LIBRARIES <lib>...
#                         [INCLUDES <dir>...])
function(robocal_add_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
  set(harness robocal_fuzz_${name}_harness)
  add_library(${harness} OBJECT fuzz_${name}.cc ${ARG_SOURCES})
  target_include_directories(${harness} PRIVATE ${ARG_INCLUDES})
  target_link_libraries(${harness} PUBLIC robocal_fuzz_input ${ARG_LIBRARIES})
  robocal_enable_warnings(${harness})

  add_executable(robocal_fuzz_${name}_replay replay_main.cc)
  target_link_libraries(robocal_fuzz_${name}_replay PRIVATE ${harness})
  robocal_enable_warnings(robocal_fuzz_${name}_replay)
  add_test(NAME fuzz.${name}
           COMMAND robocal_fuzz_${name}_replay ${ROBOCAL_FUZZ_CORPUS_DIR}/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)

  if(ROBOCAL_FUZZ)
    add_executable(robocal_fuzz_${name})
    target_link_libraries(robocal_fuzz_${name} PRIVATE ${harness})
    target_link_options(robocal_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endif()
endfunction()

set(ROBOCAL_PLUGINS_SOURCE_DIR ${PROJECT_SOURCE_DIR}/plugins)
# The definition readers use the target_model.h types only, not sensor's code:
# its headers without the library keep the fuzz build small.
set(ROBOCAL_SENSOR_INCLUDE_DIR ${PROJECT_SOURCE_DIR}/libcal/sensor/include)
robocal_add_fuzz_target(dataset LIBRARIES robocal_cal_scene)
robocal_add_fuzz_target(robot LIBRARIES robocal_cal_kinematics)
robocal_add_fuzz_target(point_cloud LIBRARIES robocal_cal_pointcloud)
robocal_add_fuzz_target(halcon_circles
  SOURCES ${ROBOCAL_PLUGINS_SOURCE_DIR}/halcon_circles/circle_target.cc
  INCLUDES ${ROBOCAL_PLUGINS_SOURCE_DIR}/halcon_circles ${ROBOCAL_SENSOR_INCLUDE_DIR}
  LIBRARIES robocal_cal_util Eigen3::Eigen nlohmann_json::nlohmann_json)
robocal_add_fuzz_target(aprilgrid
  SOURCES ${ROBOCAL_PLUGINS_SOURCE_DIR}/apriltag_board/aprilgrid_definition.cc
  INCLUDES ${ROBOCAL_PLUGINS_SOURCE_DIR}/apriltag_board ${ROBOCAL_SENSOR_INCLUDE_DIR}
  LIBRARIES robocal_cal_util Eigen3::Eigen nlohmann_json::nlohmann_json)
robocal_add_fuzz_target(cad_mesh
  SOURCES ${ROBOCAL_PLUGINS_SOURCE_DIR}/cad_frustum/cad_mesh.cc
          ${ROBOCAL_PLUGINS_SOURCE_DIR}/cad_frustum/mesh_file.cc
  INCLUDES ${ROBOCAL_PLUGINS_SOURCE_DIR}/cad_frustum
  LIBRARIES robocal_cal_util Eigen3::Eigen nlohmann_json::nlohmann_json)
robocal_add_fuzz_target(mesh_file
  SOURCES ${ROBOCAL_PLUGINS_SOURCE_DIR}/cad_frustum/mesh_file.cc
  INCLUDES ${ROBOCAL_PLUGINS_SOURCE_DIR}/cad_frustum
  LIBRARIES Eigen3::Eigen)
robocal_add_fuzz_target(industrial_calibration LIBRARIES robocal_cal_interop)
target_compile_definitions(robocal_fuzz_industrial_calibration_harness PRIVATE
  ROBOCAL_FUZZ_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
