#!/bin/sh
# A stand-in for a scene executable in the sweep tests (no simulation). Takes --out DIR,
# --fail N (the run's exit code, default 0), --bad (refused like a bad flag: exit 2) and any
# other --flag VALUE; --print-config prints the flags as a configuration. A run appends its
# folder to $FAKE_SCENE_LOG and writes what a scene writes: config.toml, load.csv, a snapshot.
key_of() {  # --k-s -> $key = k_s, without starting a process
  rest=${1#--}; key=""
  while [ -n "$rest" ]; do
    c=${rest%"${rest#?}"}; rest=${rest#?}
    if [ "$c" = - ]; then key="${key}_"; else key="$key$c"; fi
  done
}
out=""; code=0; print=0; config=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --print-config) print=1; shift ;;
    --no-pictures) shift ;;
    --bad) echo "fake-scene: error: --bad: refused (allowed: nothing)" >&2; exit 2 ;;
    --fail) code="$2"; config="${config}fail = $2\n"; shift 2 ;;
    --*) key_of "$1"; config="${config}${key} = \"$2\"\n"; shift 2 ;;
    *) echo "fake-scene: error: unexpected $1" >&2; exit 2 ;;
  esac
done
if [ "$print" -eq 1 ]; then printf '%b' "$config"; exit 0; fi
if [ -n "$FAKE_SCENE_LOG" ]; then echo "$out" >> "$FAKE_SCENE_LOG"; fi
mkdir -p "$out"
printf '%b' "$config" > "$out/config.toml"
printf 'displacement,load,dissipated\n0.001,10,1\n0.002,30,2\n0.003,20,4\n' > "$out/load.csv"
printf 'id,x,y,r,effective_strain\n0,0,0,0.005,0.01\n1,0.01,0,0.005,0.2\n2,0.02,0,0.005,0.03\n3,0.03,0,0.005,0.5\n' > "$out/snapshot-3.0mm.csv"
printf 'id,x,y,r,effective_strain\n0,0,0,0.005,0\n1,0.01,0,0.005,0\n2,0.02,0,0.005,0\n3,0.03,0,0.005,0\n' > "$out/snapshot-1.0mm.csv"
exit "$code"
