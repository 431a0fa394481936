#!/usr/bin/env bash
# The CLI's help and failure contract (docs/cli.md): `robocal --help` lists
# every subcommand with an example, each subcommand answers --help, and
# every failure is one line "robocal: ..." with the documented exit code.
# Usage: bash help_and_failures.sh PATH/TO/robocal
set -u
robocal="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

subcommands="simulate detect calibrate evaluate report discover bench plugins validate export import"

"$robocal" --help > "$work/help.txt" 2>&1 || fail "robocal --help exits $?"
for name in $subcommands; do
  # Listed with its purpose under "Subcommands:" and with an example line.
  grep -qE "^  $name +[^ ]" "$work/help.txt" || fail "--help does not list $name with a purpose"
  grep -qE "^  $name +robocal $name" "$work/help.txt" ||
    fail "--help gives no example for $name"
  if ! "$robocal" "$name" --help > "$work/$name.txt" 2>&1; then
    fail "robocal $name --help exits non-zero"
  fi
  grep -q "Usage: robocal $name" "$work/$name.txt" || fail "robocal $name --help prints no usage"
done

# expected exit code | arguments ; each must print exactly one line on stderr.
expect_one_line() {
  local expected="$1"; shift
  "$@" > /dev/null 2> "$work/stderr"
  local code=$?
  local lines; lines=$(wc -l < "$work/stderr")
  [ "$code" -eq "$expected" ] || fail "$*: exit code $code, expected $expected"
  [ "$lines" -eq 1 ] || fail "$*: $lines lines on stderr: $(cat "$work/stderr")"
  grep -q '^robocal: ' "$work/stderr" || fail "$*: stderr not 'robocal: ...': $(cat "$work/stderr")"
  echo "ok ($code): $*: $(cat "$work/stderr")"
}

expect_one_line 2 "$robocal"
expect_one_line 2 "$robocal" no-such-command
expect_one_line 2 "$robocal" --no-such-option
expect_one_line 2 "$robocal" validate
expect_one_line 2 "$robocal" validate "$work/absent.json"
expect_one_line 2 "$robocal" validate a.json b.json
expect_one_line 2 "$robocal" discover
expect_one_line 2 "$robocal" discover "$work/absent.json" -o "$work/discovery"
# Numeric options refuse NaN and infinities with what they expected.
expect_one_line 2 "$robocal" simulate --out "$work/nan" --noise-px nan
grep -q 'expected a finite number >= 0, got "nan"' "$work/stderr" || fail "--noise-px nan: $(cat "$work/stderr")"
expect_one_line 2 "$robocal" simulate --out "$work/inf" --error-factor inf
expect_one_line 2 "$robocal" bench paper-camera --out "$work/b" --evaluation-noise-px -1

if [ "$failures" -ne 0 ]; then
  echo "$failures failure(s)"
  exit 1
fi
echo "help and failure contract holds"
