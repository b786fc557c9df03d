#!/usr/bin/env bash
# Installs greenwater and runs the main job: the 2D dam break (Koshizuka & Oka / Martin & Moyce
# geometry, cases/dam_break_2d), writing VTU/PVD, probes.csv, log.csv and summary.json to
# results/dam_break_2d and the surge-front chart against the experiments to results/validation/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_system.sh
python3 -m pip install --quiet .
greenwater run cases/dam_break_2d/case.json --output results/dam_break_2d "$@"
greenwater validate dam_break --output results/validation
