# robocal_add_plugin(<name> SOURCES <src>... [LIBRARIES <lib>...])
#
# Builds a robocal plugin: a MODULE library with hidden visibility that links
# robocal::cal and lands in the plugin folder the host searches. Used in-tree
# and, through the installed package, by out-of-tree plugins.
function(robocal_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(target robocal_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME robocal_${name}
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(TARGET robocal::cal)
    target_link_libraries(${target} PRIVATE robocal::cal ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE cal ${ARG_LIBRARIES})
  endif()
  if(DEFINED ROBOCAL_PLUGIN_BUILD_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ROBOCAL_PLUGIN_BUILD_DIR})
  endif()
  if(COMMAND robocal_enable_warnings)
    robocal_enable_warnings(${target})
  endif()
  if(DEFINED ROBOCAL_PLUGIN_INSTALL_DIR)
    install(TARGETS ${target} LIBRARY DESTINATION ${ROBOCAL_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
