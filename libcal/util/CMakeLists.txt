# util: errors (Status), whole-file I/O, the share/ folder lookup, the F
# distribution, robust noise scales (robust_scale.h), the grammar of
# parameter names (parameter_name.h), work split over threads
# (parallel_chunks.h);
# internal/json_node.h reads JSON with paths in the messages for the modules
# above (not installed).
robocal_add_module(NAME util
  SOURCES
    src/file_io.cc
    src/fingerprint.cc
    src/json_node.cc
    src/parallel_chunks.cc
    src/parameter_name.cc
    src/robust_scale.cc
    src/f_distribution.cc
    src/share_files.cc
  PRIVATE_LIBRARIES nlohmann_json::nlohmann_json
  PRIVATE_DEFINITIONS
    ROBOCAL_SOURCE_SHARE_DIR="${PROJECT_SOURCE_DIR}/share"
    ROBOCAL_INSTALL_PREFIX="${CMAKE_INSTALL_PREFIX}"
    ROBOCAL_INSTALL_SHARE_DIR="${ROBOCAL_SHARE_INSTALL_DIR}")
