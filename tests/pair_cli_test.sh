#!/usr/bin/env bash
# rolldem-pair's command-line contract: the CSV header, exit code 2 with a one-line error for
# bad input, exit code 4 when the output cannot be written, exit code 0 and a finite run for
# good input. Usage: pair_cli_test.sh PATH/TO/rolldem-pair
set -u
pair="$1"
failures=0
passes=0
expect_code() {  # expected-code description args...
  local want="$1" what="$2"; shift 2
  local err; err=$("$pair" "$@" 2>&1 >/dev/null); local got=$?
  local lines; lines=$(printf '%s' "$err" | grep -c '')
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, wanted $want ($err)"; failures=$((failures + 1))
  elif [ "$want" -eq 2 ] && [ "$lines" -ne 1 ]; then
    echo "FAIL: $what: error is $lines lines, wanted one: $err"; failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
}
expect_code 2 "negative radius" --r-a -0.005 --y-a 0.02
expect_code 2 "NaN friction" --mu-s nan --y-a 0.02
expect_code 2 "negative friction" --mu-s -0.1 --y-a 0.02
expect_code 2 "infinite stiffness" --k-n inf --y-a 0.02
expect_code 2 "unknown flag" --bogus 1
expect_code 2 "not a number" --dt abc
expect_code 2 "unknown choice" --rolling-force sideways
expect_code 2 "dt above the stable limit" --y-a 0.0101 --c-theta 0 --dt 1e-4
expect_code 2 "coincident centres" --t-end 1e-6
expect_code 2 "unwritable output" --y-a 0.0101 --t-end 1e-6 --out /nonexistent-dir/x.csv
expect_code 2 "radius below a micron" --r-a 1e-9 --y-a 0.02
expect_code 2 "centre beyond a km" --x-a 1e5
expect_code 2 "too many steps" --y-a 0.0101 --t-end 1e3
expect_code 2 "output is a folder" --y-a 0.0101 --t-end 1e-6 --out /tmp
expect_code 2 "output is a device" --y-a 0.0101 --t-end 1e-6 --out /dev/null
expect_code 2 "unwritable output folder" --y-a 0.0101 --t-end 1e-6 --out /proc/x.csv
expect_code 2 "unknown integrator" --integrator rk4 --y-a 0.0101 --t-end 1e-6
expect_code 0 "help" --help
for integrator in leapfrog velocity-verlet euler; do
  expect_code 0 "--integrator $integrator" --y-a 0.0101 --t-end 1e-5 --integrator "$integrator"
done
expect_code 0 "dt above the limit, allowed" --y-a 0.0101 --c-theta 0 --dt 1e-5 --t-end 1e-5 --allow-unstable

# Standard output on a full disk: reported, exit code 4 (never a silent truncation).
err=$("$pair" --y-a 0.0101 --t-end 1e-5 2>&1 >/dev/full); got=$?
if [ "$got" -eq 4 ] && [ -n "$err" ]; then passes=$((passes + 1)); else echo "FAIL: /dev/full: exit $got ($err)"; failures=$((failures + 1)); fi

header=$("$pair" --y-a 0.0101 --vy-a -0.1 --c-theta 0 --t-end 2e-4 --every 50 | head -1)
want="t,x_a,y_a,theta_a,vx_a,vy_a,omega_a,x_b,y_b,theta_b,vx_b,vy_b,omega_b,u_n,f_n,f_t,f_s,f_r,m_r,kinetic,stored,dissipated"
if [ "$header" = "$want" ]; then passes=$((passes + 1)); else echo "FAIL: header is '$header'"; failures=$((failures + 1)); fi

# A head-on impact of equal grains through the executable: nearly elastic, so the velocities
# exchange (A stops, B leaves at nearly A's speed), and the run stays finite.
out=$(mktemp)
"$pair" --y-a 0.0101 --vy-a -0.1 --c-theta 0 --t-end 1.5e-3 --every 100 --out "$out"
last=$(tail -1 "$out")
if awk -F, '{ exit !($6 > -0.01 && $6 < 0.01 && $12 < -0.09) }' <<<"$last" && ! grep -qiE 'nan|inf' "$out"; then
  passes=$((passes + 1))
else
  echo "FAIL: impact: last row $last"; failures=$((failures + 1))
fi
rm -f "$out"
echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
