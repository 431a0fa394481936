# The modules of libcal and the order they are layered in (docs/architecture.md).
#
#   robocal_add_module(NAME <module>
#                      [SOURCES <src>...]            no sources: a header-only module
#                      [DEPENDS <lower module>...]   libcal modules it uses
#                      [PUBLIC_LIBRARIES <lib>...]   e.g. Eigen3::Eigen (in its public headers)
#                      [PRIVATE_LIBRARIES <lib>...]  e.g. ${OpenCV_LIBS}
#                      [PRIVATE_DEFINITIONS <def>...])
#
# called from libcal/<module>/CMakeLists.txt, makes the static library
# robocal_cal_<module> (alias and exported name robocal::cal_<module>) with
#   libcal/<module>/include/    public headers (robocal/*.h), installed;
#   libcal/<module>/internal/   headers for the modules above it, not installed;
#   libcal/<module>/src/        sources and private headers.
# A module sees only the headers of the modules it DEPENDS on (and, through
# them, of theirs), so including a header of a higher module does not compile.
#
# Each entry of ROBOCAL_MODULE_LEVELS is one level, lowest first; modules of
# one level are separated by "|" and may not use each other. A module may
# DEPEND only on modules of strictly lower levels: anything else stops the
# configure step with a FATAL_ERROR.
set(ROBOCAL_MODULE_LEVELS
  util
  geometry
  "kinematics|sensor|pointcloud"
  plugin
  scene
  estimation
  adjustment
  render
  detection
  simulation
  evaluation
  "interop|matching"
  pipeline
)

# Sets <out_var> to the level (0 = lowest) of <module>, or -1 when unknown.
function(robocal_module_level module out_var)
  set(level 0)
  foreach(entry IN LISTS ROBOCAL_MODULE_LEVELS)
    string(REPLACE "|" ";" peers "${entry}")
    if(module IN_LIST peers)
      set(${out_var} ${level} PARENT_SCOPE)
      return()
    endif()
    math(EXPR level "${level} + 1")
  endforeach()
  set(${out_var} -1 PARENT_SCOPE)
endfunction()

function(robocal_add_module)
  cmake_parse_arguments(ARG "" "NAME"
    "SOURCES;DEPENDS;PUBLIC_LIBRARIES;PRIVATE_LIBRARIES;PRIVATE_DEFINITIONS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "robocal_add_module(${ARG_NAME}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  set(name ${ARG_NAME})
  robocal_module_level("${name}" level)
  if(level LESS 0)
    string(REPLACE ";" ", " known "${ROBOCAL_MODULE_LEVELS}")
    message(FATAL_ERROR "robocal_add_module(${name}): not a libcal module; "
                        "the modules, lowest first: ${known} (cmake/RobocalModules.cmake)")
  endif()
  foreach(dependency IN LISTS ARG_DEPENDS)
    robocal_module_level("${dependency}" dependency_level)
    if(dependency_level LESS 0)
      message(FATAL_ERROR "robocal_add_module(${name}): DEPENDS ${dependency}, "
                          "which is not a libcal module (cmake/RobocalModules.cmake)")
    endif()
    if(NOT dependency_level LESS level)
      message(FATAL_ERROR "robocal_add_module(${name}): layering violation: module '${name}' "
                          "(level ${level}) may not depend on '${dependency}' (level "
                          "${dependency_level}); a module uses only modules of lower levels "
                          "(docs/architecture.md)")
    endif()
    if(NOT TARGET robocal_cal_${dependency})
      message(FATAL_ERROR "robocal_add_module(${name}): DEPENDS ${dependency}, which is not "
                          "defined yet (add the modules bottom up)")
    endif()
  endforeach()

  set(target robocal_cal_${name})
  set(install_include_dir ${CMAKE_INSTALL_INCLUDEDIR})
  if(NOT install_include_dir)
    set(install_include_dir include)
  endif()
  set(include_dir ${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(internal_dir ${CMAKE_CURRENT_SOURCE_DIR}/internal)
  if(ARG_SOURCES)
    add_library(${target} STATIC ${ARG_SOURCES})
    set(scope PUBLIC)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(robocal::cal_${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME cal_${name})
  target_include_directories(${target} ${scope}
    $<BUILD_INTERFACE:${include_dir}>
    $<INSTALL_INTERFACE:${install_include_dir}>)
  if(IS_DIRECTORY ${internal_dir})
    target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${internal_dir}>)
  endif()
  set(modules)
  foreach(dependency IN LISTS ARG_DEPENDS)
    list(APPEND modules robocal::cal_${dependency})
  endforeach()
  target_link_libraries(${target} ${scope} ${modules} ${ARG_PUBLIC_LIBRARIES})
  if(ARG_SOURCES)
    target_link_libraries(${target} PRIVATE ${ARG_PRIVATE_LIBRARIES})
    target_compile_definitions(${target} PRIVATE ${ARG_PRIVATE_DEFINITIONS})
    if(COMMAND robocal_enable_warnings)
      robocal_enable_warnings(${target})
    endif()
  elseif(ARG_PRIVATE_LIBRARIES OR ARG_PRIVATE_DEFINITIONS)
    message(FATAL_ERROR "robocal_add_module(${name}): a header-only module has no private part")
  endif()
  set_property(GLOBAL APPEND PROPERTY ROBOCAL_MODULE_TARGETS ${target})
  set_property(GLOBAL APPEND PROPERTY ROBOCAL_MODULE_INCLUDE_DIRS ${include_dir})
endfunction()
