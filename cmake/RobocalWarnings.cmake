# robocal_enable_warnings(<target>): the project's warning set, applied per target.
function(robocal_enable_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                         -Wno-deprecated-declarations)
endfunction()
