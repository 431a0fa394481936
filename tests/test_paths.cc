#include "test_paths.h"

namespace robocal::test_paths {

const char* DataDir() { return ROBOCAL_TEST_DATA_DIR; }
const char* SharedDir() { return ROBOCAL_SHARED_DIR; }
const char* BinaryDir() { return ROBOCAL_BINARY_DIR; }
const char* TestPluginDir() { return ROBOCAL_TEST_PLUGIN_DIR; }

}  // namespace robocal::test_paths
