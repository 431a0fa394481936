# ROBOCAL_SANITIZE: a comma-separated list of sanitizers that every target of
# the tree (libcal, plugins, app, tests) is built with, e.g.
#   cmake -DROBOCAL_SANITIZE=address,undefined ...
# (docs/testing.md). Empty (the default): a normal build.
#
# UndefinedBehaviorSanitizer (with float-cast-overflow, also under GCC) does
# not recover (-fno-sanitize-recover): the first finding ends the process
# with a non-zero code, so a test fails. The
# tree is optimised with -O2 and -g1: at -O1 the Eigen-heavy tests ran
# 10-40 times slower than in the Release tree, which the CI budget cannot
# afford; -g1 gives line numbers in the stack traces without the compile
# time of full debug information (docs/testing.md "Cost").
set(ROBOCAL_SANITIZE "" CACHE STRING
    "Sanitizers to build everything with (comma-separated, e.g. address,undefined)")

if(ROBOCAL_SANITIZE)
  set(robocal_sanitize_flags -fsanitize=${ROBOCAL_SANITIZE} -fno-omit-frame-pointer)
  if(ROBOCAL_SANITIZE MATCHES "undefined")
    # GCC leaves float-cast-overflow (a double out of the range of the int it
    # is cast to: the typical fault of a parser of numbers) out of
    # "undefined"; clang has it in.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      list(APPEND robocal_sanitize_flags -fsanitize=float-cast-overflow
           -fno-sanitize-recover=undefined,float-cast-overflow)
    else()
      list(APPEND robocal_sanitize_flags -fno-sanitize-recover=undefined)
    endif()
  endif()
  if(ROBOCAL_SANITIZE MATCHES "address")
    # Eigen stops trusting malloc's 16-byte alignment when it sees
    # __SANITIZE_ADDRESS__ and then frees with its own offset-header scheme;
    # a matrix that the (unsanitized) PCL libraries allocated with plain
    # malloc and our sanitized code frees is then read before its block
    # (ASan heap-buffer-overflow in Eigen::internal::handmade_aligned_free,
    # from pcl::FPFHEstimationOMP's destructor in global_matching.cc). ASan's
    # allocator aligns to 16 bytes on x86-64 like glibc's, so telling Eigen
    # so keeps one allocation scheme on both sides of the library boundary.
    add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
  message(STATUS "robocal: sanitizers ${ROBOCAL_SANITIZE} (-O2 -g1)")
  # Last on the command line, so -O2 wins over the build type's -O3.
  add_compile_options(${robocal_sanitize_flags} -O2 -g1)
  add_link_options(-fsanitize=${ROBOCAL_SANITIZE})
endif()

# ROBOCAL_FUZZ: also build the libFuzzer targets of fuzz/ (clang only; see
# fuzz/CMakeLists.txt and scripts/fuzz.sh). Everything is compiled with the
# coverage instrumentation libFuzzer steers by.
# robocal_exclude_from_ubsan(<source>...): in a tree built with
# -fsanitize=undefined, compiles these sources of the calling directory
# without UBSan (AddressSanitizer stays on). For the automatic-differentiation
# kernels of the reprojection cost only: their ceres::Jet<double, 52>
# arithmetic, checked by UBSan at every operation, made the camera
# adjustments about 30 times slower than in the Release tree
# (GrossErrors.OnePercentMovedBy50PxAllRejected: 412 s, 49 s without UBSan
# in these files, 22 s in Release; docs/testing.md "Cost"). They are
# fixed-size floating-point arithmetic on the parameter blocks Ceres hands
# them; ASan still checks every access they make.
function(robocal_exclude_from_ubsan)
  if(ROBOCAL_SANITIZE MATCHES "undefined")
    set_source_files_properties(${ARGN} PROPERTIES COMPILE_OPTIONS
                                "-fno-sanitize=undefined,float-cast-overflow")
  endif()
endfunction()

option(ROBOCAL_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)
if(ROBOCAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROBOCAL_FUZZ needs clang (libFuzzer), e.g. CXX=clang++-14 CC=clang-14 "
                        "(scripts/fuzz.sh); this is ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
