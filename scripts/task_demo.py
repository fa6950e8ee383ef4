"""A dm_control task run by a random policy and by the robot's own decision stack.

Usage: ``PYTHONPATH=. python3 scripts/task_demo.py [--task reach_goal] [--seed 0]``
"""
from __future__ import annotations

import argparse
import os
import sys

os.environ.setdefault("MUJOCO_GL", "osmesa")

import numpy as np  # noqa: E402

import tasks  # noqa: E402
from embodied.governor import Governor  # noqa: E402
from embodied.scenarios import build  # noqa: E402
from tasks.policy import PlannerPolicy  # noqa: E402

SCENARIO = {"reach_goal": "clean_open", "ice_crossing": "metric_mismatch", "corridor": "corridor_thrashing",
            "fog": "clean_fog"}


def episode(task: str, policy, seed: int) -> tuple[int, float, bool, float]:
    env = tasks.load("grid_nav", task, task_kwargs={"random": seed})
    ts = env.reset()
    steps, ret = 0, 0.0
    while not ts.last():
        ts = env.step(policy(ts))
        steps += 1
        ret += ts.reward
    energy = env.physics.energy()
    env.close()
    return steps, ret, ts.discount == 0.0, energy


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--task", default="reach_goal", choices=sorted(SCENARIO))
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    spec, cfg = build(SCENARIO[args.task])
    policies = {"random": lambda ts: rng.uniform(-20.0, 20.0, 2),
                "planner (governed)": PlannerPolicy(spec, cfg, Governor.default(), seed=args.seed)}
    for name, policy in policies.items():
        steps, ret, reached, joules = episode(args.task, policy, args.seed)
        print(f"grid_nav.{args.task} {name:19s} steps {steps:5d} ({steps * 0.02:5.1f} s)  return {ret:7.1f}  "
              f"{'reached the goal' if reached else 'time limit'}  energy {joules:.1f} J")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
