#!/usr/bin/env bash
# Cost per particle-step and memory per grain of rolldem-bench's dense hexagonal panel from 1e3
# to 1e6 grains (rolling case C, 1 thread), side by side: every round runs each size once, the
# order reversed every other round; prints each run and the medians per size.
#
#   tools/bench_scale.sh [--rounds R] [--threads N] [--bench PATH]
#
# Each run times 3 repeats of max(100, 2e7 / grains) steps (200-20,000: some seconds each) after
# the benchmark's 100 warm-up steps, at the dt of the 4950-grain panel (--dt: the lattice's spring
# limit does not depend on its size, and the stability estimate of a 1e6-grain network would take
# minutes and would dominate the peak memory). Memory: the process's peak resident set (VmHWM)
# divided by the grains, which includes the ~5 MB of any process (libraries, stack): it matters
# at 1e3 grains, not at 1e6.
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=2 threads=1
source tools/bench_lib.sh
parse_options "rounds threads bench" "$@"
ensure_bench
results=$(mktemp)
trap 'rm -f "$results"' EXIT
echo "load before: $(uptime)"
for ((k = 0; k < rounds; ++k)); do
  order=()  # scale_sizes, reversed in odd rounds
  for ((i = 0; i < ${#scale_sizes[@]}; ++i)); do
    if ((k % 2 == 1)); then order=("${scale_sizes[i]}" "${order[@]}"); else order+=("${scale_sizes[i]}"); fi
  done
  for cr in "${order[@]}"; do
    read -r columns rows <<<"$cr"
    steps=$(scale_steps "$(scale_grains "$columns" "$rows")")
    out=$(OMP_NUM_THREADS="$threads" "$bench" --rolling C --threads "$threads" --columns "$columns" \
            --rows "$rows" --steps "$steps" --repeats 3 --dt "$scale_dt")
    grains=$(sed -nE 's/^grains ([0-9]+), closed contacts ([0-9]+).*/\1 \2/p' <<<"$out")
    nsp=$(sed -nE 's/.*: ([0-9.]+) ns\/particle-step, ([0-9.]+) ns\/contact-step.*/\1 \2/p' <<<"$out")
    mem=$(sed -nE 's/.*\(VmHWM\) ([0-9.]+) MiB = ([0-9]+) B\/grain.*/\1 \2/p' <<<"$out")
    cpu=$(sed -nE 's/^process CPU time: median ([0-9.]+) ns\/particle-step.*/\1/p' <<<"$out")
    echo "$grains $nsp $mem $cpu $steps" | tee -a "$results" |
      awk '{printf "  %8d grains, %8d contacts: %7.2f ns/particle-step (CPU time %7.2f), %6.2f ns/contact-step, peak RSS %7.1f MiB = %4d B/grain (3 x %d steps)\n", $1, $2, $3, $7, $4, $5, $6, $8}'
  done
done
echo "load after: $(uptime)"
echo "medians over $rounds rounds:"
echo "| grains | closed contacts | ns / particle-step (wall) | ns / particle-step (CPU time) | ns / contact-step (wall) | particle-steps / s (wall) | peak RSS, MiB | B / grain |"
echo "|---|---|---|---|---|---|---|---|"
python3 - "$results" <<'EOF'
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    f = line.split()
    rows.setdefault(int(f[0]), []).append([float(v) for v in f[1:]])
for n in sorted(rows):
    med = [statistics.median(c) for c in zip(*rows[n])]
    print(f"| {n} | {int(med[0])} | {med[1]:.1f} | {med[5]:.1f} | {med[2]:.1f} | {1e9 / med[1]:.3g} | {med[3]:.1f} | {med[4]:.0f} |")
EOF
