#!/usr/bin/env bash
# rolldem against LAMMPS at every size of tools/bench_scale.sh (990 to 1000405 grains of the
# dense hexagonal panel, rolling case C, 1 thread each): tools/lammps_compare.sh at each size,
# then one table of both codes' ns per particle-step (medians), their ratio, and how each one's
# cost grows from the smallest panel. It says whether a growth of the cost with the size is
# rolldem's or the machine's memory: LAMMPS runs the same packings on the same core.
#
#   tools/lammps_scale.sh [--repeats R] [--bench PATH]
#
# Each size runs max(100, 2e7 / grains) steps a round, R rounds (default 3), the order of the two
# codes flipped every round (lammps_compare.sh); about 8 minutes with R = 3. Wall-clock medians
# (lammps_compare.sh prints the CPU-time ones too). Needs `lmp` (lammps_compare.sh installs the
# Debian package lammps when it is missing and it runs as root).
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=3
source tools/bench_lib.sh
parse_options "repeats bench" "$@"
ensure_bench
results=$(mktemp)
trap 'rm -f "$results"' EXIT
for cr in "${scale_sizes[@]}"; do
  read -r columns rows <<<"$cr"
  grains=$(scale_grains "$columns" "$rows")
  steps=$(scale_steps "$grains")
  echo "== $grains grains, $steps steps x $repeats"
  out=$(tools/lammps_compare.sh --columns "$columns" --rows "$rows" --steps "$steps" \
          --repeats "$repeats" --bench "$bench")
  grep -E "^  (rolldem|lammps): " <<<"$out"
  median=$(grep "^median particle-steps per wall second" <<<"$out") ||
    { echo "lammps_scale.sh: no medians from lammps_compare.sh: $out" >&2; exit 1; }
  # "median ...: rolldem R, LAMMPS L; ratio ..." -> grains R L
  row=$(sed -nE "s/.*: rolldem ([0-9.e+]+), LAMMPS ([0-9.e+]+);.*/$grains \1 \2/p" <<<"$median")
  [[ -n "$row" ]] || { echo "lammps_scale.sh: unexpected medians line: $median" >&2; exit 1; }
  echo "$row" >>"$results"
done
echo "medians, particle-steps per wall second turned into ns per particle-step:"
echo "| grains | rolldem, ns | LAMMPS, ns | LAMMPS / rolldem | rolldem against $(head -n 1 "$results" | cut -d' ' -f1) grains | LAMMPS against it |"
echo "|---|---|---|---|---|---|"
python3 - "$results" <<'EOF'
import sys
rows = [[float(v) for v in line.split()] for line in open(sys.argv[1])]
first_r, first_l = 1e9 / rows[0][1], 1e9 / rows[0][2]
for grains, rate_r, rate_l in rows:
    ns_r, ns_l = 1e9 / rate_r, 1e9 / rate_l
    print(f"| {int(grains)} | {ns_r:.1f} | {ns_l:.1f} | {ns_l / ns_r:.2f} | "
          f"{100 * (ns_r / first_r - 1):+.0f}% | {100 * (ns_l / first_l - 1):+.0f}% |")
EOF
