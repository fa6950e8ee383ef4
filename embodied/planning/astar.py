"""A* over a grid cost map with explicit tie-break policies.

Costs are per cell entered (``np.inf`` = impassable); a move costs the entered
cell's cost times its length (1 or sqrt 2). The heuristic is the octile (8-conn)
or Manhattan (4-conn) distance to the nearest goal times the cheapest cell cost,
so it is admissible.

Tie-break policies decide between open nodes of equal ``f`` and between equal-
cost ways of reaching a node:

* ``insertion``: first in, first out; the result depends on neighbour order and
  on float round-off, the sensitive policy of the taxonomy.
* ``canonical``: lexicographic on the cell, independent of insertion order.
* ``heading``: fewest heading changes from the start heading (straight paths).
"""
from __future__ import annotations

import functools
import heapq
import math

import numpy as np

from ..geometry import DELTAS, directions, step_length, turn_amount

Cell = tuple[int, int]
TIE_BREAKS = ("insertion", "canonical", "heading")
_DELTA_INDEX = {dv: i for i, dv in enumerate(DELTAS)}


class Plan:
    """A path and its predicted cost under the cost map it was planned on (immutable)."""

    __slots__ = ("cells", "cost", "first", "_first_dir")

    def __init__(self, cells: tuple[Cell, ...], cost: float) -> None:
        self.cells = cells
        self.cost = cost
        #: The first cell to enter, or None if the plan is already at the goal.
        self.first = cells[1] if len(cells) > 1 else None
        if self.first is None:
            self._first_dir = None
        else:
            a, b = cells[0], self.first
            self._first_dir = _DELTA_INDEX[(b[0] - a[0], b[1] - a[1])]

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Plan) and self.cells == other.cells and self.cost == other.cost

    def __hash__(self) -> int:
        return hash((self.cells, self.cost))

    def __repr__(self) -> str:
        return f"Plan(cells={self.cells!r}, cost={self.cost!r})"

    def first_direction(self) -> int | None:
        return self._first_dir

    def directions(self, limit: int | None = None) -> list[int]:
        """Directions of the moves, optionally only the first ``limit``."""
        cells = self.cells if limit is None else self.cells[:limit + 1]
        index = _DELTA_INDEX
        return [index[(b[0] - a[0], b[1] - a[1])] for a, b in zip(cells, cells[1:])]


@functools.lru_cache(maxsize=64)
def _neighbour_table(shape: tuple[int, int], dirs: tuple[int, ...]) -> tuple[tuple[tuple, ...], ...]:
    """Per flat cell index: (neighbour index, direction, move length, corner a, corner b)
    inside the grid; the corners are the orthogonal cells a diagonal move passes
    (-1 for a straight move)."""
    h, w = shape
    table = []
    for r in range(h):
        for c in range(w):
            nb = []
            for d in dirs:
                dr, dc = DELTAS[d]
                rr, cc = r + dr, c + dc
                if 0 <= rr < h and 0 <= cc < w:
                    ca, cb = ((r + dr) * w + c, r * w + c + dc) if d % 2 else (-1, -1)
                    nb.append((rr * w + cc, d, step_length(d), ca, cb))
            table.append(tuple(nb))
    return tuple(table)


@functools.lru_cache(maxsize=256)
def _goal_distance(shape: tuple[int, int], goals: tuple[Cell, ...], connectivity: int) -> list[float]:
    """Per flat cell: octile (8-conn) or Manhattan (4-conn) distance to the nearest goal."""
    rows, cols = np.indices(shape)
    dist = np.full(shape, np.inf)
    for gr, gc in goals:
        dr, dc = np.abs(rows - gr), np.abs(cols - gc)
        if connectivity == 8:
            d = np.maximum(dr, dc) + (math.sqrt(2) - 1) * np.minimum(dr, dc)
        else:
            d = dr + dc
        dist = np.minimum(dist, d)
    return dist.ravel().tolist()


