# Sourced by scripts/test-sanitized.sh and scripts/fuzz.sh: the run-time
# options of AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer
# (docs/testing.md "Sanitizers"). Expects $root, the source tree.
#   halt_on_error=1     the first finding ends the process (a test fails);
#   print_stacktrace=1  UBSan prints where (ASan always does);
#   detect_leaks=1      LeakSanitizer at exit; third-party leaks that are not
#                       robocal's to fix are listed, each with its reason, in
#                       .ci/lsan.supp.
export ASAN_OPTIONS="halt_on_error=1:print_stacktrace=1:detect_leaks=1${ROBOCAL_EXTRA_ASAN_OPTIONS:+:$ROBOCAL_EXTRA_ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$root/.ci/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
