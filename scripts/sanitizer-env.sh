# Sourced by scripts/test-sanitized.sh and scripts/fuzz.sh: the run-time
# options of AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer
# (docs/testing.md "Sanitizers"). Expects $root, the source tree.
#   halt_on_error=1     the first finding ends the process (a test fails);
#   print_stacktrace=1  UBSan prints where (ASan always does);
#   detect_leaks=1      LeakSanitizer at exit; third-party leaks that are not
#                       robocal's to fix are listed, each with its reason, in
#                       .ci/lsan.supp.
# With ROBOCAL_SANITIZER_LOG_DIR set, every report also goes to a file
# DIR/<sanitizer>.<pid> (log_path): robocal itself captures its stderr
# (app/cli/library_output.cc), so a report of a robocal process would
# otherwise vanish with the captured output; scripts/test-sanitized.sh sets
# it and prints what the files hold.
export ASAN_OPTIONS="halt_on_error=1:print_stacktrace=1:detect_leaks=1${ROBOCAL_EXTRA_ASAN_OPTIONS:+:$ROBOCAL_EXTRA_ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$root/.ci/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
if [ -n "${ROBOCAL_SANITIZER_LOG_DIR:-}" ]; then
  ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$ROBOCAL_SANITIZER_LOG_DIR/asan"
  UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$ROBOCAL_SANITIZER_LOG_DIR/ubsan"
fi
