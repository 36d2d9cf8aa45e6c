#!/usr/bin/env bash
# rolldem-study stability's command-line contract: bad input is one line naming the flag and
# exit 2, before anything runs; an unwritable --out is exit 4. The map itself is not run here
# (rolldem-study stability --quick takes about half a minute; tests/stable_dt_search_test.cpp
# covers the search). Usage: study_stability_cli_test.sh PATH/TO/rolldem-study
set -u
source "$(dirname "$0")/cli_check.sh"
study="$1"
expect_error() {  # description flag args...: exit 2, one line on stderr naming the flag
  local what="$1" flag="$2"; shift 2
  local err; err=$("$study" stability "$@" 2>&1 >/dev/null); local got=$?
  check "$what: exit $got, wanted 2 ($err)" test "$got" -eq 2
  check "$what: one-line error ($err)" test "$(printf '%s\n' "$err" | grep -c '')" -eq 1
  check "$what: names $flag ($err)" grep -q -- "$flag" <<<"$err"
}
expect_error "too few steps" --steps --steps 5 --out "$work/a"
expect_error "steps not a number" --steps --steps many --out "$work/a"
expect_error "tolerance NaN" --tolerance --tolerance nan --out "$work/a"
expect_error "tolerance too wide" --tolerance --tolerance 0.9 --out "$work/a"
expect_error "energy factor below a stable run's 2" --energy-factor --energy-factor 1.5 --out "$work/a"
expect_error "balance factor zero" --balance-factor --balance-factor 0 --out "$work/a"
expect_error "unknown flag" --bogus --bogus --out "$work/a"
check "nothing written on bad input" test ! -e "$work/a"
"$study" stability --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
check "--help lists --quick" grep -q -- --quick "$work/help.txt"
: >"$work/file"
"$study" stability --out "$work/file/sub" --no-pictures 2>"$work/err.txt"
check "unwritable --out: exit 4" test $? -eq 4
check "unwritable --out: one line" test "$(grep -c '' "$work/err.txt")" -eq 1
finish
