#!/usr/bin/env bash
# --config and --print-config through the executables: a panel run repeated from the config.toml
# in its folder gives the same load.csv; a pair run from its printed configuration gives the same
# CSV; flags win over the file; a bad key is a one-line error with exit code 2.
# Usage: config_cli_test.sh PATH/TO/rolldem-panel PATH/TO/rolldem-pair
set -u
source "$(dirname "$0")/cli_check.sh"
panel="$1"
pair="$2"

short=(--grains large --rolling B --k-s 1e6 --steps 40 --load-interval 1e-6 --snapshots 1e-5 --no-pictures)
"$panel" "${short[@]}" --out "$work/a" 2>/dev/null
check "panel run" test $? -eq 0
check "panel writes config.toml" grep -q '^k_s = 1e6$' "$work/a/config.toml"
check "the rolling case's k_r is written" grep -q '^k_r = 1e+06$' "$work/a/config.toml"
"$panel" --config "$work/a/config.toml" --out "$work/b" --no-pictures 2>/dev/null
check "run from config.toml" test $? -eq 0
check "same load.csv from config.toml" cmp -s "$work/a/load.csv" "$work/b/load.csv"
check "same config.toml" cmp -s "$work/a/config.toml" "$work/b/config.toml"
check "flags win over the file" test "$("$panel" --config "$work/a/config.toml" --k-s 5 --print-config | grep '^k_s')" = "k_s = 5"

printf 'k_x = 1\n' >"$work/bad.toml"
err=$("$panel" --config "$work/bad.toml" 2>&1 >/dev/null); code=$?
check "unknown key: exit 2 ($code)" test "$code" -eq 2
check "unknown key: one line naming it ($err)" test "$(printf '%s\n' "$err" | grep -c 'unknown key k_x (allowed keys: ')" -eq 1

impact=(--y-a 0.0101 --vy-a -0.1 --c-theta 0 --t-end 2e-4 --every 50)
"$pair" "${impact[@]}" --print-config >"$work/pair.toml"
check "pair prints its configuration" grep -q '^dt = ' "$work/pair.toml"
check "same pair CSV from the printed configuration" \
  cmp -s <("$pair" "${impact[@]}") <("$pair" --config "$work/pair.toml")

finish
