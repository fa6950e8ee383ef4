"""The tick loop of one episode, and its oracle.

observe -> decide (agent + governor) -> execute (grid or MuJoCo) -> record -> detectors.
With ``physics="mujoco"`` each tick's action is played by the robot in MuJoCo
(``executors/mujoco/executor.py``: one tick per completed action), energies are
the calibrated physical ones in nominal-move units, and the oracle runs on the
same physics.
The oracle is the default agent on the truth map (no belief priors, no scripts,
no knobs); for arenas with fog it keeps the fog and the agent's sensing radius
(the plain agent with the same sensing).
"""
from __future__ import annotations

import dataclasses
import functools
from collections import deque
from typing import Any

import numpy as np

from .agent import Agent, AgentConfig
from .arena import ArenaSpec
from .detectors import DetectorBank
from .energy import EnergyModel
from .executors import GridExecutor
from .geometry import DELTAS, corner_cells, directions, turn_ticks
from .governor import Governor
from .summary import path_length, summarize, true_cost_of
from .trace import add_derived, make_record

Cell = tuple[int, int]

#: The executors an episode can run on.
PHYSICS = ("grid", "mujoco")


def distance_map(spec: ArenaSpec, connectivity: int = 4) -> np.ndarray:
    """True shortest distance to the nearest goal in moves (inf where unreachable)."""
    passable = spec.passable()
    return _distance_map(passable.tobytes(), passable.shape, tuple(spec.goals), connectivity).copy()


@functools.lru_cache(maxsize=256)
def _distance_map(passable_bytes: bytes, shape: tuple[int, int], goals: tuple, connectivity: int) -> np.ndarray:
    h, w = shape
    passable = np.frombuffer(passable_bytes, dtype=bool).reshape(shape)
    dist = np.full((h, w), np.inf)
    queue = deque()
    for g in goals:
        dist[g] = 0
        queue.append(g)
    dirs = directions(connectivity)
    while queue:
        c = queue.popleft()
        for d in dirs:
            dr, dc = DELTAS[d]
            n = (c[0] + dr, c[1] + dc)
            if not (0 <= n[0] < h and 0 <= n[1] < w) or not passable[n] or dist[n] != np.inf:
                continue
            corners = corner_cells(c, d)
            if corners is None or (passable[corners[0]] and passable[corners[1]]):
                dist[n] = dist[c] + 1
                queue.append(n)
    return dist


@dataclasses.dataclass
class Episode:
    """A finished episode: its trace records and summary."""

    records: list[dict[str, Any]]
    summary: dict[str, Any]


def _predicted_ticks(plan, heading: int | None) -> float:
    """Ticks to follow ``plan`` from ``heading``: one per move plus the turns in place."""
    ticks, h = 0, heading
    for d in plan.directions():
        ticks += 1 + turn_ticks(h, d)
        h = d
    return float(ticks)


def oracle_spec(spec: ArenaSpec) -> ArenaSpec:
    """The truth map as the oracle plans on it: no belief priors, no perturbation scripts."""
    return spec.copy(belief={}, perturbations=[])


def oracle_config(cfg: AgentConfig) -> AgentConfig:
    """The default agent with the same connectivity, sensing and time limit."""
    return AgentConfig(connectivity=cfg.connectivity, sensing_radius=cfg.sensing_radius, max_ticks=cfg.max_ticks)


