#!/usr/bin/env bash
# Installs greenwater and runs the main job. Until the flow solver lands this is the
# Laplacian convergence study of thesis §5.1.1 (charts in results/laplacians/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup_system.sh
python3 -m pip install --quiet .
greenwater study laplacians --output results/laplacians "$@"
