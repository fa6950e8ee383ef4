"""Variants of an arena from one operation each: mirror, transpose, embed.

Detectors must give the same answer on every variant, so tests run scenarios
through these to check that nothing hinges on absolute coordinates.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from ..geometry import DELTAS
from .spec import KINDS, TRUTH_BASE, ArenaSpec

Cell = tuple[int, int]


def _remap(spec: ArenaSpec, grid: Callable[[np.ndarray], np.ndarray],
           cell: Callable[[Cell], Cell], direction: Callable[[int, int], tuple[int, int]],
           name: str) -> ArenaSpec:
    dr, dc = direction(*DELTAS[spec.start_heading])
    perturbations = []
    for p in spec.perturbations:
        q = dict(p)
        if "cells" in q:
            q["cells"] = [list(cell(tuple(c))) for c in q["cells"]]
        if "cell" in q:
            q["cell"] = list(cell(tuple(q["cell"])))
        perturbations.append(q)
    return ArenaSpec(
        name=name, kinds=grid(spec.kinds), start=cell(spec.start),
        goals=[cell(g) for g in spec.goals], start_heading=DELTAS.index((dr, dc)),
        truth={k: grid(v) for k, v in spec.truth.items()},
        belief={k: grid(v) for k, v in spec.belief.items()},
        fog=grid(spec.fog), perturbations=perturbations, cell_size=spec.cell_size)


def mirror(spec: ArenaSpec) -> ArenaSpec:
    """Left-right mirror image."""
    w = spec.shape[1]
    return _remap(spec, lambda a: a[:, ::-1].copy(), lambda c: (c[0], w - 1 - c[1]),
                  lambda dr, dc: (dr, -dc), spec.name + "-mirrored")


def flip(spec: ArenaSpec) -> ArenaSpec:
    """Top-bottom mirror image."""
    h = spec.shape[0]
    return _remap(spec, lambda a: a[::-1, :].copy(), lambda c: (h - 1 - c[0], c[1]),
                  lambda dr, dc: (-dr, dc), spec.name + "-flipped")


def transpose(spec: ArenaSpec) -> ArenaSpec:
    """Swap rows and columns."""
    return _remap(spec, lambda a: a.T.copy(), lambda c: (c[1], c[0]),
                  lambda dr, dc: (dc, dr), spec.name + "-transposed")


def embed(spec: ArenaSpec, shape: tuple[int, int], offset: tuple[int, int],
          fill: str = "rock") -> ArenaSpec:
    """Place the arena inside a larger grid of ``fill`` cells at ``offset``."""
    h, w = spec.shape
    r0, c0 = offset
    if r0 < 0 or c0 < 0 or r0 + h > shape[0] or c0 + w > shape[1]:
        raise ValueError(f"embed: a {h}x{w} arena does not fit a {shape} grid at offset {offset}")

    def grid(a: np.ndarray) -> np.ndarray:
        base = {np.dtype(bool): False}.get(a.dtype)
        if base is None:
            base = KINDS[fill] if a.dtype.kind == "i" else 0.0
        out = np.full(shape, base, dtype=a.dtype)
        out[r0:r0 + h, c0:c0 + w] = a
        return out

    out = _remap(spec, grid, lambda c: (c[0] + r0, c[1] + c0), lambda dr, dc: (dr, dc),
                 f"{spec.name}-embedded")
    # Truth layers outside the original area take the base value of their kind.
    for key, layer in out.truth.items():
        inside = np.zeros(shape, dtype=bool)
        inside[r0:r0 + h, c0:c0 + w] = True
        layer[~inside] = TRUTH_BASE[key]
    return out


VARIANTS = {"mirror": mirror, "flip": flip, "transpose": transpose}
