# Common preamble of the command-line tests (tests/cli/*.sh), sourced as
#   source "$(dirname "${BASH_SOURCE[0]}")/../support/cli_preamble.sh" "$@"
# It gives:
#   strict mode       set -euo pipefail
#   $robocal          the executable under test (first argument, required)
#   $here             the folder of the sourcing script
#   $work             a fresh temporary folder, removed on exit (kept when
#                     KEEP_WORK is set; its path is then printed)
#   fail MSG          records a failure and goes on
#   expect_ok LABEL CMD...          CMD must exit 0; its stdout+stderr go to
#                                   $work/LABEL.out
#   expect_fail CODE LABEL CMD...   CMD must exit with CODE ("any": non-zero);
#                                   stdout to $work/LABEL.out, stderr to
#                                   $work/LABEL.err
#   expect_grep PATTERN FILE MSG    FILE must match the extended regex PATTERN
#   finish [NAME]     prints the summary; exits 1 when anything failed
#   $sanitized_tree   1 when the test runs in the sanitized tree (ctest there
#                     sets ROBOCAL_TEST_SANITIZED_TREE=1), else 0: scripts
#                     that repeat a check over many seeds or rounds then run
#                     a few, and leave statistics over them to the normal tree
#                     (docs/testing.md "Sanitizers")
# The checks never abort the script under set -e: each records a failure and
# returns 0; $last_rc holds the exit code of the last expect_* command (for
# checks that only make sense after a success).

set -euo pipefail

if [[ $# -lt 1 || -z "${1:-}" ]]; then
  echo "usage: bash $(basename "${BASH_SOURCE[1]:-$0}") PATH/TO/robocal" >&2
  exit 2
fi
robocal="$1"
sanitized_tree=0
[[ "${ROBOCAL_TEST_SANITIZED_TREE:-0}" == 1 ]] && sanitized_tree=1
if [[ ! -x "$robocal" ]]; then
  echo "FAIL: $robocal is not an executable" >&2
  exit 1
fi
here="$(cd "$(dirname "${BASH_SOURCE[1]:-$0}")" && pwd)"
work="$(mktemp -d)"
cli_preamble_cleanup() {
  if [[ -n "${KEEP_WORK:-}" ]]; then
    echo "kept $work"
  else
    rm -rf "$work"
  fi
}
trap cli_preamble_cleanup EXIT

failures=0
last_rc=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

expect_ok() {
  local label="$1"
  shift
  local rc=0
  "$@" > "$work/$label.out" 2>&1 || rc=$?
  if [[ "$rc" -ne 0 ]]; then
    fail "$label: exit $rc, expected 0: $(head -c 600 "$work/$label.out")"
  fi
  last_rc=$rc
}

expect_fail() {
  local code="$1" label="$2"
  shift 2
  local rc=0
  "$@" > "$work/$label.out" 2> "$work/$label.err" || rc=$?
  if [[ "$code" == any ]]; then
    [[ "$rc" -ne 0 ]] || fail "$label: exit 0, expected a failure"
  elif [[ "$rc" -ne "$code" ]]; then
    fail "$label: exit $rc, expected $code: $(head -c 600 "$work/$label.err")"
  fi
  last_rc=$rc
}

expect_grep() {
  local pattern="$1" file="$2"
  shift 2
  if grep -qE -- "$pattern" "$file"; then
    last_rc=0
  else
    fail "$*: no /$pattern/ in $file: $(head -c 600 "$file")"
    last_rc=1
  fi
}

finish() {
  local name="${1:-$(basename "${BASH_SOURCE[1]:-$0}" .sh)}"
  if [[ "$failures" -ne 0 ]]; then
    echo "$name: $failures failure(s)"
    exit 1
  fi
  echo "$name: all checks passed"
}
