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
import operator
from typing import Any, Callable, ClassVar

OPPOSITE = {"N": "S", "S": "N", "E": "W", "W": "E", "NE": "SW", "SW": "NE", "NW": "SE", "SE": "NW"}

Feature = Callable[[list[dict[str, Any]]], float]


def _prev(recs: list[dict[str, Any]], k: int = 1) -> dict[str, Any] | None:
    return recs[-1 - k] if len(recs) > k else None


#: Per-record features every detector may count over its window (see ``WindowCounts``).
FEATURE_NAMES: tuple[str, ...] = (
    "flip_tie", "near_tie", "moved", "turned", "idle", "replanned", "revealed", "new_obs", "unknown_left",
    "edit", "edit_sum", "both_planners", "mismatch", "route_flip", "route_flip_tie", "reversal", "retreat")


def shared_features(rs: list[dict[str, Any]]) -> tuple:
    """The shared features of the newest record, in ``FEATURE_NAMES`` order (one call per record)."""
    r = rs[-1]
    tie = r["near_tie"]
    local, glob = r["local_first"], r["global_first"]
    both = local is not None and glob is not None
    edit = r["prefix_edit"]
    route_flip = r["route_flip"]
    moved = r["moved"]
    return (r["flip"] and tie, tie, moved, r["turned"], r["action"] == "idle", r["replanned"], r["revealed"],
            r["new_obs"] > 0, r["unknown"] > 0, bool(edit), edit or 0.0, both, both and local != glob,
            route_flip, route_flip and tie, _reversal(rs),
            moved and len(rs) > 1 and r["dist"] > rs[-2]["dist"])


def _reversal(rs: list[dict[str, Any]]) -> bool:
    """A move straight back against the previous move."""
    rec, prev = rs[-1], _prev(rs)
    return bool(rec["moved"] and prev is not None and prev["last_dir"] is not None
                and OPPOSITE[prev["last_dir"]] == rec["dir"])


class WindowCounts:
    """The records of an episode so far, with running totals of per-record features.

    One instance is shared by all detectors of a bank: a record's features are
    computed once, and the count of any feature over any window is O(1).
    ``features`` adds detector-specific ones (named ``detector.key``), each a
    function of the records so far that scores the newest one. Each is called
    exactly once per record, in order, so it may keep a running state (a run
    length) in its closure; a bank builds fresh ones for every episode.
    """

    def __init__(self, features: dict[str, Feature] | None = None) -> None:
        extra = features or {}
        self.records: list[dict[str, Any]] = []
        #: column of each feature in ``rows``
        self.index: dict[str, int] = {k: i for i, k in enumerate((*FEATURE_NAMES, *extra))}
        #: running totals: rows[t][i] is the total of feature i over the first t records
        self.rows: list[tuple] = [(0,) * len(self.index)]
        self._extra = tuple(extra.values())

    def add(self, rec: dict[str, Any]) -> None:
        recs = self.records
        recs.append(rec)
        values = shared_features(recs) + tuple([fn(recs) for fn in self._extra])
        self.rows.append(tuple(map(operator.add, self.rows[-1], values)))


@dataclasses.dataclass
class Detector:
    """Base class; subclasses set ``name`` and ``window`` and implement ``check``."""

    name: ClassVar[str] = "detector"
    window: int = 10

    def __post_init__(self) -> None:
        self.reset()

    def features(self) -> dict[str, Feature]:
        """Detector-specific features (they may use its parameters); counted as ``self.count(key)``."""
        return {}

    def trigger(self) -> tuple[str, float] | None:
        """A necessary condition for firing, as (feature, minimum count over the window):
        while it fails the bank skips ``check``. None: check every record."""
        return None

    def skip(self) -> None:
        """A record on which the trigger failed, so the condition cannot hold."""
        self._quiet += 1
        if self._quiet >= self.window:
            self._active = False

    def reset(self) -> None:
        self._own_counts: WindowCounts | None = None
        self._counts: WindowCounts | None = None
        self._cols: dict[str, int] = {}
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
                self._own_counts = WindowCounts({f"{self.name}.{k}": fn for k, fn in self.features().items()})
            counts = self._own_counts
            counts.add(rec)
        if counts is not self._counts:
            self._counts, self._cols = counts, {}
        n = len(counts.records)
        self._n = n if n < self.window else self.window
        hit = self.check(rec) if self._n >= self._min else None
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

    def count(self, key: str, last: int | None = None) -> float:
        """Total of feature ``key`` (shared, or this detector's own) over the window,
        or over its ``last`` newest records."""
        i = self._cols.get(key)
        if i is None:
            index = self._counts.index
            i = self._cols[key] = index.get(f"{self.name}.{key}", index.get(key))
        rows = self._counts.rows
        return rows[-1][i] - rows[-1 - (self._n if last is None else last)][i]

    def first(self) -> dict[str, Any]:
        """The oldest record in the window."""
        return self._counts.records[-self._n]

    def check(self, rec: dict[str, Any]) -> dict[str, Any] | None:
        raise NotImplementedError

    def params(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    # --- helpers over the window ---
    def progress(self) -> float:
        """Decrease of the true distance to the goal over the window [cells]."""
        recs = self._counts.records
        return recs[-self._n]["dist"] - recs[-1]["dist"]


def changes(seq: list) -> int:
    """Number of positions where a value differs from the one before (None skipped)."""
    return sum(1 for a, b in zip(seq, seq[1:]) if a is not None and b is not None and a != b)
