# libcal: the calibration library, one folder and one static library per
# module, layered bottom to top (docs/architecture.md). The order is fixed in
# cmake/RobocalModules.cmake; robocal_add_module() refuses a module that links
# a module at or above its own level, and each module sees only the headers
# of the modules it links.
#
# Depends on Eigen, Ceres, SuiteSparse (through Ceres), OpenCV and
# nlohmann-json only; never on VTK, AprilTag or Qt. PCL only inside the
# matching module (private, never in a public header).
add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(kinematics)
add_subdirectory(sensor)
add_subdirectory(pointcloud)
add_subdirectory(plugin)
add_subdirectory(scene)
add_subdirectory(estimation)
add_subdirectory(adjustment)
add_subdirectory(render)
add_subdirectory(detection)
add_subdirectory(simulation)
add_subdirectory(evaluation)
add_subdirectory(interop)
add_subdirectory(matching)
add_subdirectory(pipeline)
add_subdirectory(discovery)

# robocal::cal, the whole library: what app/, plugins/, tests/ and
# find_package(robocal) users link.
get_property(ROBOCAL_MODULE_TARGETS GLOBAL PROPERTY ROBOCAL_MODULE_TARGETS)
add_library(cal INTERFACE)
add_library(robocal::cal ALIAS cal)
target_link_libraries(cal INTERFACE ${ROBOCAL_MODULE_TARGETS})
# A sanitized libcal (ROBOCAL_SANITIZE, docs/testing.md) needs the sanitizer
# runtime wherever it is linked, out-of-tree plugins of an install included.
if(ROBOCAL_SANITIZE)
  target_link_options(cal INTERFACE -fsanitize=${ROBOCAL_SANITIZE})
endif()
