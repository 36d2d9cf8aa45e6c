#!/usr/bin/env bash
# rolldem-study two-body's command-line contract: --quick writes two_body.csv (the header and a
# row per measured value, each with the header's columns) and orders.csv; bad input is exit
# code 2 with a one-line error. Usage: study_two_body_cli_test.sh PATH/TO/rolldem-study
set -u
study="$1"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_bad() {  # description args...
  local what="$1"; shift
  local err; err=$("$study" two-body "$@" 2>&1 >/dev/null); local got=$?
  [ "$got" -eq 2 ] || fail "$what: exit $got, wanted 2 ($err)"
  [ "$(printf '%s' "$err" | grep -c '')" -eq 1 ] || fail "$what: error is not one line: $err"
}
expect_bad "unknown flag" --bogus
expect_bad "--out onto a file" --quick --out /dev/null/x
expect_bad "--out without a value" --out

"$study" two-body --quick --no-pictures --out "$dir/q" >"$dir/stdout" 2>"$dir/stderr" || fail "quick run: exit $? ($(cat "$dir/stderr"))"
csv="$dir/q/two_body.csv"
[ -f "$csv" ] && [ -f "$dir/q/orders.csv" ] || fail "outputs missing"
if [ -f "$csv" ]; then
  header_columns=$(head -1 "$csv" | awk -F, '{print NF}')
  [ "$(head -1 "$csv")" = "case,engine,dt,dt_over_critical,dt_over_contact,gap_phase,measured,closed_form,rel_error,wall_seconds,note" ] ||
    fail "header: $(head -1 "$csv")"
  bad_rows=$(tail -n +2 "$csv" | awk -F, -v n="$header_columns" 'NF != n' | wc -l)
  [ "$bad_rows" -eq 0 ] || fail "$bad_rows rows without $header_columns columns"
  # 3 integrators x 3 dt x (2 gap phases x (2 + 2 + 1 + 1) impact values + 1 rolling), and
  # Box2D's 10 rows at each of 2 steps.
  rows=$(($(wc -l <"$csv") - 1))
  [ "$rows" -eq 137 ] || fail "$rows rows, wanted 137"
  for engine in leapfrog velocity-verlet euler box2d; do
    grep -q ",$engine," "$csv" || fail "no $engine rows"
  done
fi
grep -q "^restitution-undamped,leapfrog," "$dir/q/orders.csv" || fail "orders.csv lacks leapfrog's undamped restitution"

if [ "$failures" -ne 0 ]; then echo "$failures failures"; exit 1; fi
echo "study two-body CLI: all checks passed"
