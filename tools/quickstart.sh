#!/usr/bin/env bash
# The main job: install what is missing, build, and run the default scene, leaving its data
# and pictures in out/. Until the panel scene exists, the default scene is the two-body
# laboratory's rolling disk: a grain rolling on the floor, stopped by the rolling moment cap.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
mkdir -p out/pair-rolling
# r = 5 mm, Table I; resting on the floor at its equilibrium overlap m g / k_n, rolling at
# 5 cm/s without slip (omega = -v / r).
build/bin/rolldem-pair --body-b wall --y-a 0.004999999999959 --vx-a 0.05 --omega-a -10 \
  --gravity-y -9.81 --t-end 0.45 --every 20000 --out out/pair-rolling/pair.csv
python=/usr/bin/python3; [ -x "$python" ] || python=python3
"$python" tools/plot_pair.py out/pair-rolling/pair.csv --out out/pair-rolling/pair.png
echo "wrote out/pair-rolling/pair.csv and out/pair-rolling/pair.png"
