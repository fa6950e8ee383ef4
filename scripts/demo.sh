#!/usr/bin/env bash
# Set up a fresh machine (venv, pip install, libosmesa6) and run the main job:
# the taxonomy table on the grid executor over a few seeds, with its traces.
source "$(dirname "$0")/_setup.sh"
out=${DEMO_OUT:-out/demo}
embodied taxonomy --seeds "${DEMO_SEEDS:-3}" --physics grid --out "$out/taxonomy.json" --traces "$out/traces" --force
echo "traces written under $out/traces"
