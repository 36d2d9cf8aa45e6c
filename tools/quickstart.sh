#!/usr/bin/env bash
# The main job: install what is missing, build, and run the default scene, the paper's S.G.
# panel (4950 grains, rolling case C, Table I) compressed to 3.6 cm, leaving its load.csv,
# snapshots (CSV and VTK), run.json and pictures in out/panel-small-C/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install-deps.sh
tools/build.sh
build/bin/rolldem-panel --out out/panel-small-C
echo "wrote out/panel-small-C (load.png, effective-strain-*.png, volumetric-strain-*.png, rotation-*.png, load.csv, snapshot-*.csv/.vtk, run.json)"
