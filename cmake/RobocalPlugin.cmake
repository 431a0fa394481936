# robocal_add_plugin(<name> SOURCES <src>... [LIBRARIES <lib>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds a robocal plugin (docs/plugins.md): a MODULE library
# librobocal_<name>.so with hidden visibility that links robocal::cal and
# exports only robocal_plugin_entry. The target is called robocal_plugin_<name>.
#
# Works in-tree (plugins land in ROBOCAL_PLUGIN_BUILD_DIR, the folder the host
# searches) and, through the installed package (find_package(robocal)), for
# out-of-tree plugins (they land in OUTPUT_DIRECTORY, default the current
# binary dir; put that folder on ROBOCAL_PLUGIN_PATH).
#
# libcal is a static library: each plugin carries its own copy of the libcal
# code it uses, and --exclude-libs keeps those copies private to the plugin so
# that a plugin never binds to the host's (possibly different) libcal symbols.
function(robocal_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "robocal_add_plugin(${name}): SOURCES is required")
  endif()
  if(NOT name MATCHES "^[a-z0-9_]+$")
    message(FATAL_ERROR "robocal_add_plugin(${name}): a plugin name uses a-z, 0-9 and _ only")
  endif()
  set(target robocal_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME robocal_${name}
    PREFIX "lib"
    SUFFIX ".so"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_link_libraries(${target} PRIVATE robocal::cal ${ARG_LIBRARIES})
  target_link_options(${target} PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED ROBOCAL_PLUGIN_BUILD_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ROBOCAL_PLUGIN_BUILD_DIR})
  endif()
  if(COMMAND robocal_enable_warnings)
    robocal_enable_warnings(${target})
  endif()
  if(DEFINED ROBOCAL_PLUGIN_INSTALL_DIR AND NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${ROBOCAL_PLUGIN_INSTALL_DIR})
  endif()
  # The shipped plugins, for the target robocal_with_plugins (the command
  # line and what it loads, without the tests; scripts/demo.sh builds it).
  if(NOT ARG_NO_INSTALL)
    set_property(GLOBAL APPEND PROPERTY ROBOCAL_SHIPPED_PLUGINS ${target})
  endif()
endfunction()
