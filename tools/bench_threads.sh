#!/usr/bin/env bash
# 1 thread against 2 on rolldem-bench's dense panel (rolling case C), side by side: every round
# runs `--threads 1` and `--threads 2` once each (the order flips every round); prints each run,
# the median particle-steps per second of each count and their ratio, and checks that the state
# digests agree (the results must not depend on the thread count).
# With taskset and two CPUs, each round also runs `--threads 1` pinned to CPU 0 and to CPU 1: a
# VM's two vCPUs can run at different speeds for minutes (1.75e7 against 1.33e7 particle-steps/s
# measured here); cut evenly, a 2-thread run would go at the pace of the slower. The script then
# also prints each CPU's 1-thread median and the ratios against the faster one (the strict
# measure: with vCPUs at s and f > s, two threads reach (s + f) / f < 2 at best), the slower one
# and their mean (2 at best, whatever the two speeds: the threads' cuts follow them,
# src/thread_balance.h).
# Last, the same ratios measured inside one run (`rolldem-bench --threads 1,2`, with
# `--one-thread-cpus 0,1` where it pins): the counts take turns every 500 steps, tens of
# milliseconds, so both see the same host, which separate runs minutes apart do not (the same
# binary's 2-thread rate moved from 4.2e7 to 6.1e7 within ten minutes, docs/benchmarks.md).
#
#   tools/bench_threads.sh [--rounds R] [--steps N] [--repeats K] [--bench PATH]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=6 steps=2000 repeats=3
source tools/bench_lib.sh
parse_options "rounds steps repeats bench" "$@"
ensure_bench
declare -A rates digests
pin=0
command -v taskset >/dev/null && (($(nproc) >= 2)) && pin=1
one() {
  local t=$1 out
  if [[ $t == 1 && $pin == 1 ]]; then one cpu0; one cpu1; fi
  case $t in
    cpu0) out=$(taskset -c 0 "$bench" --rolling C --threads 1 --steps "$steps" --repeats "$repeats") ;;
    cpu1) out=$(taskset -c 1 "$bench" --rolling C --threads 1 --steps "$steps" --repeats "$repeats") ;;
    *) out=$("$bench" --rolling C --threads "$t" --steps "$steps" --repeats "$repeats") ;;
  esac
  local r d share
  r=$(sed -nE 's/.* ([0-9.e+]+) particle-steps\/s.*/\1/p' <<<"$out")
  share=$(sed -nE 's/.*CPU\/wall ([0-9]+)%.*/\1/p' <<<"$out")
  d=$(sed -nE 's/^state digest after [0-9]+ steps: ([0-9a-f]+)/\1/p' <<<"$out")
  rates[$t]+="$r "
  digests[$t]+="$d "
  printf "  threads %s: %s particle-steps/s, CPU/wall %s%% (digest %s)\n" "$t" "$r" "$share" "$d"
}
alternate_rounds "$rounds" 1 2
turns=(--threads 1,2)
((pin)) && turns+=(--one-thread-cpus 0,1)
echo "in one run, taking turns every 500 steps (${turns[*]}):"
"$bench" --rolling C "${turns[@]}" --steps 500 --repeats $((4 * rounds + 1)) |
  sed -nE '/particle-steps\/s$|^rate of|^  against/s/^/  /p'
python3 - "${rates[1]}" "${rates[2]}" "${digests[1]}" "${digests[2]}" "${rates[cpu0]:-}" "${rates[cpu1]:-}" "${digests[cpu0]:-} ${digests[cpu1]:-}" <<'EOF'
import statistics, sys
r1 = [float(v) for v in sys.argv[1].split()]
r2 = [float(v) for v in sys.argv[2].split()]
m1, m2 = statistics.median(r1), statistics.median(r2)
print(f"median particle-steps/s: 1 thread {m1:.4g} (range {min(r1):.3g}-{max(r1):.3g}), "
      f"2 threads {m2:.4g} (range {min(r2):.3g}-{max(r2):.3g}); ratio 2/1 {m2 / m1:.2f}")
if sys.argv[5]:
    c0 = statistics.median(float(v) for v in sys.argv[5].split())
    c1 = statistics.median(float(v) for v in sys.argv[6].split())
    print(f"1 thread pinned: CPU 0 {c0:.4g}, CPU 1 {c1:.4g} (CPU 1/0 {c1 / c0:.2f}); "
          f"ratio 2 threads / faster CPU {m2 / max(c0, c1):.2f}, / slower CPU {m2 / min(c0, c1):.2f}, "
          f"/ their mean {2 * m2 / (c0 + c1):.2f}")
d = set(sys.argv[3].split()) | set(sys.argv[4].split()) | set(sys.argv[7].split())
print("state digests: " + ("identical for 1 and 2 threads" if len(d) == 1 else f"DIFFER: {sorted(d)}"))
sys.exit(0 if len(d) == 1 else 1)
EOF
