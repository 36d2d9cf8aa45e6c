#!/usr/bin/env bash
# The sweep's charts: after a sweep of tests/data/fake_scene.sh, collect draws the overlaid load
# curves and the strain small multiples (tools/plot_sweep.py), at the last snapshot and at a
# chosen displacement. Usage: plot_sweep_test.sh PATH/TO/rolldem-sweep
set -u
sweep="$1"
fake="$(cd "$(dirname "$0")" && pwd)/data/fake_scene.sh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$sweep" fake --executable "$fake" --set k_s=1,2 --out "$work/s" --jobs 2 --no-pictures 2>/dev/null || exit 1
"$sweep" collect "$work/s" --maps-at 0.001 2>/dev/null || { echo "FAIL: collect"; exit 1; }
for png in sweep-loads.png sweep-effective-strain.png; do
  [ -s "$work/s/$png" ] || { echo "FAIL: no $png"; exit 1; }
done
echo "charts drawn"
