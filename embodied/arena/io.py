"""Read and write arenas: a readable ASCII map and the full JSON form.

ASCII characters (one per cell, one line per row; lines starting with ';' are
comments):

    .  free            #  rock             o  social cell (impassable)
    F  goal / food     x  poisonous food   ~  ice (low friction)
    m  mirage          r  risky strip      ?  free cell under fog
    S  start, heading north;  ^ > v <  start heading N / E / S / W

The JSON form is an object with ``map`` (a list of such rows) and optional
``name``, ``start_heading`` ("N", "NE", ...), ``truth`` and ``belief`` layers
(lists of rows of numbers), ``fog`` (rows of 0/1), ``perturbations`` and
``cell_size`` [m].
"""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from ..geometry import NAMES, heading_from_name
from .spec import BELIEF_LAYERS, KINDS, TRUTH_LAYERS, ArenaError, ArenaSpec, default_truth_layer

CHAR_KIND = {".": "free", "#": "rock", "o": "social", "F": "food", "x": "poison",
             "~": "ice", "m": "mirage", "r": "risky", "?": "free",
             "S": "free", "^": "free", ">": "free", "v": "free", "<": "free"}
START_HEADING = {"S": 0, "^": 0, ">": 2, "v": 4, "<": 6}
KIND_CHAR = {"free": ".", "rock": "#", "social": "o", "food": "F", "poison": "x",
             "ice": "~", "mirage": "m", "risky": "r"}


def _rows_to_spec(name: str, rows: list[str], **extra: Any) -> ArenaSpec:
    rows = [r.rstrip("\r\n") for r in rows]
    rows = [r for r in rows if not r.startswith(";")]
    while rows and not rows[-1].strip():
        rows.pop()
    if not rows:
        raise ArenaError(f"arena {name!r}: map: no rows")
    width = len(rows[0])
    kinds = np.zeros((len(rows), width), dtype=np.int64)
    fog = np.zeros(kinds.shape, dtype=bool)
    starts: list[tuple[int, int, int]] = []
    goals: list[tuple[int, int]] = []
    for r, line in enumerate(rows):
        if len(line) != width:
            raise ArenaError(f"arena {name!r}: map: row {r} has {len(line)} cells, row 0 has {width}")
        for c, ch in enumerate(line):
            if ch not in CHAR_KIND:
                raise ArenaError(f"arena {name!r}: map: row {r}, column {c}: unknown character {ch!r}")
            kinds[r, c] = KINDS[CHAR_KIND[ch]]
            fog[r, c] = ch == "?"
            if ch in START_HEADING:
                starts.append((r, c, START_HEADING[ch]))
            if ch in "Fx":
                goals.append((r, c))
    if "start" in extra:
        start, heading = tuple(extra.pop("start")), extra.pop("start_heading", 0)
    else:
        if len(starts) != 1:
            where = ", ".join(f"row {r} column {c}" for r, c, _ in starts) or "none found"
            raise ArenaError(f"arena {name!r}: map: expected exactly one start (S ^ > v <), got {len(starts)} ({where})")
        start, heading = starts[0][:2], extra.pop("start_heading", starts[0][2])
    if "goals" in extra:
        goals = [tuple(g) for g in extra.pop("goals")]
    return ArenaSpec(name=name, kinds=kinds, start=start, goals=goals,
                     start_heading=heading, fog=extra.pop("fog", fog), **extra)


def parse_ascii(text: str, name: str = "ascii") -> ArenaSpec:
    """Build an arena from an ASCII map (see module docstring)."""
    return _rows_to_spec(name, text.splitlines())


def _grid(name: str, field: str, value: Any, dtype: type) -> np.ndarray:
    if not isinstance(value, list) or not value or not all(isinstance(row, list) for row in value):
        raise ArenaError(f"arena {name!r}: {field}: expected a list of rows of numbers")
    widths = {len(row) for row in value}
    if len(widths) != 1:
        raise ArenaError(f"arena {name!r}: {field}: ragged rows (lengths {sorted(widths)})")
    for r, row in enumerate(value):
        for c, v in enumerate(row):
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise ArenaError(f"arena {name!r}: {field}: row {r}, column {c}: expected a number, got {v!r}")
            if isinstance(v, float) and not math.isfinite(v):
                raise ArenaError(f"arena {name!r}: {field}: row {r}, column {c}: value {v!r} is not finite")
    return np.asarray(value, dtype=dtype)


