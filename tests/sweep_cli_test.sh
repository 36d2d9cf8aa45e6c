#!/usr/bin/env bash
# rolldem-sweep's command-line contract, with tests/data/fake_scene.sh standing in for the scene
# (no simulation): exit codes, one-line errors, resume, --emit-jobs run by a shell as GNU parallel
# would, and collect (the charts: plot_sweep_test.sh). Usage: sweep_cli_test.sh PATH/TO/rolldem-sweep
set -u
source "$(dirname "$0")/cli_check.sh"
sweep="$1"
fake="$(cd "$(dirname "$0")" && pwd)/data/fake_scene.sh"
export FAKE_SCENE_LOG="$work/runs.log"
expect_error() {  # description args...: exit 2 and one line on stderr
  local what="$1"; shift
  local err; err=$("$sweep" "$@" 2>&1 >/dev/null); local got=$?
  check "$what: exit $got, wanted 2 ($err)" test "$got" -eq 2
  check "$what: one-line error ($err)" test "$(printf '%s\n' "$err" | grep -c '')" -eq 1
}
runs_logged() { local n=0; [ -f "$FAKE_SCENE_LOG" ] && n=$(grep -c '' "$FAKE_SCENE_LOG"); rm -f "$FAKE_SCENE_LOG"; echo "$n"; }

expect_error "no --set" fake --executable "$fake"
expect_error "bad range" fake --executable "$fake" --set mu_s=1:2:x
expect_error "missing scene executable" no-such-scene --set k_s=1
expect_error "scene refuses a run" fake --executable "$fake" --set k_s=1,2 --out "$work/x" -- --bad
check "nothing ran after a refused run" test "$(runs_logged)" -eq 0

# Four runs, two of which fail (--fail 1): exit code 1, a summary with all four.
"$sweep" fake --executable "$fake" --set fail=0,1 --set k_s=1e6,1e8 --jobs 2 --out "$work/s" --no-pictures -- --rate 1.0 2>/dev/null
check "some runs failed: exit 1" test $? -eq 1
check "four runs" test "$(runs_logged)" -eq 4
check "summary header" grep -q '^fail,k_s,status,exit_code,peak_load,' "$work/s/summary.csv"
check "summary rows" test "$(grep -c ',failed,1,' "$work/s/summary.csv")" -eq 2
check "each run has its config" test -f "$work/s/fail=0,k_s=1e8/config.toml"

# Rerun: the finished runs are skipped, the failed ones run again.
"$sweep" fake --executable "$fake" --set fail=0,1 --set k_s=1e6,1e8 --jobs 2 --out "$work/s" --no-pictures -- --rate 1.0 2>/dev/null
check "resume reruns only the failed runs" test "$(runs_logged)" -eq 2

# --emit-jobs: one line per run; running the lines (as GNU parallel would) makes the same
# folders; collect summarises them; the lines skip what is finished.
"$sweep" fake --executable "$fake" --set k_s=1,2,3 --out "$work/e" --emit-jobs "$work/jobs.txt" -- --rate 1.0
check "emit-jobs writes three lines" test "$(grep -c '' "$work/jobs.txt")" -eq 3
check "emit-jobs runs nothing" test "$(runs_logged)" -eq 0
while IFS= read -r line; do bash -c "$line" 2>/dev/null; done < "$work/jobs.txt"
check "the emitted jobs ran" test "$(runs_logged)" -eq 3
check "emitted jobs write no summary" test ! -e "$work/e/summary.csv"
"$sweep" fake --executable "$fake" --set k_s=1,2,3 --out "$work/e" --emit-jobs - -- --rate 1.0 >"$work/left.txt"
check "nothing left to emit" test ! -s "$work/left.txt"
"$sweep" collect "$work/e" --no-pictures 2>/dev/null
check "collect exit 0" test $? -eq 0
check "collect: three ok rows" test "$(grep -c ',ok,0,' "$work/e/summary.csv")" -eq 3

finish
