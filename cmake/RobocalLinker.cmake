# ROBOCAL_LINKER: the linker every target of the tree links with
# (-fuse-ld=<name>). "auto" (the default) picks gold when the compiler accepts
# it, else the compiler's default; "default" leaves the choice to the
# compiler; any other value (bfd, gold, lld, ...) is required to work.
#
# Why gold: GNU ld (BFD) spends most of a plugin's link in strcmp (perf) while
# it loads the symbol tables of the VTK, PCL and Qt libraries robocal::cal
# brings along. Measured on the 2-core machine (user time of one link, Release
# tree): plugins/librobocal_camera.so 9.5 s with BFD, 0.6 s with gold; a test
# plugin of the tests/plugins folder 67 s, 0.55 s; tests/robocal_tests 4.3 s,
# 0.9 s. With ten plugins per tree that is about 6 min of CPU per build, twice
# in CI (the Release and the sanitized tree; docs/testing.md "Cost").
set(ROBOCAL_LINKER "auto" CACHE STRING
    "Linker for every target: auto (gold when available), default, or a -fuse-ld name")

if(NOT ROBOCAL_LINKER STREQUAL "default")
  include(CheckLinkerFlag)
  if(ROBOCAL_LINKER STREQUAL "auto")
    check_linker_flag(CXX "-fuse-ld=gold" ROBOCAL_HAVE_GOLD)
    if(ROBOCAL_HAVE_GOLD)
      set(robocal_linker gold)
    endif()
  else()
    check_linker_flag(CXX "-fuse-ld=${ROBOCAL_LINKER}" ROBOCAL_HAVE_LINKER_${ROBOCAL_LINKER})
    if(NOT ROBOCAL_HAVE_LINKER_${ROBOCAL_LINKER})
      message(FATAL_ERROR "ROBOCAL_LINKER=${ROBOCAL_LINKER}: the compiler cannot link with "
                          "-fuse-ld=${ROBOCAL_LINKER}; use auto, default or an installed linker")
    endif()
    set(robocal_linker ${ROBOCAL_LINKER})
  endif()
  if(robocal_linker)
    message(STATUS "robocal: linking with ${robocal_linker}")
    add_link_options(-fuse-ld=${robocal_linker})
  endif()
endif()
