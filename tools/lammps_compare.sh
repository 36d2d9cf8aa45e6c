#!/usr/bin/env bash
# Cost of one step, rolldem against LAMMPS, on the same packing, side by side.
#
#   tools/lammps_compare.sh [--steps N] [--repeats R] [--warmup W] [--columns C] [--rows R]
#                           [--keep DIR] [--bench PATH] [--baseline PATH]
#
# rolldem-bench writes its dense S.G. packing (4950 grains by default, spacing shrunk by 1e-4,
# perimeter held) as a LAMMPS data file with the time step it uses (--write-lammps-data); this
# script writes a LAMMPS input for the same grains, masses, perimeter, dt, skin and number of
# steps, then runs `lmp` (serial, 1 thread) and `rolldem-bench --rolling C --threads 1`
# alternately, R times each (the order flips every round), and prints each run's particle-steps
# per second, the medians and their ratio. Both time only their stepping loop, after W warm-up
# steps (rolldem: its 100 warm-up steps; LAMMPS: `run W`, then `run N`, whose "Loop time"
# excludes the setup). This compares COST, not results: the laws differ (docs/benchmarks.md).
# --baseline PATH runs a second rolldem-bench (a build of another commit) in every round too.
# Installs the Debian package `lammps` if `lmp` is missing (apt-get; needs root).
set -euo pipefail
cd "$(dirname "$0")/.."

steps=2000 repeats=3 warmup=100 columns=100 rows=50 keep="" baseline=""
source tools/bench_lib.sh
parse_options "steps repeats warmup columns rows keep bench baseline" "$@"
if [[ "$warmup" != 100 ]]; then
  echo "lammps_compare.sh: rolldem-bench's warm-up is fixed at 100 steps; --warmup only changes LAMMPS's" >&2
fi

ensure_bench
if [[ -n "$baseline" && ! -x "$baseline" ]]; then
  echo "lammps_compare.sh: --baseline $baseline is not an executable" >&2
  exit 2
fi
if ! command -v lmp >/dev/null; then
  echo "lammps_compare.sh: installing the Debian package lammps" >&2
  if [[ $(id -u) -ne 0 ]]; then
    echo "lammps_compare.sh: lmp is missing and installing it needs root (apt-get install lammps)" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends lammps >/dev/null ||
    { apt-get update >/dev/null && DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends lammps >/dev/null; }
fi

work=${keep:-$(mktemp -d)}
mkdir -p "$work"
[[ -n "$keep" ]] || trap 'rm -rf "$work"' EXIT

"$bench" --rolling C --columns "$columns" --rows "$rows" --write-lammps-data "$work/packing.data" >/dev/null
title=$(head -n 1 "$work/packing.data")
field() { sed -E "s/.* $1=([^ ]+).*/\1/" <<<"$title"; }
dt=$(field dt) mass=$(field mass) skin=$(field skin) grains=$(field grains)
# rolldem's Box2D tree fattens every box by `skin` on each side: pairs are kept up to a gap of
# 2 skin, and a box is re-inserted when its grain has moved `skin`. LAMMPS's neighbour skin s
# keeps pairs up to a gap of s and rebuilds when an atom has moved s/2: s = 2 skin is the match.
neighbor_skin=$(python3 -c "print(repr(2.0 * $skin))")

# Table I, rolling case C (scenes/panel.cpp), in LAMMPS's pair granular:
#   normal:     hooke k_n = 2.5e8 N/m, damping velocity: eta_n = 0.4 N s/m (= c_n)
#               (rolldem: k_N = k_n exp(u_N / (r_A + r_B)), here exp(1e-4) = 1 + 1e-4)
#   tangential: linear_history k_t = 1e8 N/m, x_gamma_t = 1 (eta_t = eta_n = 0.4 = c_s), mu = 0.5
#   rolling:    sds k_roll = 1e8 N/m (= k_r of case C), gamma_roll = 0.4 N s/m (= c_r),
#               mu_roll = 0.05 (= mu_r)
#   rolldem's rolling moment (k_theta 2.5, c_theta 0.4, e 1e-4) and its total tangential cap have
#   no counterpart in LAMMPS: rolldem computes them, LAMMPS does not.
cat >"$work/in.bench" <<EOF
# rolldem-bench's packing in LAMMPS: written by tools/lammps_compare.sh
units           si
dimension       2
boundary        f f p
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          on
read_data       $work/packing.data
set             type 1*2 mass $mass
group           mobile type 1
group           held type 2
pair_style      granular
pair_coeff      * * hooke 2.5e8 0.4 damping velocity tangential linear_history 1e8 1.0 0.5 rolling sds 1e8 0.4 0.05
neighbor        $neighbor_skin bin
neigh_modify    delay 0 every 1 check yes
# The perimeter is held as in rolldem: its grains are never integrated (zero velocity, fixed).
fix             integrate mobile nve/sphere disc
fix             plane all enforce2d
timestep        $dt
compute         touching all contact/atom
compute         contacts all reduce sum c_touching
variable        contacts equal c_contacts/2
thermo_style    custom step atoms ke v_contacts
thermo          0
thermo_modify   norm no
run             $warmup
run             $steps
EOF

