#!/usr/bin/env bash
# The performance targets of issue 6 measured in one run, as the table of docs/performance.md:
# each target, what this machine gives now, and whether it is met.
#
#   tools/perf_targets.sh [--repeats R] [--cpu C] [--bench PATH]
#
#   - 1 core against LAMMPS on the dense panel (tools/lammps_compare.sh, R rounds): >= 5x;
#   - 2 threads against 1 on the dense panel (rolldem-bench --threads 1,2, inside one run, against
#     the mean of the two CPUs' 1-thread rates): >= 1.7x; beside it, the ratio with the 1-thread
#     turns not pinned (not judged);
#   - the state digest on 1, 2 and 3 threads: the same;
#   - the 1e6-grain panel's peak memory: <= 400 B/grain;
#   - the cost per particle-step from 990 to 1e6 grains: flat (reported as the growth, met at
#     +10% or less: the issue gives no number); the cost per contact-step beside it, not judged
#     (the 990-grain panel's edge leaves its grains 2.87 closed contacts each, 1e6's 3.00);
#   - the broad phase's share of the dense panel's step, from perf's samples where perf runs:
#     < 15%.
# Single-thread runs are pinned to CPU C (default 1) when taskset is there. About a minute with
# R = 3. The host's state matters: the 2-thread row gives a cache line's round trip between the
# CPUs (build/bin/rolldem-cores) before and after its runs; quote the table with its time.
set -euo pipefail
cd "$(dirname "$0")/.."
repeats=3 cpu=1
source tools/bench_lib.sh
parse_options "repeats cpu bench" "$@"
ensure_bench
pin=()
command -v taskset >/dev/null && pin=(taskset -c "$cpu")
# "median of ...: X ns/particle-step" and "(VmHWM) ... = B B/grain" of one rolldem-bench run.
ns_of() { sed -nE 's/^median of .*: ([0-9.]+) ns\/particle-step.*/\1/p' <<<"$1"; }
# "...: X ns/contact-step" and the closed contacts a grain ("grains N, closed contacts C, ...").
contact_ns_of() { sed -nE 's/^median of .* ([0-9.]+) ns\/contact-step.*/\1/p' <<<"$1"; }
per_grain_of() {
  sed -nE 's/^grains ([0-9]+), closed contacts ([0-9]+),.*/\1 \2/p' <<<"$1" | awk '{ printf "%.3f", $2 / $1 }'
}
bytes_of() { sed -nE 's/.*\(VmHWM\) [0-9.]+ MiB = ([0-9]+) B\/grain.*/\1/p' <<<"$1"; }
echo "load before: $(uptime)" >&2

echo "1/5 rolldem against LAMMPS (dense panel, $repeats rounds)" >&2
compare=$("${pin[@]}" tools/lammps_compare.sh --repeats "$repeats" --bench "$bench")
lammps_line=$(grep "^median particle-steps per wall second" <<<"$compare" || true)
read -r rate_r rate_l ratio_l < <(sed -nE \
  's/.*: rolldem ([0-9.e+]+), LAMMPS ([0-9.e+]+); ratio rolldem\/LAMMPS ([0-9.]+).*/\1 \2 \3/p' \
  <<<"$lammps_line") || true

