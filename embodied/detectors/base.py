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
from collections import deque
from typing import Any, Callable, ClassVar

OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E", "NE": "SW", "SW": "NE", "NW": "SE", "SE": "NW"}


@dataclasses.dataclass
class Detector:
    """Base class; subclasses set ``name`` and ``window`` and implement ``check``."""

    name: ClassVar[str] = "detector"
    #: Per-record counts kept over the window in O(1) (``self.sums``), for cheap guards.
    counters: ClassVar[dict[str, Callable[[dict[str, Any]], float]]] = {}
    window: int = 10

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.buffer: deque = deque(maxlen=self.window)
        self._values: deque = deque(maxlen=self.window)
        self.sums = dict.fromkeys(self.counters, 0.0)
        self.events: list[dict[str, Any]] = []
        self._active = False
        self._quiet = 0

    @property
    def fired(self) -> bool:
        return bool(self.events)

    def update(self, rec: dict[str, Any]) -> bool:
        """Feed one record; return True while the condition holds."""
        if self.counters:
            if len(self._values) == self.window:
                for key, v in zip(self.counters, self._values[0]):
                    self.sums[key] -= v
            values = tuple(float(fn(rec)) for fn in self.counters.values())
            for key, v in zip(self.counters, values):
                self.sums[key] += v
            self._values.append(values)
        self.buffer.append(rec)
        hit = None
        if len(self.buffer) >= self.min_records() and self.guard():
            hit = self.check(rec)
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

    def check(self, rec: dict[str, Any]) -> dict[str, Any] | None:
        raise NotImplementedError

    def params(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    # --- helpers over the window ---
    def progress(self) -> float:
        """Decrease of the true distance to the goal over the window [cells]."""
        return self.buffer[0]["dist"] - self.buffer[-1]["dist"]

    def firsts(self) -> list[str | None]:
        return [r["first"] for r in self.buffer]

    def flips(self) -> list[bool]:
        return first_step_flips(list(self.buffer))


def first_step_flips(records: list[dict[str, Any]]) -> list[bool]:
    """Per record: the ``flip`` field (see ``embodied.trace.first_step_flip``)."""
    return [r["flip"] for r in records]


def changes(seq: list, mask: list[bool] | None = None) -> int:
    """Number of positions where a value differs from the one before (None skipped)."""
    n = 0
    for i in range(1, len(seq)):
        if seq[i] is None or seq[i - 1] is None:
            continue
        if seq[i] != seq[i - 1] and (mask is None or mask[i]):
            n += 1
    return n


def longest_run(flags: list[bool]) -> int:
    best = run = 0
    for f in flags:
        run = run + 1 if f else 0
        best = max(best, run)
    return best