def run_episode(spec: ArenaSpec, cfg: AgentConfig | None = None, governor: Governor | None = None,
                seed: int = 0, oracle: dict[str, Any] | bool = True,
                energy: EnergyModel | None = None, physics: str = "grid", settings=None,
                scales: dict[str, float] | None = None) -> Episode:
    """Run one episode.

    Args:
        spec: the arena.
        cfg: agent settings and knobs (default agent if None).
        governor: escape levers, or None for the naive agent.
        seed: seed of the episode's generator (jitter).
        oracle: True to run the oracle for regret, False for none, or a
            precomputed oracle dict (``true_cost``, ``path_length``).
        energy: energy model (grid defaults, or the calibrated one under MuJoCo).
        physics: "grid" (kinematic) or "mujoco" (the physical robot).
        settings: ``PhysicsSettings`` for MuJoCo (defaults if None).
        scales: energy scales identified in an earlier episode in the same arena
            (``summary["identified_scales"]``); the agent starts with them.
    """
    if physics not in PHYSICS:
        raise ValueError(f"physics: expected one of {', '.join(PHYSICS)}, got {physics!r}")
    cfg = cfg or AgentConfig()
    # The generator only feeds jitter draws; arenas without jitter skip its cost.
    jitter = any(p["type"] == "jitter" for p in spec.perturbations)
    rng = np.random.default_rng(seed) if jitter else None
    calibration = None
    if physics == "mujoco":
        from .executors.mujoco import MujocoExecutor, PhysicsSettings, calibrate, physical_summary, plan_time
        settings = settings or PhysicsSettings()
        calibration = calibrate(settings)
        energy = energy or calibration.energy
        executor = MujocoExecutor(spec, energy, settings, seed, calibration.joules_per_unit)
    else:
        executor = GridExecutor(spec, energy)
    agent = Agent(spec, cfg, governor, rng, energy)
    agent.track_continuation = physics == "mujoco"
    if scales:
        agent.prior_scales = dict(scales)
        agent.beliefs.energy_scale.update(scales)
        agent.beliefs.touch()
    dist = distance_map(spec, cfg.connectivity)
    bank = DetectorBank()
    records: list[dict[str, Any]] = []
    if not np.isfinite(dist[spec.start]):
        summary = summarize([], False, bank.report(), None, None, 0, spec.cell_size)
        summary["infeasible"] = "no path from the start to any goal"
        summary["physics"] = physics
        summary["identified_scales"] = {}
        return Episode(records, summary)
    if oracle is True:
        ora = run_episode(oracle_spec(spec), oracle_config(cfg), None, seed, oracle=False, energy=energy,
                          physics=physics, settings=settings)
        oracle = {"true_cost": true_cost_of(ora.records, ora.summary["reached_goal"]),
                  "path_length": path_length(ora.records),
                  "energy": sum(r["energy"] for r in ora.records), "reached_goal": ora.summary["reached_goal"]}
    elif oracle is False:
        oracle = None
    new_cells, _ = agent.beliefs.observe(agent.pos, 0)
    reached = agent.pos in agent.goals
    predicted_ticks = predicted_time = planned = None
    dist_rows = dist.tolist()
    for t in range(cfg.max_ticks):
        if reached:
            break
        decision = agent.decide(t, new_cells, dist_rows[agent.pos[0]][agent.pos[1]])
        if predicted_ticks is None and decision.ctx.proposal is not None and cfg.policy == "plan":
            predicted_ticks = _predicted_ticks(decision.ctx.proposal.plan, agent.heading)
            if calibration is not None:
                predicted_time = plan_time(decision.ctx.proposal.plan.directions(), agent.heading, settings.limits,
                                           spec.cell_size)
                planned = [list(c) for c in decision.ctx.proposal.plan.cells]
        result = executor.apply(decision.direction, decision.continues)
        agent.after_step(decision, result.pos, result.heading, result.moved, result.energy)
        new_cells, entered = agent.beliefs.observe(agent.pos, t + 1)
        rec = make_record(t, decision, result, agent, dist_rows[result.pos[0]][result.pos[1]], entered, len(new_cells))
        add_derived(records[-1] if records else None, rec)
        records.append(rec)
        reached = result.pos in agent.goals
        if result.physics is not None:
            rec.update(result.physics)
            if result.physics["diverged"]:
                break
    # The detectors are online: they read the records in order, one at a time.
    # Nothing inside the tick loop reads their state, so they take the stream
    # after the loop, which gives the same reports and is faster.
    for rec in records:
        bank.update(rec)
    calls = agent.planner.calls + sum(p.calls for p in agent._lure_planners.values())
    summary = summarize(records, reached, bank.report(), oracle, predicted_ticks, calls, spec.cell_size)
    summary["physics"] = physics
    summary["identified_scales"] = {k: round(v, 5) for k, v in sorted(agent.identified_scales().items())}
    if calibration is not None:
        summary.update(physical_summary(records, executor, predicted_time, calibration))
        summary["mujoco"]["planned_cells"] = planned
        # On the robot, time is seconds against the Ruckig prediction, not ticks.
        summary["rho"]["time"] = summary["mujoco"]["rho_time"]
    return Episode(records, summary)


__all__ = ["run_episode", "Episode", "distance_map", "oracle_spec", "oracle_config", "path_length", "true_cost_of"]
