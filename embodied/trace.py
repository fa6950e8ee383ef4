"""Trace records: one JSON-serialisable dict per tick, and JSONL reading/writing.

Fields (directions are names such as "N", "SE"; costs are in cost units):

    t, pos, heading, action (move | turn | idle | bump), dir (direction moved),
    moved, turned (quarter turns), first (the chosen plan's first step, also
    while turning or idling), plans (top three: first, cost, score, prefix),
    prefix_dirs, replanned, switched, gain (incumbent cost minus chosen cost),
    chosen_cost, near_tie, route_class (+1 / -1: side of the straight line to
    the goal the plan passes), global_first, local_first, rationale_gap,
    idle_reason, idle_score, act_score, reasons (governor log), new_obs
    (cells that entered the sensing window after this tick's action),
    revealed (fogged cells among them seen for the first time), unknown,
    frontier_visit (revealed > 0),
    hunger, risk_weight, energy, pred_energy, ice, risk (true risk of the cell
    entered), dist (true distance to
    the goal after the tick [cells]), memfree_first, memfree_len, plan_len,
    target (a lure the agent heads for, if any).

Derived from the record before (``add_derived``): flip (the first step changed
other than by following the plan), prefix_edit (normalised Levenshtein
distance between consecutive plan prefixes, or null), route_ref (the last
non-zero route class), route_flip (the route class changed against it) and
last_dir (the direction of the most recent move so far).
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any, Iterable

from .geometry import NAMES


def _name(d: int | None) -> str | None:
    """The compass name of a direction index (None stays None)."""
    return None if d is None else NAMES[d]


_INF = math.inf


def _num(x: float | None, nd: int = 4) -> float | None:
    """``x`` rounded, or None when it is missing or not finite (x - x is 0 only for finite x)."""
    if x is None:
        return None
    x = float(x)
    return round(x, nd) if x - x == 0 else None


def route_class(cells: tuple, goal: tuple[int, int]) -> int:
    """+1 or -1: which side of the straight line from the start of ``cells`` to ``goal`` the plan passes (0: on it)."""
    p0, p1 = cells[0]
    gx, gy = goal[0] - p0, goal[1] - p1
    area = 0
    for c0, c1 in cells:
        area += gx * (c1 - p1) - gy * (c0 - p0)
    return (area > 0) - (area < 0)


def make_record(t: int, decision, result, agent, dist: float, new_obs: int, revealed: int) -> dict[str, Any]:
    """Build the trace record of one tick from the agent's decision and the executor's result."""
    ctx = decision.ctx
    chosen = ctx.proposal
    plans = [{"first": None if c.direction is None else NAMES[c.direction], "cost": _num(c.plan.cost),
              "score": _num(c.score), "prefix": [[a, b] for a, b in c.plan.cells[1:5]]}
             for c in ctx.candidates[:3]]
    best = ctx.best()
    gap = None
    if ctx.local_first is not None and best is not None:
        local = next((c for c in ctx.candidates if c.direction == ctx.local_first), None)
        if local is not None:
            gap = _num(local.score - best.score)
    inc = ctx.incumbent
    if ctx.idle:
        action = "idle"
    elif result.moved:
        action = "move"
    elif result.bumped:
        action = "bump"
    else:
        action = "turn"
    goals = agent.spec.goals          # a list: its order survives every variant
    goal = goals[0] if len(goals) == 1 else min(
        goals, key=lambda g: abs(g[0] - ctx.pos[0]) + abs(g[1] - ctx.pos[1]))
    return {
        "t": t, "pos": list(ctx.pos), "heading": None if ctx.heading is None else NAMES[ctx.heading],
        "action": action, "dir": NAMES[decision.direction] if result.moved else None, "moved": result.moved,
        "turned": result.turned,
        "first": NAMES[chosen.direction] if chosen is not None and chosen.direction is not None else None,
        "plans": plans, "prefix_dirs": [NAMES[d] for d in chosen.plan.directions(6)] if chosen is not None else [],
        "replanned": decision.replanned, "switched": ctx.switched,
        "gain": _num(inc.score - chosen.score) if inc is not None and chosen is not None else None,
        "chosen_cost": _num(chosen.score) if chosen is not None else None,
        "near_tie": ctx.near_tie,
        "route_class": route_class(chosen.plan.cells, goal) if chosen is not None and len(chosen.plan.cells) > 2 else 0,
        "global_first": _name(best.direction) if best is not None and ctx.local_candidates else None,
        "local_first": _name(ctx.local_first) if ctx.local_candidates else None,
        "rationale_gap": gap, "idle_reason": ctx.idle_reason if ctx.idle else None,
        "idle_score": _num(ctx.idle_score), "act_score": _num(ctx.act_score), "reasons": ctx.reasons,
        "new_obs": new_obs, "revealed": revealed,
        "unknown": agent.beliefs.unknown_count(), "frontier_visit": revealed > 0,
        "hunger": round(agent.beliefs.hunger, 4), "risk_weight": round(agent.beliefs.risk_weight(), 4),
        "energy": round(result.energy, 6), "pred_energy": round(decision.predicted_energy, 6),
        "ice": result.pos in agent.beliefs.ice_cells, "risk": round(result.risk, 4), "dist": dist,
        "memfree_first": _name(decision.memory_free_first), "memfree_len": decision.memory_free_len,
        "plan_len": decision.plan_len, "target": list(decision.target) if decision.target else None,
    }


def _levenshtein(a: list, b: list) -> int:
    """Edit distance (insert, delete, substitute) between two short sequences."""
    prev = list(range(len(b) + 1))
    for i, x in enumerate(a, 1):
        cur = [i]
        left = i
        for j, y in enumerate(b, 1):
            sub = prev[j - 1] + (x != y)
            up = prev[j] + 1
            best = left + 1
            if up < best:
                best = up
            if sub < best:
                best = sub
            cur.append(best)
            left = best
        prev = cur
    return prev[-1]


PREFIX_STEPS = 4


def prefix_edit(prev: dict[str, Any], rec: dict[str, Any], k: int = PREFIX_STEPS) -> float | None:
    """Normalised Levenshtein distance between consecutive plan prefixes of ``k`` steps.

    The previous prefix is advanced by the move just made, so following a plan
    is not an edit. Steps are directions, so nothing depends on coordinates.
    """
    a, b = prev["prefix_dirs"], rec["prefix_dirs"]
    if a and prev["moved"] and a[0] == prev["dir"]:
        a = a[1:]
    if not a or not b:
        return None
    a, b = a[:k], b[:k]
    if a == b:
        return 0.0
    return _levenshtein(a, b) / max(len(a), len(b))


def first_step_flip(prev: dict[str, Any] | None, rec: dict[str, Any]) -> bool:
    """Did the chosen first step change other than by following the plan?

    After a move the expected first step is the previous plan's second step;
    after a turn or an idle tick it is the previous first step.
    """
    if prev is None or rec["first"] is None:
        return False
    dirs = prev["prefix_dirs"]
    expected = (dirs[1] if len(dirs) > 1 else None) if prev["moved"] else (dirs[0] if dirs else None)
    return expected is not None and rec["first"] != expected


def add_derived(prev: dict[str, Any] | None, rec: dict[str, Any]) -> None:
    """Add the fields computed from the record before: ``flip``, ``prefix_edit``,
    ``route_ref`` (the last non-zero route class so far), ``route_flip`` (the
    route class changed against it) and ``last_dir`` (the direction of the most
    recent move so far)."""
    rec["flip"] = first_step_flip(prev, rec)
    rec["prefix_edit"] = None if prev is None else prefix_edit(prev, rec)
    ref = prev["route_ref"] if prev is not None else 0
    cls = rec["route_class"]
    rec["route_flip"] = bool(cls and ref and cls != ref)
    rec["route_ref"] = cls or ref
    rec["last_dir"] = rec["dir"] if rec["moved"] else (prev["last_dir"] if prev is not None else None)


def write_jsonl(path: str | os.PathLike, records: Iterable[dict[str, Any]]) -> None:
    """Write records atomically (temporary name, then rename)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w") as fh:
        for r in records:
            fh.write(json.dumps(r, separators=(",", ":")) + "\n")
    os.replace(tmp, path)


def read_jsonl(path: str | os.PathLike) -> list[dict[str, Any]]:
    out = []
    with open(path) as fh:
        for i, line in enumerate(fh, 1):
            line = line.strip()
            if not line:
                continue
            try:
                out.append(json.loads(line))
            except json.JSONDecodeError:
                raise ValueError(f"trace {str(path)!r}: line {i} is not valid JSON (truncated file?)") from None
    return out
