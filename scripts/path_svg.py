"""Draw a MuJoCo run's realized path against its planned one, as an SVG (no dependencies).

Reads RUN_DIR/arena.json, trace.jsonl and summary.json as ``embodied run ...
--physics mujoco --out RUN_DIR`` writes them, and draws the tiles (ice blue,
rocks dark), the first plan through cell centres (dashed), and the robot's true
path (solid, sampled at 10 Hz), darker where the wheels slipped more.

Usage: ``PYTHONPATH=. python3 scripts/path_svg.py RUN_DIR OUT.svg``
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

from embodied.arena import KINDS, load
from embodied.trace import read_jsonl

PX = 48  # pixels per cell
FILL = {KINDS["free"]: "#e8e6df", KINDS["ice"]: "#a6d8ff", KINDS["rock"]: "#55504b", KINDS["food"]: "#7fc97f",
        KINDS["social"]: "#b48ab4", KINDS["risky"]: "#f4a261", KINDS["mirage"]: "#f1d58a", KINDS["poison"]: "#9aa845"}


def svg(run: Path) -> str:
    spec = load(run / "arena.json")
    records = read_jsonl(run / "trace.jsonl")
    summary = json.loads((run / "summary.json").read_text())
    if "mujoco" not in summary:
        raise SystemExit(f"{run}: not a MuJoCo run (run it with --physics mujoco)")
    h, w = spec.shape
    s = spec.cell_size
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w * PX}" height="{h * PX + 40}" '
           f'font-family="sans-serif" font-size="12">']
    for r in range(h):
        for c in range(w):
            out.append(f'<rect x="{c * PX}" y="{r * PX}" width="{PX}" height="{PX}" '
                       f'fill="{FILL.get(int(spec.kinds[r, c]), "#e8e6df")}" stroke="#ffffff" stroke-width="1"/>')
    for label, cell in [("S", spec.start)] + [("F", g) for g in spec.goals]:
        out.append(f'<text x="{cell[1] * PX + PX / 2}" y="{cell[0] * PX + PX / 2 + 5}" text-anchor="middle" '
                   f'font-weight="bold">{label}</text>')
    planned = summary["mujoco"].get("planned_cells") or []
    pts = " ".join(f"{(c + 0.5) * PX:.1f},{(r + 0.5) * PX:.1f}" for r, c in planned)
    out.append(f'<polyline points="{pts}" fill="none" stroke="#1f4e79" stroke-width="3" stroke-dasharray="8 6"/>')

    def px(x: float, y: float) -> str:
        return f"{x / s * PX:.1f},{(h - y / s) * PX:.1f}"

    for rec in records:
        path = rec.get("path") or []
        if len(path) < 2:
            continue
        slip = min(1.0, rec.get("slip", 0.0) * 2)
        red = int(200 + 55 * slip)
        green = int(80 * (1 - slip))
        out.append(f'<polyline points="{" ".join(px(x, y) for x, y in path)}" fill="none" '
                   f'stroke="rgb({red},{green},40)" stroke-width="3"/>')
    mj = summary["mujoco"]
    out.append(f'<text x="6" y="{h * PX + 16}">dashed: planned path; solid: realized (redder = more slip). '
               f'rho time {mj["rho_time"]}, energy {mj["rho_energy"]}</text>')
    out.append(f'<text x="6" y="{h * PX + 32}">{mj["time_s"]} s (predicted {mj["predicted_time_s"]}), '
               f'{mj["joules"]} J (predicted {mj["predicted_joules"]})</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main(argv: list[str]) -> int:
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    Path(argv[1]).write_text(svg(Path(argv[0])))
    print(f"wrote {argv[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
