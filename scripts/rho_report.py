"""Metric mismatch on the physical robot: realized against predicted time and energy.

For each seed (variant ``variant_for_seed(seed)``) it runs, on MuJoCo:

* ``metric_mismatch`` naive: the planner does not know the ice band;
* ``metric_mismatch_control``: the same arena and agent with the ice made normal;
* ``metric_mismatch`` governed: online identification while it crosses the band
  (``rho ice later``: the ice actions after a move and a turn on ice were measured);
* ``metric_mismatch`` governed, next episode: the next seed in the same arena,
  starting with the scales the governed episode identified.

It prints one line per seed and the mean of each column, and the issue's
criteria: naive time >= 1.05 and energy >= 1.15; control within 0.95 to 1.05;
next-episode energy within 5% of 1 (on the mean, and on every seed). The exit
status is 0 only when every check holds.

Usage: ``PYTHONPATH=. python3 scripts/rho_report.py [--seeds N] [--json FILE]``
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from statistics import mean

os.environ.setdefault("MUJOCO_GL", "osmesa")

from embodied.episode import run_episode  # noqa: E402
from embodied.governor import Governor  # noqa: E402
from embodied.scenarios import build, variant_for_seed  # noqa: E402


def one_seed(seed: int) -> dict[str, float]:
    variant = variant_for_seed(seed)
    spec, cfg = build("metric_mismatch", variant)
    control_spec, control_cfg = build("metric_mismatch_control", variant)
    naive = run_episode(spec, cfg, None, seed, physics="mujoco", oracle=False).summary
    control = run_episode(control_spec, control_cfg, None, seed, physics="mujoco", oracle=False).summary
    governed = run_episode(spec, cfg, Governor.default(), seed, physics="mujoco", oracle=False).summary
    nxt = run_episode(spec, cfg, Governor.default(), seed + 1, physics="mujoco", oracle=False,
                      scales=governed["identified_scales"]).summary
    return {
        "naive_time": naive["mujoco"]["rho_time"], "naive_energy": naive["mujoco"]["rho_energy"],
        "control_time": control["mujoco"]["rho_time"], "control_energy": control["mujoco"]["rho_energy"],
        "governed_energy": governed["mujoco"]["rho_energy"],
        "governed_ice_later": governed["mujoco"]["rho_energy_ice_later"],
        "next_energy": nxt["mujoco"]["rho_energy"], "next_time": nxt["mujoco"]["rho_time"],
        "naive_fired": naive["detectors"]["metric_mismatch"]["fired"],
        "governed_fired": governed["detectors"]["metric_mismatch"]["fired"],
        "next_fired": nxt["detectors"]["metric_mismatch"]["fired"],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args(argv)
    if args.seeds < 1:
        ap.error(f"--seeds: expected a positive integer, got {args.seeds}")
    rows = [one_seed(s) for s in range(args.seeds)]
    cols = [k for k in rows[0] if not k.endswith("fired")]
    print("seed " + " ".join(f"{c:>18s}" for c in cols) + "  fired (naive/gov/next)")
    for s, r in enumerate(rows):
        fired = "/".join("y" if r[k] else "n" for k in ("naive_fired", "governed_fired", "next_fired"))
        print(f"{s:4d} " + " ".join(f"{r[c]:18.4f}" for c in cols) + f"  {fired}")
    means = {c: mean(r[c] for r in rows) for c in cols}
    print("mean " + " ".join(f"{means[c]:18.4f}" for c in cols))
    checks = {
        "naive time >= 1.05 (every seed)": all(r["naive_time"] >= 1.05 for r in rows),
        "naive energy >= 1.15 (every seed)": all(r["naive_energy"] >= 1.15 for r in rows),
        "control time and energy in [0.95, 1.05] (every seed)":
            all(0.95 <= r[k] <= 1.05 for r in rows for k in ("control_time", "control_energy")),
        "next-episode energy within 5% of 1 (mean over seeds)": abs(means["next_energy"] - 1) <= 0.05,
        "next-episode energy within 5% of 1 (every seed)": all(abs(r["next_energy"] - 1) <= 0.05 for r in rows),
    }
    for name, ok in checks.items():
        print(f"{'ok ' if ok else 'NO '} {name}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "means": means, "checks": checks}, f, indent=1)
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
