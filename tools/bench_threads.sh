#!/usr/bin/env bash
# 1 thread against 2 on rolldem-bench's dense panel (rolling case C), side by side: every round
# runs `--threads 1` and `--threads 2` once each (the order flips every round); prints each run,
# the median particle-steps per second of each count and their ratio, and checks that the state
# digests agree (the results must not depend on the thread count).
#
#   tools/bench_threads.sh [--rounds R] [--steps N] [--repeats K] [--bench PATH]
set -euo pipefail
cd "$(dirname "$0")/.."
rounds=6 steps=2000 repeats=3
source tools/bench_lib.sh
parse_options "rounds steps repeats bench" "$@"
ensure_bench
declare -A rates digests
one() {
  local t=$1 out
  out=$("$bench" --rolling C --threads "$t" --steps "$steps" --repeats "$repeats")
  local r d share
  r=$(sed -nE 's/.* ([0-9.e+]+) particle-steps\/s.*/\1/p' <<<"$out")
  share=$(sed -nE 's/.*CPU\/wall ([0-9]+)%.*/\1/p' <<<"$out")
  d=$(sed -nE 's/^state digest after [0-9]+ steps: ([0-9a-f]+)/\1/p' <<<"$out")
  rates[$t]+="$r "
  digests[$t]+="$d "
  printf "  threads %d: %s particle-steps/s, CPU/wall %s%% (digest %s)\n" "$t" "$r" "$share" "$d"
}
alternate_rounds "$rounds" 1 2
python3 - "${rates[1]}" "${rates[2]}" "${digests[1]}" "${digests[2]}" <<'EOF'
import statistics, sys
r1 = [float(v) for v in sys.argv[1].split()]
r2 = [float(v) for v in sys.argv[2].split()]
m1, m2 = statistics.median(r1), statistics.median(r2)
print(f"median particle-steps/s: 1 thread {m1:.4g} (range {min(r1):.3g}-{max(r1):.3g}), "
      f"2 threads {m2:.4g} (range {min(r2):.3g}-{max(r2):.3g}); ratio 2/1 {m2 / m1:.2f}")
d = set(sys.argv[3].split()) | set(sys.argv[4].split())
print("state digests: " + ("identical for 1 and 2 threads" if len(d) == 1 else f"DIFFER: {sorted(d)}"))
sys.exit(0 if len(d) == 1 else 1)
EOF
