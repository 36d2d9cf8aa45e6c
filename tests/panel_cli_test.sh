#!/usr/bin/env bash
# rolldem-panel's command-line contract: exit code 2 with a one-line error for bad input
# (flags, relations, an unwritable --out, a refused --restart); SIGINT stops a run with exit
# code 130, a checkpoint and readable files, and --restart continues it.
# Usage: panel_cli_test.sh PATH/TO/rolldem-panel
set -u
panel="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
pass() { passes=$((passes + 1)); }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
expect_refusal() {  # description args...: exit code 2 and one line on stderr
  local what="$1"; shift
  local err; err=$("$panel" "$@" 2>&1 >/dev/null); local got=$?
  local last; last=$(printf '%s\n' "$err" | tail -1)
  if [ "$got" -ne 2 ]; then fail "$what: exit $got, wanted 2 ($err)"
  elif ! [[ "$last" == "rolldem-panel: error: "* ]]; then fail "$what: last line is '$last'"
  elif [ "$(printf '%s\n' "$err" | grep -c 'error')" -ne 1 ]; then fail "$what: not one error line: $err"
  else pass; fi
}
quick=(--grains large --no-pictures --load-interval 1e-5)
expect_refusal "zero rate" --rate 0
expect_refusal "snapshot beyond --until" --snapshots 0.02 --until 0.01
expect_refusal "load interval beyond --until" --load-interval 0.02 --until 0.01
expect_refusal "until beyond the panel" "${quick[@]}" --until 0.6 --out "$work/x"
expect_refusal "unwritable --out" "${quick[@]}" --steps 2 --out /proc/rolldem
expect_refusal "bad checkpoint interval" --checkpoint-every 5
expect_refusal "missing checkpoint" --restart "$work/none.bin"
printf 'not a checkpoint' >"$work/bogus.bin"
expect_refusal "not a checkpoint" "${quick[@]}" --steps 2 --out "$work/b" --restart "$work/bogus.bin"

# SIGINT in the middle of a long run: exit 130, a checkpoint, load.csv whole (every row has
# its 11 fields), run.json saying so.
"$panel" "${quick[@]}" --steps 100000000 --out "$work/run" 2>"$work/err" &
pid=$!
for _ in $(seq 1 100); do [ -f "$work/run/load.csv" ] && break; sleep 0.1; done
kill -INT "$pid"
wait "$pid"; got=$?
if [ "$got" -eq 130 ] && [ -f "$work/run/checkpoint.bin" ] &&
   awk -F, 'NF != 11 { bad = 1 } END { exit bad || NR < 2 }' "$work/run/load.csv" &&
   grep -q 'interrupted by SIGINT' "$work/run/run.json"; then
  pass
else
  fail "SIGINT: exit $got, $(tail -1 "$work/err")"; ls "$work/run"
fi
# ... and --restart continues it for ten more steps.
steps=$(sed -n 's/.*"steps": \([0-9]*\).*/\1/p' "$work/run/run.json")
if "$panel" "${quick[@]}" --steps $((steps + 10)) --out "$work/run" --restart "$work/run/checkpoint.bin" 2>"$work/err" &&
   grep -q "\"steps\": $((steps + 10))," "$work/run/run.json"; then
  pass
else
  fail "restart after SIGINT: $(tail -1 "$work/err")"
fi
# Another scene's flags: refused.
expect_refusal "restart with other flags" "${quick[@]}" --rolling A --steps 2 --out "$work/c" --restart "$work/run/checkpoint.bin"
# --quality sets --dt-safety and --mass-scale where they are not given; given flags win.
config=$("$panel" --quality preview --print-config)
if grep -qx 'mass_scale = 64' <<<"$config" && grep -qx 'dt_safety = 0.8' <<<"$config"; then pass
else fail "--quality preview: $(grep -E 'mass_scale|dt_safety' <<<"$config" | tr '\n' ' ')"; fi
config=$("$panel" --quality reference --mass-scale 4 --print-config)
if grep -qx 'mass_scale = 4' <<<"$config" && grep -qx 'dt_safety = 0.4' <<<"$config"; then pass
else fail "--quality reference --mass-scale 4: $(grep -E 'mass_scale|dt_safety' <<<"$config" | tr '\n' ' ')"; fi
expect_refusal "unknown quality" --quality best
expect_refusal "mass scale zero" --mass-scale 0
echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
