#!/usr/bin/env bash
# The --quality presets of a scene side by side: every round runs `--quality standard` and
# `--quality preview` once each (the order flips every round), the whole process timed; prints
# each run, the median wall time of each preset, the ratio and the steps each took.
#
#   tools/bench_presets.sh [--scene panel|slope] [--rounds R] [--until U] [--threads T]
#     --until: the loading displacement, m (default: the scene's full run)
set -euo pipefail
cd "$(dirname "$0")/.."
scene=panel rounds=3 until="" threads=1
source tools/bench_lib.sh
parse_options "scene rounds until threads" "$@"
exe=build/bin/rolldem-$scene
[[ -x "$exe" ]] || { echo "$(basename "$0"): no $exe (run tools/build.sh)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
window=()
[[ -n "$until" ]] && window=(--until "$until" --snapshots "$until")
declare -A walls steps
one() {
  local q=$1 start end
  start=$(date +%s.%N)
  "$exe" --quality "$q" --threads "$threads" --no-pictures "${window[@]}" --out "$work/$q" 2>/dev/null
  end=$(date +%s.%N)
  local wall; wall=$(python3 -c "print(f'{$end - $start:.2f}')")
  steps[$q]=$(sed -nE 's/.*"steps": ([0-9]+),.*/\1/p' "$work/$q/run.json")
  walls[$q]+="$wall "
  printf "  %-8s %7s s, %s steps\n" "$q" "$wall" "${steps[$q]}"
}
alternate_rounds "$rounds" standard preview
python3 - "${walls[standard]}" "${walls[preview]}" "${steps[standard]}" "${steps[preview]}" <<'PY'
import statistics, sys
s = [float(v) for v in sys.argv[1].split()]
p = [float(v) for v in sys.argv[2].split()]
ms, mp = statistics.median(s), statistics.median(p)
print(f"median wall: standard {ms:.2f} s (range {min(s):.2f}-{max(s):.2f}), preview {mp:.2f} s "
      f"(range {min(p):.2f}-{max(p):.2f}); standard / preview {ms / mp:.2f}; steps "
      f"{sys.argv[3]} / {sys.argv[4]} = {int(sys.argv[3]) / int(sys.argv[4]):.2f}")
PY
