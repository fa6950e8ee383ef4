"""The local planner: a short-horizon view inside a Chebyshev window of radius r.

It sees only the (2r+1) x (2r+1) block around the robot (radius 1 is the Moore
neighbourhood). Leaving the window through a boundary cell ``e`` is valued at
``goal_distance(e) * nominal_cost``, so the local view is greedy beyond r.
"""
from __future__ import annotations

import heapq
import math

import numpy as np

from ..geometry import DELTAS, corner_cells, directions, step_length
from .astar import Cell, Plan


class LocalPlanner:
    """Short-horizon planner of Chebyshev radius ``radius`` (cells).

    Args:
        shape: grid shape.
        goals: goal cells.
        radius: window radius r >= 1.
        connectivity: 4 or 8.
        nominal_cost: value of one cell of travel beyond the window.
    """

    def __init__(self, shape: tuple[int, int], goals: list[Cell], radius: int,
                 connectivity: int = 4, nominal_cost: float = 2.0) -> None:
        if not isinstance(radius, int) or radius < 1:
            raise ValueError(f"local radius: expected an integer >= 1, got {radius!r}")
        self.shape, self.goals, self.radius = shape, list(goals), radius
        self.dirs = directions(connectivity)
        self.connectivity = connectivity
        self.nominal_cost = nominal_cost
        self.calls = 0

    def _goal_distance(self, cell: Cell) -> float:
        best = math.inf
        for g in self.goals:
            dr, dc = abs(cell[0] - g[0]), abs(cell[1] - g[1])
            d = max(dr, dc) + (math.sqrt(2) - 1) * min(dr, dc) if self.connectivity == 8 else dr + dc
            best = min(best, d)
        return best

    def alternatives(self, cost: np.ndarray, start: Cell) -> list[Plan]:
        """Best local plan through each first step, cheapest first."""
        self.calls += 1
        h, w = self.shape
        r = self.radius
        r0, r1 = max(0, start[0] - r), min(h - 1, start[0] + r)
        c0, c1 = max(0, start[1] - r), min(w - 1, start[1] + r)
        goals = set(self.goals)
        value: dict[Cell, float] = {}
        heap: list[tuple[float, Cell]] = []
        for rr in range(r0, r1 + 1):
            for cc in range(c0, c1 + 1):
                cell = (rr, cc)
                if not math.isfinite(cost[cell]):
                    continue
                if cell in goals:
                    v = 0.0
                elif max(abs(rr - start[0]), abs(cc - start[1])) == r:
                    v = self._goal_distance(cell) * self.nominal_cost
                else:
                    continue
                value[cell] = v
                heap.append((v, cell))
        heapq.heapify(heap)
        done: set[Cell] = set()
        nxt: dict[Cell, Cell] = {}
        while heap:
            v, cell = heapq.heappop(heap)
            if cell in done:
                continue
            done.add(cell)
            for d in self.dirs:
                dr, dc = DELTAS[d]
                u = (cell[0] - dr, cell[1] - dc)
                if not (r0 <= u[0] <= r1 and c0 <= u[1] <= c1) or u in done or u in goals:
                    continue
                if not math.isfinite(cost[u]):
                    continue
                corners = corner_cells(u, d)
                if corners and not (math.isfinite(cost[corners[0]]) and math.isfinite(cost[corners[1]])):
                    continue
                vu = v + cost[cell] * step_length(d)
                if vu < value.get(u, math.inf) - 1e-12:
                    value[u] = vu
                    nxt[u] = cell
                    heapq.heappush(heap, (vu, u))
        plans = []
        for d in self.dirs:
            dr, dc = DELTAS[d]
            n = (start[0] + dr, start[1] + dc)
            if n not in value:
                continue
            corners = corner_cells(start, d)
            if corners and not all(0 <= x[0] < h and 0 <= x[1] < w and math.isfinite(cost[x]) for x in corners):
                continue
            cells = [start, n]
            while cells[-1] in nxt and len(cells) < 4 * r + 4:
                cells.append(nxt[cells[-1]])
            plans.append(Plan(tuple(cells), cost[n] * step_length(d) + value[n]))
        plans.sort(key=lambda p: round(p.cost, 9))
        return plans