echo "2/5 2 threads against 1 (dense panel)" >&2
# The host's state, before and after: a cache line's round trip between the two CPUs, ns
# (rolldem-cores beside the bench). The 2-thread ratio follows it: 1.94-1.99 at ~120 ns; at
# 330-450 ns 1.6-1.7 as judged here, 1.75-1.8 not pinned (docs/benchmarks.md, session 26).
cores="$(dirname "$bench")/rolldem-cores"
round_trip() {
  [[ -x "$cores" && $(nproc) -ge 2 ]] || return 0
  "$cores" | sed -nE 's/.*round trip ([0-9]+) ns.*/\1/p'
}
trip_before=$(round_trip)
cpus=()
[[ ${#pin[@]} -gt 0 && $(nproc) -ge 2 ]] && cpus=(--one-thread-cpus "0,1")
threads=$("$bench" --rolling C --threads 1,2 "${cpus[@]}" --steps 500 --repeats 11)
two_thread_ratio() {  # the last "against ..." median of rounds in rolldem-bench's output $1
  sed -nE 's/^  against (the mean of those CPUs|1 thread): [0-9.]+ \(ratio of the medians\), ([0-9.]+) \(median.*/\2/p' \
    <<<"$1" | tail -n 1
}
ratio_t=$(two_thread_ratio "$threads")
# The same with the 1-thread turns not pinned, for the record only (the target is judged on the
# pinned turns): here the 2-thread turns run ~5% slower after pinned ones (docs/benchmarks.md,
# session 25).
ratio_unpinned=""
if [[ ${#cpus[@]} -gt 0 ]]; then
  ratio_unpinned=$(two_thread_ratio "$("$bench" --rolling C --threads 1,2 --steps 500 --repeats 11)")
fi

trip_after=$(round_trip)
host=""  # for the 2-thread row
[[ -n "$trip_before" && -n "$trip_after" ]] &&
  host="a cache line's round trip between the CPUs $trip_before ns before, $trip_after ns after"

echo "3/5 the state digest on 1, 2 and 3 threads" >&2
digests=()
for t in 1 2 3; do
  digests+=("$("$bench" --rolling C --steps 500 --repeats 1 --dt 2e-7 --threads "$t" |
               sed -nE 's/^state digest after [0-9]+ steps: ([0-9a-f]+)/\1/p')")
done
same_bits=0
[[ "${digests[0]}" == "${digests[1]}" && "${digests[0]}" == "${digests[2]}" ]] && same_bits=1

# The smallest and the largest of the scale sizes (bench_lib.sh), at their time step.
read -r small_columns small_rows <<<"${scale_sizes[0]}"
read -r large_columns large_rows <<<"${scale_sizes[-1]}"
echo "4/5 $(scale_grains "$small_columns" "$small_rows") and $(scale_grains "$large_columns" "$large_rows") grains" >&2
small=$("${pin[@]}" "$bench" --rolling C --columns "$small_columns" --rows "$small_rows" --steps 10000 \
          --repeats 5 --dt "$scale_dt")
large=$("${pin[@]}" "$bench" --rolling C --columns "$large_columns" --rows "$large_rows" --steps 60 \
          --repeats 5 --dt "$scale_dt")
ns_small=$(ns_of "$small") ns_large=$(ns_of "$large") bytes_large=$(bytes_of "$large")
cns_small=$(contact_ns_of "$small") cns_large=$(contact_ns_of "$large")
cpg_small=$(per_grain_of "$small") cpg_large=$(per_grain_of "$large")

echo "5/5 the broad phase's share of the dense panel's step" >&2
share=""
if command -v perf >/dev/null; then
  data=$(mktemp)
  if "${pin[@]}" perf record -q -e cpu-clock -F 2000 -o "$data" \
       "$bench" --rolling C --steps 4000 --repeats 1 --dt 2e-7 >/dev/null 2>&1; then
    # The step's samples: everything once the benchmark steps (setup is a small part at 4000
    # steps); the broad phase: BroadPhase, its box test and Box2D's tree.
    share=$(perf report -i "$data" --no-children --sort symbol --stdio 2>/dev/null |
              awk '/^ +[0-9.]+%/ { p = $1; sub("%", "", p); total += p;
                                   if ($0 ~ /BroadPhase|mark_avx|mark_baseline|mark_grains|b2DynamicTree/) bp += p }
                   END { if (total > 0) printf "%.1f", 100 * bp / total }')
  fi
  rm -f "$data"
fi
echo "load after: $(uptime)" >&2
for value in rate_r rate_l ratio_l ratio_t ns_small ns_large bytes_large cns_small cns_large \
             cpg_small cpg_large; do
  [[ -n "${!value:-}" ]] || { echo "perf_targets.sh: no $value in the runs' output (a format changed?)" >&2; exit 1; }
done

awk -v rr="$rate_r" -v rl="$rate_l" -v q="$ratio_l" -v t="$ratio_t" -v tu="$ratio_unpinned" -v bits="$same_bits" \
    -v host="$host" -v d="${digests[*]}" -v s="$ns_small" -v l="$ns_large" -v b="$bytes_large" -v bp="$share" \
    -v cs="$cns_small" -v cl="$cns_large" -v ps="$cpg_small" -v pl="$cpg_large" '
function verdict(ok) { return ok ? "met" : "not met" }
BEGIN {
  growth = 100 * (l / s - 1)
  print "| target | now | |"
  print "|---|---|---|"
  printf "| >= 5x LAMMPS on 1 core, dense panel | %.2fx (rolldem %s, LAMMPS %s particle-steps/s) | %s |\n", q, rr, rl, verdict(q >= 5)
  notes = tu == "" ? "" : sprintf("1-thread turns pinned to each CPU; %.3f not pinned", tu)
  if (host != "") notes = notes == "" ? host : notes "; " host
  printf "| 2 threads >= 1.7x the 1-thread rate | %.3f%s | %s |\n", t, notes == "" ? "" : " (" notes ")", verdict(t >= 1.7)
  printf "| the same bits on 1, 2, 3 threads | %s | %s |\n", d, verdict(bits == 1)
  printf "| 1e6 grains <= 400 B/grain | %d B/grain, %.2f ns/particle-step | %s |\n", b, l, verdict(b <= 400)
  # Judged a particle-step, as the issue asks; a contact-step beside it, since the edge of the
  # small panel gives its grains fewer contacts each.
  printf "| flat cost, 990 grains to 1e6 | %.2f -> %.2f ns/particle-step: %+.0f%% (a contact-step %.2f -> %.2f ns, %+.0f%%; %s -> %s closed contacts a grain) | %s |\n", s, l, growth, cs, cl, 100 * (cl / cs - 1), ps, pl, verdict(growth <= 10)
  if (bp == "") print "| broad phase < 15% of a dense step | (perf not available) | |"
  else printf "| broad phase < 15%% of a dense step | %s%% of the samples | %s |\n", bp, verdict(bp < 15)
}'