class GridPlanner:
    """A* on one grid shape and goal set; reuse it across ticks of an episode.

    Args:
        shape: (rows, cols) of the grid.
        goals: goal cells; reaching any ends the search.
        connectivity: 4 or 8.
        tie_break: one of ``TIE_BREAKS``.
    """

    def __init__(self, shape: tuple[int, int], goals: list[Cell], connectivity: int = 4,
                 tie_break: str = "heading") -> None:
        if tie_break not in TIE_BREAKS:
            raise ValueError(f"tie_break: expected one of {', '.join(TIE_BREAKS)}, got {tie_break!r}")
        self.shape = shape
        self.width = shape[1]
        self.goals = list(goals)
        self.connectivity = connectivity
        self.tie_break = tie_break
        #: cost per 45 degrees of heading change along a plan [cost units]
        self.turn_cost = 0.0
        self.dirs = directions(connectivity)
        h, w = shape
        self._neighbours = _neighbour_table(tuple(shape), self.dirs)
        self._step_order: dict[tuple, tuple] = {}
        self._goal_dist = _goal_distance(tuple(shape), tuple(self.goals), connectivity)
        self._goal_idx = {gr * w + gc for gr, gc in self.goals}
        self.calls = 0

    def plan(self, cost: np.ndarray, start: Cell, heading: int | None = None,
             costs_flat: list[float] | None = None, cmin: float | None = None) -> Plan | None:
        """Cheapest path from ``start`` to the nearest goal, or None if unreachable.

        Exact for cell costs; with ``turn_cost`` > 0 the search state is still the
        cell alone, so the turn-penalised result is a close approximation, not a
        guaranteed optimum.
        """
        self.calls += 1
        w = self.width
        flat = costs_flat if costs_flat is not None else cost.ravel().tolist()
        if cmin is None:
            cmin = min(flat)
            cmin = cmin if cmin != math.inf else 1.0
        hd = self._goal_dist
        s = start[0] * w + start[1]
        goal_idx = self._goal_idx
        nbrs = self._neighbours
        policy = self.tie_break
        turn_cost = self.turn_cost
        g = {s: 0.0}
        turns = {s: 0}
        head = {s: heading}
        parent: dict[int, int] = {}
        counter = 0
        if policy == "canonical":
            open_ = [(hd[s] * cmin, s, s)]
        elif policy == "heading":
            open_ = [(hd[s] * cmin, 0, 0, s)]
        else:
            open_ = [(hd[s] * cmin, 0, s)]
        closed = set()
        push, pop = heapq.heappush, heapq.heappop
        while open_:
            node = pop(open_)[-1]
            if node in closed:
                continue
            if node in goal_idx:
                cells = [node]
                while node in parent:
                    node = parent[node]
                    cells.append(node)
                cells.reverse()
                return Plan(tuple((i // w, i % w) for i in cells), g[cells[-1]])
            closed.add(node)
            gn = g[node]
            hn = head[node]
            tn = turns[node]
            for j, d, length, ca, cb in nbrs[node]:
                cj = flat[j]
                if cj == math.inf or j in closed:
                    continue
                if ca >= 0 and (flat[ca] == math.inf or flat[cb] == math.inf):
                    continue
                turn = 0 if hn is None or hn == d else turn_amount(hn, d)
                gj = gn + cj * length + turn_cost * turn
                tj = tn + turn
                old = g.get(j)
                if old is not None:
                    if gj > old + 1e-12:
                        continue
                    if gj >= old - 1e-12 and (policy != "heading" or tj >= turns[j]):
                        continue
                g[j] = gj
                turns[j] = tj
                head[j] = d
                parent[j] = node
                f = gj + hd[j] * cmin
                counter += 1
                if policy == "canonical":
                    push(open_, (f, j, j))
                elif policy == "heading":
                    push(open_, (f, tj, counter, j))
                else:
                    push(open_, (f, counter, j))
        return None

    def alternatives(self, cost: np.ndarray, start: Cell, heading: int | None = None,
                     costs_flat: list[float] | None = None) -> list[Plan]:
        """The best plan through each passable first step, cheapest first.

        Near-ties between first steps are visible here: ``plans[1].cost`` against
        ``plans[0].cost``. Equal costs are ordered by the tie-break policy.
        ``costs_flat`` may pass ``cost.ravel().tolist()`` when the caller has it.
        """
        w = self.width
        flat = costs_flat if costs_flat is not None else cost.ravel().tolist()
        cmin = min(flat)
        cmin = cmin if cmin != math.inf else 1.0
        if start in self.goals:
            return [Plan((start,), 0.0)]
        s = start[0] * w + start[1]
        inf = math.inf
        canonical = self.tie_break == "canonical"
        turn_cost = self.turn_cost
        out: list[tuple[tuple, Plan]] = []
        for rank, (j, d, length, ca, cb) in enumerate(self._first_steps(s, heading)):
            cn = flat[j]
            if cn == inf or (ca >= 0 and (flat[ca] == inf or flat[cb] == inf)):
                continue
            n = (j // w, j % w)
            sub = self.plan(cost, n, d, flat, cmin)
            if sub is None:
                continue
            first_turn = 0 if heading is None or heading == d else turn_amount(heading, d)
            plan = Plan((start,) + sub.cells, cn * length + sub.cost + turn_cost * first_turn)
            out.append(((round(plan.cost, 9), n if canonical else rank), plan))
        out.sort(key=lambda kp: kp[0])
        return [p for _, p in out]

    def _first_steps(self, s: int, heading: int | None) -> tuple[tuple, ...]:
        """The neighbour entries of flat cell ``s`` in the tie-break order of first steps."""
        key = (s, heading if self.tie_break == "heading" else None)
        steps = self._step_order.get(key)
        if steps is None:
            steps = self._neighbours[s]
            if key[1] is not None:
                steps = tuple(sorted(steps, key=lambda e: (turn_amount(heading, e[1]), e[1])))
            self._step_order[key] = steps
        return steps


def plan_cost(plan_cells: tuple[Cell, ...] | list[Cell], cost: np.ndarray,
              turn_cost: float = 0.0, heading: int | None = None,
              costs_flat: list[float] | None = None) -> float:
    """Cost of following ``plan_cells`` under ``cost`` (inf if it enters a blocked cell),
    with ``turn_cost`` per 45 degrees of heading change starting from ``heading``."""
    total = 0.0
    h = heading
    w = cost.shape[1]
    flat = costs_flat if costs_flat is not None else cost.ravel().tolist()
    if not turn_cost:
        for a, b in zip(plan_cells, plan_cells[1:]):
            c = flat[b[0] * w + b[1]]
            if c == math.inf:
                return math.inf
            total += c if a[0] == b[0] or a[1] == b[1] else c * 1.4142135623730951
        return total
    for a, b in zip(plan_cells, plan_cells[1:]):
        c = flat[b[0] * w + b[1]]
        if c == math.inf:
            return math.inf
        d = _DELTA_INDEX[(b[0] - a[0], b[1] - a[1])]
        total += c * (1.4142135623730951 if d % 2 else 1.0)
        if turn_cost and h is not None and h != d:
            total += turn_cost * turn_amount(h, d)
        h = d
    return total
