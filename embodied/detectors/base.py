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
from typing import Any, ClassVar

OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E", "NE": "SW", "SW": "NE", "NW": "SE", "SE": "NW"}


@dataclasses.dataclass
class Detector:
    """Base class; subclasses set ``name`` and ``window`` and implement ``check``."""

    name: ClassVar[str] = "detector"
    window: int = 10

    def __post_init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.buffer: deque = deque(maxlen=self.window)
        self.events: list[dict[str, Any]] = []
        self._active = False
        self._quiet = 0
        self.state: dict[str, Any] = {}

    @property
    def fired(self) -> bool:
        return bool(self.events)

    def update(self, rec: dict[str, Any]) -> bool:
        """Feed one record; return True while the condition holds."""
        self.buffer.append(rec)
        hit = self.check(rec) if len(self.buffer) >= self.min_records() else None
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
    """Per record: did the chosen first step change other than by following the plan?

    After a move the expected first step is the previous plan's second step;
    after a turn or an idle tick it is the previous first step.
    """
    out = [False]
    for prev, rec in zip(records, records[1:]):
        dirs = prev["prefix_dirs"]
        expected = (dirs[1] if len(dirs) > 1 else None) if prev["moved"] else (dirs[0] if dirs else None)
        out.append(rec["first"] is not None and expected is not None and rec["first"] != expected)
    return out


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
