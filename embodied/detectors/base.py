"""Detector base: an online check over a sliding window of trace records.

A detector reads trace records only (the dicts of ``embodied.trace``), one per
tick, through ``update``. It never sees the scenario or absolute coordinates:
it works on directions, costs, distances-to-goal and flags, so a mirrored,
transposed or shifted arena gives the same answer. When its condition starts
to hold it appends an event with the numbers that made it fire; it fires again
only after the condition has lapsed for a whole window.
"""
from __future__ import annotations

import dataclasses
from typing import Any, Callable, ClassVar

OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E", "NE": "SW", "SW": "NE", "NW": "SE", "SE": "NW"}

#: Per-record features that detectors count over their windows (see ``WindowCounts``).
FEATURES: dict[str, Callable[[dict[str, Any]], float]] = {
    "flip_tie": lambda r: r["flip"] and r["near_tie"],
    "near_tie": lambda r: r["near_tie"],
    "moved": lambda r: r["moved"],
    "idle": lambda r: r["action"] == "idle",
    "replanned": lambda r: r["replanned"],
    "switched": lambda r: r["switched"],
    "revealed": lambda r: r["revealed"],
    "edit": lambda r: bool(r["prefix_edit"]),
    "mismatch": lambda r: (r["local_first"] is not None and r["global_first"] is not None
                           and r["local_first"] != r["global_first"]),
    "route_flip": lambda r: r["route_flip"],
    "route_flip_tie": lambda r: r["route_flip"] and r["near_tie"],
}
_FEATURE_ITEMS = tuple(FEATURES.items())


class WindowCounts:
    """The records of an episode so far, with running totals of ``FEATURES``.

    One instance is shared by all detectors of a bank: a record's features are
    computed once, any window's count is O(1), and a detector builds its window
    of records only when its cheap guard holds.
    """

    def __init__(self) -> None:
        self.records: list[dict[str, Any]] = []
        self.cum: dict[str, list[float]] = {k: [0] for k in FEATURES}
        self._lists = [(self.cum[k], fn) for k, fn in _FEATURE_ITEMS]

    def add(self, rec: dict[str, Any]) -> None:
        self.records.append(rec)
        for c, fn in self._lists:
            c.append(c[-1] + fn(rec))



@dataclasses.dataclass
class Detector:
    """Base class; subclasses set ``name`` and ``window`` and implement ``check``."""

    name: ClassVar[str] = "detector"
    window: int = 10

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self._own_counts: WindowCounts | None = None
        self._counts: WindowCounts | None = None
        self._n = 0
        self._min = self.min_records()
        self.events: list[dict[str, Any]] = []
        self._active = False
        self._quiet = 0

    @property
    def fired(self) -> bool:
        return bool(self.events)

    @property
    def buffer(self) -> list[dict[str, Any]]:
        """The records in the window, oldest first."""
        return self._counts.records[-self._n:]

    def update(self, rec: dict[str, Any], counts: WindowCounts | None = None) -> bool:
        """Feed one record; return True while the condition holds.

        ``counts`` is the bank's shared ``WindowCounts`` (already holding ``rec``);
        a detector used on its own keeps its own.
        """
        if counts is None:
            if self._own_counts is None:
                self._own_counts = WindowCounts()
            counts = self._own_counts
            counts.add(rec)
        self._counts = counts
        n = len(counts.records)
        self._n = n if n < self.window else self.window
        hit = self.check(rec) if self._n >= self._min and self.guard() else None
        if hit:
            if not self._active:
                self.events.append({"t": rec["t"], **hit})
            self._active, self._quiet = True, 0
            return True
        self._quiet += 1
        if self._quiet >= self.window:
            self._active = False
        return False

    def min_records(self) -> int:
        return self.window

    def guard(self) -> bool:
        """A cheap necessary condition; ``check`` runs only when it holds."""
        return True

    def count(self, key: str) -> float:
        """How many records in the window have feature ``key`` (see ``FEATURES``)."""
        c = self._counts.cum[key]
        return c[-1] - c[-1 - self._n]

    def check(self, rec: dict[str, Any]) -> dict[str, Any] | None:
        raise NotImplementedError

    def params(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    # --- helpers over the window ---
    def progress(self) -> float:
        """Decrease of the true distance to the goal over the window [cells]."""
        recs = self._counts.records
        return recs[-self._n]["dist"] - recs[-1]["dist"]

    def firsts(self) -> list[str | None]:
        return [r["first"] for r in self.buffer]

    def flips(self) -> list[bool]:
        return first_step_flips(list(self.buffer))


def first_step_flips(records: list[dict[str, Any]]) -> list[bool]:
    """Per record: the ``flip`` field (see ``embodied.trace.first_step_flip``)."""
    return [r["flip"] for r in records]


def changes(seq: list) -> int:
    """Number of positions where a value differs from the one before (None skipped)."""
    return sum(1 for a, b in zip(seq, seq[1:]) if a is not None and b is not None and a != b)


def longest_run(flags: list[bool]) -> int:
    best = run = 0
    for f in flags:
        run = run + 1 if f else 0
        best = max(best, run)
    return best
