// The folders the tests read from and write into. Their absolute paths are
// compiled into test_paths.cc alone, so that every other test source compiles
// to the same object in every checkout (ccache hits across clones and CI).
#pragma once

namespace robocal::test_paths {

const char* DataDir();       // tests/data of the source tree
const char* SharedDir();     // ../shared beside the source tree (paper, real data)
const char* BinaryDir();     // the build tree (plugins/, test_tmp/)
const char* TestPluginDir(); // the build tree's test plugins (bad ABI, misnamed, ...)

}  // namespace robocal::test_paths
