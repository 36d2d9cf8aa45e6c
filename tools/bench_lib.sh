# Shared by the benchmark scripts in tools/ (sourced, not run).

# parse_options "name1 name2 ..." "$@": sets the shell variable `name` from each `--name value`;
# -h/--help prints the calling script's header comment (its lines 2 to the first blank one).
parse_options() {
  local allowed=" $1 "
  shift
  while [[ $# -gt 0 ]]; do
    if [[ "$1" == -h || "$1" == --help ]]; then
      sed -n '2,/^$/p' "$0" | sed -n '/^#/p'
      exit 0
    fi
    local name=${1#--}
    if [[ "$1" != --* || "$allowed" != *" $name "* || $# -lt 2 ]]; then
      echo "$(basename "$0"): unknown argument or missing value: $1" >&2
      exit 2
    fi
    printf -v "$name" '%s' "$2"
    shift 2
  done
}

# Sets $bench to build/bin/rolldem-bench, building it (Release) if it is missing, unless the
# script's --bench PATH named another (e.g. a build of another commit, to compare side by side).
ensure_bench() {
  if [[ -n "${bench:-}" ]]; then
    [[ -x "$bench" ]] || { echo "$(basename "$0"): --bench $bench is not an executable" >&2; exit 2; }
    return
  fi
  bench=build/bin/rolldem-bench
  if [[ ! -x "$bench" ]]; then
    cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build build -j "$(nproc)" --target rolldem-bench
  fi
}

# The scale sizes (columns rows of rolldem-bench's hexagonal panel: 990, 9941, 99905 and
# 1000405 grains) and the steps a run times at each: max(100, 2e7 / grains), some seconds.
scale_sizes=("44 23" "141 71" "447 224" "1414 708")
# Their time step, s: 0.5 x the spring limit of the 4950-grain panel (rolldem-bench's default; the
# lattice's limit does not depend on its size, and a 1e6-grain stability estimate takes minutes).
scale_dt=5.8774956710469827e-07
scale_grains() { echo $(( $1 * $2 - $1 / 2 )); }  # columns rows
scale_steps() { local s=$(( 20000000 / $1 )); (( s < 100 )) && s=100; echo "$s"; }  # grains

# alternate_rounds R A B: R rounds of the caller's `one A` and `one B`, the order flipped every
# round so that neither always runs first, between two lines of the load average.
alternate_rounds() {
  local rounds=$1 a=$2 b=$3 k
  echo "load before: $(uptime)"
  for ((k = 0; k < rounds; ++k)); do
    echo "round $((k + 1))"
    if ((k % 2 == 0)); then one "$a"; one "$b"; else one "$b"; one "$a"; fi
  done
  echo "load after: $(uptime)"
}
