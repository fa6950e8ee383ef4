"""Grid geometry shared by every pure module: directions, headings, turns.

Cells are ``(row, col)`` with row 0 at the top of an ASCII map. Directions are
indexed clockwise from north in steps of 45 degrees; a 4-connected grid uses the
even indices only. A heading is a direction index.
"""
from __future__ import annotations

import math

#: (drow, dcol) per direction index, clockwise from north.
DELTAS: tuple[tuple[int, int], ...] = (
    (-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))
NAMES: tuple[str, ...] = ("N", "NE", "E", "SE", "S", "SW", "W", "NW")
DIRS4: tuple[int, ...] = (0, 2, 4, 6)
DIRS8: tuple[int, ...] = tuple(range(8))


def directions(connectivity: int) -> tuple[int, ...]:
    """Direction indices for a 4- or 8-connected grid."""
    if connectivity == 4:
        return DIRS4
    if connectivity == 8:
        return DIRS8
    raise ValueError(f"connectivity: expected 4 or 8, got {connectivity!r}")


def corner_cells(cell: tuple[int, int], d: int) -> tuple[tuple[int, int], tuple[int, int]] | None:
    """The two orthogonal neighbours a diagonal move squeezes between (None for a straight move).

    A diagonal move is allowed only when both are passable: no cutting corners.
    """
    if d % 2 == 0:
        return None
    dr, dc = DELTAS[d]
    return (cell[0] + dr, cell[1]), (cell[0], cell[1] + dc)


def step_length(d: int) -> float:
    """Length of one move in direction ``d`` [cells]."""
    return math.sqrt(2.0) if d % 2 else 1.0


def turn_amount(h_from: int, h_to: int) -> int:
    """Smallest rotation from one heading to another, in 45-degree steps (0..4)."""
    k = (h_to - h_from) % 8
    return min(k, 8 - k)


def turn_ticks(h_from: int | None, h_to: int) -> int:
    """Ticks of turning in place needed before moving along ``h_to``.

    The robot rotates at most 90 degrees per tick, so a 45 or 90 degree turn
    costs one tick and a reversal two. ``None`` (no heading yet) costs nothing.
    """
    if h_from is None:
        return 0
    return (turn_amount(h_from, h_to) + 1) // 2


def rotate_toward(h_from: int, h_to: int) -> int:
    """Heading after one tick of turning from ``h_from`` toward ``h_to``."""
    k = (h_to - h_from) % 8
    if k == 0:
        return h_from
    if k <= 4:
        return (h_from + min(k, 2)) % 8
    return (h_from - min(8 - k, 2)) % 8


def chebyshev(a: tuple[int, int], b: tuple[int, int]) -> int:
    """Chebyshev (king-move) distance between two cells."""
    return max(abs(a[0] - b[0]), abs(a[1] - b[1]))


def heading_from_name(name: str) -> int:
    try:
        return NAMES.index(name.upper())
    except ValueError:
        raise ValueError(f"heading: expected one of {', '.join(NAMES)}, got {name!r}") from None
