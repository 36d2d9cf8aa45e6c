#!/usr/bin/env bash
# rolldem-slope's command-line contract: exit code 2 with a one-line error naming the flag for
# bad input, exit code 0 and the footing's columns in load.csv for a short run on a small slope.
# Usage: slope_cli_test.sh PATH/TO/rolldem-slope
set -u
slope="$1"
failures=0
passes=0
out=$(mktemp -d)
expect_code() {  # expected-code description args...
  local want="$1" what="$2"; shift 2
  local err; err=$("$slope" --no-pictures --out "$out/run" "$@" 2>&1 >/dev/null); local got=$?
  local lines; lines=$(printf '%s' "$err" | grep -c '')
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, wanted $want ($err)"; failures=$((failures + 1))
  elif [ "$want" -eq 2 ] && { [ "$lines" -ne 1 ] || ! printf '%s' "$err" | grep -q -- "$1"; }; then
    echo "FAIL: $what: wanted one line naming $1: $err"; failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
}
expect_code 2 "unknown mode" --mode sideways
expect_code 2 "negative height" --H -0.5
expect_code 2 "NaN run" --b nan
expect_code 2 "footing wider than the crest" --a 0.3
expect_code 2 "negative friction" --mu-s -0.1
expect_code 2 "settle ratio above 1" --settle-ratio 2
expect_code 2 "snapshot beyond --until" --until 0.01 --snapshots 0.02
expect_code 0 "help" --help
small=(--b 0.1 --H 0.1 --L 0.08 --a 0.04 --until 0.002 --snapshots 0.001)
expect_code 0 "small landslide" "${small[@]}"
header=$(head -1 "$out/run/load.csv")
if [[ "$header" == displacement,load,*footing_rotation,footing_moment,footing_kinetic,external_work,body_force ]] &&
   [ -f "$out/run/snapshot-1.0mm.csv" ] && [ -f "$out/run/snapshot-1.0mm.vtk" ] &&
   ! grep -qiE 'nan|inf' "$out/run/load.csv"; then
  passes=$((passes + 1))
else
  echo "FAIL: small landslide output: header '$header'"; failures=$((failures + 1))
fi
# The run's config.toml repeats it: the same load.csv from the file alone.
cp "$out/run/load.csv" "$out/first-load.csv"
if [ -f "$out/run/config.toml" ] && grep -q '^b = 0.1$' "$out/run/config.toml" &&
   "$slope" --config "$out/run/config.toml" --out "$out/again" --no-pictures >/dev/null 2>&1 &&
   cmp -s "$out/first-load.csv" "$out/again/load.csv"; then
  passes=$((passes + 1))
else
  echo "FAIL: config.toml does not repeat the run"; failures=$((failures + 1))
fi
expect_code 2 "unknown config key" --config <(echo "k_x = 1")
# Half the steps, then --restart from its checkpoint: the same load.csv as straight through (the
# footing's height at loading start travels in the checkpoint).
quick=(--mode cracking --threads 1 --no-pictures)
if "$slope" "${quick[@]}" --steps 5000 --out "$out/straight" 2>/dev/null &&
   "$slope" "${quick[@]}" --steps 3200 --out "$out/split" 2>/dev/null &&
   "$slope" "${quick[@]}" --steps 5000 --out "$out/split" --restart "$out/split/checkpoint.bin" 2>/dev/null &&
   [ "$(wc -l <"$out/straight/load.csv")" -gt 50 ] && cmp -s "$out/straight/load.csv" "$out/split/load.csv"; then
  passes=$((passes + 1))
else
  echo "FAIL: slope restart differs from the straight run"; failures=$((failures + 1))
fi
# Another mode's checkpoint: exit 2, the last line naming --restart (the scene's own summary
# line comes first).
err=$("$slope" --mode landslide --steps 10 --no-pictures --out "$out/other" --restart "$out/split/checkpoint.bin" 2>&1 >/dev/null)
if [ $? -eq 2 ] && [[ "$(printf '%s\n' "$err" | tail -1)" == "rolldem-slope: error: --restart: "* ]]; then
  passes=$((passes + 1))
else
  echo "FAIL: restart with another mode: $err"; failures=$((failures + 1))
fi
rm -rf "$out"
echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
