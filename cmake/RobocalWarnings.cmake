# robocal_enable_warnings(<target>): the project's warning set, applied per target.
# -Wshadow=local (a local that hides another local) is GCC's; clang (the fuzz
# build, scripts/fuzz.sh) has no such level and gets its nearest,
# -Wshadow-uncaptured-local.
function(robocal_enable_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic
                         $<IF:$<CXX_COMPILER_ID:Clang>,-Wshadow-uncaptured-local,-Wshadow=local>
                         -Wno-deprecated-declarations)
endfunction()
