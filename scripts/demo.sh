#!/usr/bin/env bash
# Set up a fresh machine (venv, pip install, libosmesa6) and run the main job:
# the taxonomy table on the grid executor over a few seeds, with its traces, then
# the metric-mismatch scenario on the MuJoCo robot and a picture of its path.
source "$(dirname "$0")/_setup.sh"
out=${DEMO_OUT:-out/demo}
embodied taxonomy --seeds "${DEMO_SEEDS:-3}" --physics grid --out "$out/taxonomy.json" --traces "$out/traces" --force
echo "traces written under $out/traces"
embodied run --scenario metric_mismatch --physics mujoco --out "$out/ice" --force
PYTHONPATH=. python scripts/path_svg.py "$out/ice" "$out/ice/path.svg"
PYTHONPATH=. python scripts/task_demo.py --task reach_goal
