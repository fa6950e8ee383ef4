"""Episode summary: laws, the paper's metrics table, rho, regret, detector reports."""
from __future__ import annotations

import math
from typing import Any

from .detectors.base import OPPOSITE, changes
from .energy import true_cost

DIAGONAL = {"NE", "SE", "SW", "NW"}


def _window_max(flags: list[bool], window: int) -> int:
    best = cur = 0
    for i, f in enumerate(flags):
        cur += f
        if i >= window:
            cur -= flags[i - window]
        best = max(best, cur)
    return best


def path_length(records: list[dict[str, Any]]) -> float:
    """Cells travelled (diagonal moves count sqrt 2)."""
    return sum((math.sqrt(2) if r["dir"] in DIAGONAL else 1.0) for r in records if r["moved"])


def true_cost_of(records: list[dict[str, Any]], reached: bool) -> float:
    """J of an episode; an episode that ends short of the goal is charged its remaining
    distance at the nominal cost of a cell (one tick and one move of energy)."""
    ticks = len(records)
    energy = sum(r["energy"] for r in records)
    risk = sum(r["risk"] or 0.0 for r in records)
    j = true_cost(ticks, energy, risk)
    if not reached and records:
        j += 2.0 * records[-1]["dist"]
    return j


def summarize(records: list[dict[str, Any]], reached: bool, detectors: dict[str, Any],
              oracle: dict[str, Any] | None, predicted_ticks: float | None, astar_calls: int,
              cell_size: float = 0.5) -> dict[str, Any]:
    """The ``summary.json`` of an episode (see README, "Summary")."""
    ticks = len(records)
    moves = sum(r["moved"] for r in records)
    length = path_length(records)
    metres = length * cell_size
    energy = sum(r["energy"] for r in records)
    pred_energy = sum(r["pred_energy"] for r in records)
    turns = sum(r["turned"] for r in records)
    j = true_cost_of(records, reached)
    regret = None
    if oracle is not None and oracle.get("true_cost"):
        regret = (j - oracle["true_cost"]) / oracle["true_cost"]
    first_move = next((i for i, r in enumerate(records) if r["moved"]), ticks)
    mismatch = [(r["local_first"] is not None and r["global_first"] is not None and r["local_first"] != r["global_first"])
                or (r["memfree_first"] is not None and r["first"] is not None and r["memfree_first"] != r["first"])
                for r in records]
    moves_dirs = [r["dir"] for r in records if r["moved"]]
    reversals = sum(OPPOSITE.get(a) == b for a, b in zip(moves_dirs, moves_dirs[1:]))
    route = [r["route_class"] or None for r in records]
    oracle_len = oracle.get("path_length") if oracle else None
    per100 = 100.0 / max(ticks, 1)
    return {
        "reached_goal": bool(reached),
        "ticks": ticks,
        "true_cost": round(j, 4),
        "regret": None if regret is None else round(regret, 5),
        "oracle": oracle,
        "laws": {
            "time_to_aid": ticks if reached else None,
            "proceed_latency": first_move,
            "energy_per_m": round(energy / metres, 4) if metres else None,
            "compute_per_m": round(astar_calls / metres, 4) if metres else None,
        },
        "metrics": {
            "flip_rate": round(sum(r["flip"] for r in records) * 20.0 / max(ticks, 1), 4),
            "mismatch_persistence": _window_max(mismatch, 50),
            "prefix_edit_rate": sum(1 for r in records if r["prefix_edit"]),
            "meander_index": round(turns / metres, 4) if metres else None,
            "freeze_ticks": _window_max([not r["moved"] for r in records], 20),
            "detour_inflation": round(100.0 * (length - oracle_len) / oracle_len, 3) if oracle_len and reached else None,
            "energy": round(energy, 4),
        },
        "rho": {
            "energy": round(energy / pred_energy, 4) if pred_energy else None,
            "time": round(ticks / predicted_ticks, 4) if predicted_ticks else None,
        },
        "extra": {
            "moves": moves,
            "path_length": round(length, 4),
            "turns": turns,
            "reversals_per_100": round(reversals * per100, 3),
            "pauses_per_100": round(sum(r["idle_reason"] == "pause_near_tie" for r in records) * per100, 3),
            "idle_ticks": sum(r["action"] == "idle" for r in records),
            "route_alternations": changes(route),
            "sub_delta_swaps": sum(1 for r in records if r["switched"] and r["gain"] is not None and r["chosen_cost"]
                                   and r["gain"] < 0.01 * r["chosen_cost"]),
            "replans": sum(r["replanned"] for r in records),
            "planning_per_move": round(sum(r["replanned"] for r in records) / max(moves, 1), 3),
            "time_to_first_step": first_move,
            "mismatch_ticks": sum(mismatch),
            "frontier_visits": sum(r["frontier_visit"] for r in records),
            "rho_energy_gap": round(abs(energy / pred_energy - 1.0), 5) if pred_energy else None,
            "energy_excess": (round(max(energy - oracle["energy"], 0.0) / oracle["energy"], 5)
                              if oracle and oracle.get("energy") else None),
            "astar_calls": astar_calls,
        },
        "detectors": detectors,
    }