def from_dict(data: Any, name: str = "json") -> ArenaSpec:
    """Build an arena from the JSON form (see module docstring)."""
    if not isinstance(data, dict):
        raise ArenaError(f"arena {name!r}: expected a JSON object, got {type(data).__name__}")
    known = {"name", "map", "start", "goals", "start_heading", "truth", "belief", "fog",
             "perturbations", "cell_size", "comment"}
    for key in data:
        if key not in known:
            raise ArenaError(f"arena {name!r}: {key}: unknown field (expected one of {', '.join(sorted(known))})")
    name = data.get("name", name)
    if not isinstance(name, str):
        raise ArenaError(f"arena {name!r}: name: expected a string, got {name!r}")
    rows = data.get("map")
    if not isinstance(rows, list) or not all(isinstance(r, str) for r in rows):
        raise ArenaError(f"arena {name!r}: map: expected a list of strings, got {type(rows).__name__}")
    extra: dict[str, Any] = {}
    if "start" in data:
        extra["start"] = data["start"]
        if not isinstance(data["start"], list) or len(data["start"]) != 2:
            raise ArenaError(f"arena {name!r}: start: expected [row, col], got {data['start']!r}")
    if "goals" in data:
        if not isinstance(data["goals"], list) or not all(isinstance(g, list) and len(g) == 2 for g in data["goals"]):
            raise ArenaError(f"arena {name!r}: goals: expected a list of [row, col], got {data['goals']!r}")
        extra["goals"] = data["goals"]
    if "start_heading" in data:
        h = data["start_heading"]
        if not isinstance(h, str):
            raise ArenaError(f"arena {name!r}: start_heading: expected one of {', '.join(NAMES)}, got {h!r}")
        try:
            extra["start_heading"] = heading_from_name(h)
        except ValueError:
            raise ArenaError(f"arena {name!r}: start_heading: expected one of {', '.join(NAMES)}, got {h!r}") from None
    for group in ("truth", "belief"):
        layers = data.get(group, {})
        if not isinstance(layers, dict):
            raise ArenaError(f"arena {name!r}: {group}: expected an object of layers")
        extra[group] = {k: _grid(name, f"{group}.{k}", v, float) for k, v in layers.items()}
    if "fog" in data:
        extra["fog"] = _grid(name, "fog", data["fog"], float) != 0
    if "perturbations" in data:
        if not isinstance(data["perturbations"], list):
            raise ArenaError(f"arena {name!r}: perturbations: expected a list")
        extra["perturbations"] = data["perturbations"]
    if "cell_size" in data:
        extra["cell_size"] = data["cell_size"]
    spec = _rows_to_spec(name, rows, **extra)
    return spec


def to_dict(spec: ArenaSpec) -> dict[str, Any]:
    """The JSON form of an arena; truth layers are written only where they differ from the kinds' defaults.

    The start is drawn in the map when it lies on a free cell with a compass
    heading; otherwise ``start`` is written explicitly. ``goals`` is written when
    it differs from the map's F and x cells.
    """
    start_char = {0: "^", 2: ">", 4: "v", 6: "<"}
    names = {v: k for k, v in KINDS.items()}
    rows = [[KIND_CHAR[names[int(k)]] for k in row] for row in spec.kinds]
    drawn = spec.start_heading in start_char and spec.kinds[spec.start] == KINDS["free"]
    if drawn:
        rows[spec.start[0]][spec.start[1]] = start_char[spec.start_heading]
    out: dict[str, Any] = {"name": spec.name, "map": ["".join(r) for r in rows]}
    if not drawn:
        out["start"] = list(spec.start)
    derived_goals = [tuple(int(v) for v in rc) for rc in np.argwhere(np.isin(spec.kinds, [KINDS["food"], KINDS["poison"]]))]
    if sorted(derived_goals) != sorted(spec.goals):
        out["goals"] = [list(g) for g in spec.goals]
    out["start_heading"] = NAMES[spec.start_heading]
    truth = {k: v.tolist() for k, v in spec.truth.items()
             if not np.array_equal(v, default_truth_layer(spec.kinds, k))}
    if truth:
        out["truth"] = truth
    if spec.belief:
        out["belief"] = {k: v.tolist() for k, v in spec.belief.items()}
    if spec.fog.any():
        out["fog"] = spec.fog.astype(int).tolist()
    if spec.perturbations:
        out["perturbations"] = spec.perturbations
    out["cell_size"] = spec.cell_size
    return out


def load(path: str | os.PathLike) -> ArenaSpec:
    """Read an arena from a ``.txt`` ASCII map or a ``.json`` file."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ArenaError(f"arena file {str(path)!r}: not found") from None
    except (OSError, UnicodeDecodeError) as e:
        raise ArenaError(f"arena file {str(path)!r}: cannot read ({e.__class__.__name__})") from None
    if path.suffix == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise ArenaError(f"arena file {str(path)!r}: invalid JSON at line {e.lineno}, column {e.colno}: {e.msg}") from None
        return from_dict(data, name=path.stem)
    if path.suffix == ".txt":
        return parse_ascii(text, name=path.stem)
    raise ArenaError(f"arena file {str(path)!r}: expected a .txt ASCII map or a .json file")


def dumps(spec: ArenaSpec) -> str:
    return json.dumps(to_dict(spec), indent=1)


__all__ = ["parse_ascii", "from_dict", "to_dict", "load", "dumps", "TRUTH_LAYERS", "BELIEF_LAYERS"]