rate() { python3 -c "print('%.4g' % ($1))"; }
rolldem_rates=() lammps_rates=() rolldem_cpu_rates=() lammps_cpu_rates=()
baseline_rates=() baseline_cpu_rates=()
# run_rolldem BINARY LABEL RATES CPU_RATES: one run, its rates appended to the two named arrays.
run_rolldem() {
  local binary=$1 label=$2
  local -n rates_out=$3 cpu_rates_out=$4
  local out
  out=$(OMP_NUM_THREADS=1 "$binary" --rolling C --threads 1 --columns "$columns" --rows "$rows" \
          --steps "$steps" --repeats 1)
  grep -q "grains $grains," <<<"$out" || { echo "rolldem-bench: unexpected output: $out" >&2; exit 1; }
  local r c
  r=$(sed -nE 's/.* ([0-9.e+]+) particle-steps\/s.*/\1/p' <<<"$out")
  c=$(sed -nE 's/.* ([0-9.e+]+) particle-steps per CPU-second.*/\1/p' <<<"$out")
  rates_out+=("$r")
  cpu_rates_out+=("$c")
  echo "  $label: $(sed -n 1p <<<"$out" | cut -d, -f2) -> $(rate "$r") particle-steps/s, $(rate "$c") per CPU-second"
}
run_rolldems() {
  run_rolldem "$bench" rolldem rolldem_rates rolldem_cpu_rates
  if [[ -n "$baseline" ]]; then
    run_rolldem "$baseline" baseline baseline_rates baseline_cpu_rates
  fi
}
run_lammps() {
  local log="$work/lammps.log"
  OMP_NUM_THREADS=1 lmp -in "$work/in.bench" -log "$log" -screen none ||
    { echo "lmp failed; its log:" >&2; tail -n 30 "$log" >&2; exit 1; }
  local loop
  loop=$(grep -E "^Loop time of .* for $steps steps with $grains atoms" "$log" | tail -n 1 |
           awk '{print $4}')
  [[ -n "$loop" ]] || { echo "no loop time for $steps steps in $log" >&2; tail -n 30 "$log" >&2; exit 1; }
  # LAMMPS's "NN% CPU use" of the timed run: the process's CPU time over the loop's wall time.
  local cpu_share
  cpu_share=$(sed -nE 's/^([0-9.]+)% CPU use with.*/\1/p' "$log" | tail -n 1)
  local r c
  r=$(python3 -c "print(repr($grains * $steps / $loop))")
  c=$(python3 -c "print(repr($grains * $steps / ($loop * $cpu_share / 100.0)))")
  lammps_rates+=("$r")
  lammps_cpu_rates+=("$c")
  local contacts
  contacts=$(awk '/Step +Atoms/ {getline; c=$4} END {print c}' "$log")
  echo "  lammps:  $contacts contacts at the end, loop $loop s ($cpu_share% CPU) -> $(rate "$r") particle-steps/s, $(rate "$c") per CPU-second"
}

echo "rolldem vs LAMMPS (LAMMPS $(lmp -h | sed -n 's/^Large-scale[^-]*- //p' | head -n 1)), $grains grains, dt $dt s, $steps steps x $repeats, 1 thread each"
echo "load before: $(uptime)"
for ((k = 0; k < repeats; ++k)); do
  echo "round $((k + 1))"
  if ((k % 2 == 0)); then run_rolldems; run_lammps; else run_lammps; run_rolldems; fi
done
echo "load after: $(uptime)"
# Wall clock: what a user waits for. Per CPU-second: the same work counted only while each
# process ran, which the other processes of a shared machine distort far less.
python3 - "${rolldem_rates[*]}" "${lammps_rates[*]}" "${rolldem_cpu_rates[*]}" "${lammps_cpu_rates[*]}" \
  "${baseline_rates[*]}" "${baseline_cpu_rates[*]}" <<'EOF'
import statistics, sys
for label, a, b, c in (("particle-steps per wall second", sys.argv[1], sys.argv[2], sys.argv[5]),
                       ("particle-steps per CPU-second", sys.argv[3], sys.argv[4], sys.argv[6])):
    rolldem = [float(v) for v in a.split()]
    lammps = [float(v) for v in b.split()]
    mr, ml = statistics.median(rolldem), statistics.median(lammps)
    line = f"median {label}: rolldem {mr:.4g}, LAMMPS {ml:.4g}; ratio rolldem/LAMMPS {mr / ml:.2f}"
    if c.split():
        mb = statistics.median(float(v) for v in c.split())
        line += f"; baseline {mb:.4g} (rolldem/baseline {mr / mb:.2f}, baseline/LAMMPS {mb / ml:.2f})"
    print(line)
EOF
# LAMMPS's own split of its last timed run (Pair: the force loop; Neigh: list rebuilds; Modify:
# the fixes, i.e. the integration).
awk '/^MPI task timing breakdown/ {buf = ""; n = 9} n > 0 {buf = buf $0 "\n"; n--} END {printf "%s", buf}' \
  "$work/lammps.log" | sed 's/^/  lammps, last timed run | /'
