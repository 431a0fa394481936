# Install rules and the exported CMake package (docs/plugins.md):
#   include/robocal/*.h                           the public headers of every libcal module
#   lib/librobocal_cal_<module>.a                 exported as robocal::cal_<module>;
#                                                 robocal::cal links them all
#   ${ROBOCAL_PLUGIN_INSTALL_DIR}/librobocal_*.so (robocal_add_plugin)
#   ${ROBOCAL_SHARE_INSTALL_DIR}/                 robots, targets, scenarios
#   bin/robocal                                   (app/CMakeLists.txt)
#   lib/cmake/robocal/robocalConfig.cmake         find_package(robocal) + robocal_add_plugin()
include(CMakePackageConfigHelpers)

set(ROBOCAL_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/robocal)
file(STRINGS ${PROJECT_SOURCE_DIR}/libcal/plugin/include/robocal/plugin_abi.h ROBOCAL_ABI_LINE
     REGEX "kPluginAbiVersion = [0-9]+;")
string(REGEX MATCH "kPluginAbiVersion = ([0-9]+)" ROBOCAL_ABI_MATCH "${ROBOCAL_ABI_LINE}")
set(ROBOCAL_PLUGIN_ABI_VERSION ${CMAKE_MATCH_1})

get_property(ROBOCAL_MODULE_TARGETS GLOBAL PROPERTY ROBOCAL_MODULE_TARGETS)
get_property(ROBOCAL_MODULE_INCLUDE_DIRS GLOBAL PROPERTY ROBOCAL_MODULE_INCLUDE_DIRS)
install(TARGETS cal ${ROBOCAL_MODULE_TARGETS} EXPORT robocalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# One include/robocal folder for all modules; libcal/<module>/internal/ stays out.
foreach(include_dir ${ROBOCAL_MODULE_INCLUDE_DIRS})
  install(DIRECTORY ${include_dir}/robocal
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.h")
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/share/
        DESTINATION ${ROBOCAL_SHARE_INSTALL_DIR})

install(EXPORT robocalTargets
        NAMESPACE robocal::
        FILE robocalTargets.cmake
        DESTINATION ${ROBOCAL_CMAKE_INSTALL_DIR})

configure_package_config_file(
  ${PROJECT_SOURCE_DIR}/cmake/robocalConfig.cmake.in
  ${PROJECT_BINARY_DIR}/robocalConfig.cmake
  INSTALL_DESTINATION ${ROBOCAL_CMAKE_INSTALL_DIR}
  PATH_VARS ROBOCAL_PLUGIN_INSTALL_DIR ROBOCAL_SHARE_INSTALL_DIR CMAKE_INSTALL_INCLUDEDIR)
# Plugins are checked by ABI number and build tag at load time; the package
# version only promises source compatibility within one minor release (0.x).
write_basic_package_version_file(
  ${PROJECT_BINARY_DIR}/robocalConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
          ${PROJECT_BINARY_DIR}/robocalConfig.cmake
          ${PROJECT_BINARY_DIR}/robocalConfigVersion.cmake
          ${PROJECT_SOURCE_DIR}/cmake/RobocalPlugin.cmake
        DESTINATION ${ROBOCAL_CMAKE_INSTALL_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/RobocalPackage.cmake)
