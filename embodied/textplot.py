"""A text picture of an episode: the arena with the path the robot took.

Pure (no matplotlib): ``#`` rock, ``o`` social, ``~`` ice, ``m`` mirage, ``r``
risky, ``S`` start, ``F`` goal, ``x`` poisonous food, and an arrow on every
cell the robot left, pointing the way it left. A cell left in more than one
direction (a back-and-forth) is drawn ``*``.
"""
from __future__ import annotations

from typing import Any

from .arena import KINDS, ArenaSpec

ARROWS = {"N": "^", "E": ">", "S": "v", "W": "<", "NE": "/", "SW": "/", "NW": "\\", "SE": "\\"}
KIND_CHAR = {KINDS["rock"]: "#", KINDS["social"]: "o", KINDS["ice"]: "~", KINDS["mirage"]: "m",
             KINDS["risky"]: "r", KINDS["food"]: "F", KINDS["poison"]: "x"}


def render(spec: ArenaSpec, records: list[dict[str, Any]]) -> str:
    """The arena as text with the realized path drawn over it."""
    h, w = spec.shape
    grid = [[KIND_CHAR.get(int(spec.kinds[r, c]), ".") for c in range(w)] for r in range(h)]
    left: dict[tuple[int, int], set[str]] = {}
    for rec in records:
        if rec["moved"]:
            left.setdefault(tuple(rec["pos"]), set()).add(rec["dir"])
    for (r, c), dirs in left.items():
        grid[r][c] = ARROWS[next(iter(dirs))] if len(dirs) == 1 else "*"
    for g in spec.goals:
        grid[g[0]][g[1]] = "x" if spec.kinds[g] == KINDS["poison"] else "F"
    grid[spec.start[0]][spec.start[1]] = "S"
    return "\n".join("".join(row) for row in grid)
