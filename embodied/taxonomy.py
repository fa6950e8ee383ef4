"""The taxonomy table: every behaviour's scenario naive and governed, and the clean
controls, over many seeds; one row per behaviour.

Seed ``s`` runs the scenario in variant ``variant_for_seed(s)`` (identity,
mirrored, flipped, transposed, embedded in a larger grid) with generator seed
``s``, so a row only holds if nothing hinges on absolute coordinates.

A row holds when naive fires on >= 90% of seeds, governed on <= 10% (not
required for phobia, whose escape is extinction; the dithering detectors must
stay quiet on it instead), clean <= 5%, evidence improves by >= 50%, and the
governed regret (mean over seeds) is <= 0.05.
"""
from __future__ import annotations

import dataclasses
import json
import multiprocessing
import os
from pathlib import Path
from statistics import mean
from typing import Any, Iterable

from .detectors import BEHAVIOURS, DITHERING
from .episode import run_episode
from .governor import Governor
from .scenarios import BEHAVIOUR_SCENARIOS, CLEAN_CONTROLS, build, variant_for_seed
from .trace import write_jsonl

#: Evidence metric per behaviour: (section, key). All are lower-is-better.
EVIDENCE: dict[str, tuple[str, str]] = {
    "flip_flop": ("metrics", "flip_rate"),
    "plan_churn": ("metrics", "prefix_edit_rate"),
    "perseveration": ("extra", "reversals_per_100"),
    "paralysis": ("extra", "time_to_first_step"),
    "hypervigilance": ("extra", "pauses_per_100"),
    "futile_search": ("extra", "energy_excess"),
    "belief_incoherence": ("metrics", "mismatch_persistence"),
    "tie_break_thrash": ("metrics", "flip_rate"),
    "corridor_thrashing": ("extra", "route_alternations"),
    "optimality_compulsion": ("extra", "sub_delta_swaps"),
    "metric_mismatch": ("extra", "rho_energy_gap"),
    "policy_oscillation": ("extra", "route_alternations"),
    "myopic_ping_pong": ("extra", "reversals_per_100"),
    "exploration_paralysis": ("metrics", "freeze_ticks"),
    "phobia": ("metrics", "detour_inflation"),
}
MIN_NAIVE, MAX_GOVERNED, MAX_CLEAN, MIN_EVIDENCE, MAX_REGRET = 0.9, 0.1, 0.05, 0.5, 0.05


@dataclasses.dataclass(frozen=True)
class Job:
    scenario: str
    seed: int
    governed: bool
    physics: str = "grid"


def run_job(job: Job) -> dict[str, Any]:
    """One episode of the table; returns its summary and trace."""
    spec, cfg = build(job.scenario, variant_for_seed(job.seed))
    ep = run_episode(spec, cfg, Governor.default() if job.governed else None, job.seed, physics=job.physics)
    return {"scenario": job.scenario, "seed": job.seed, "governed": job.governed,
            "variant": variant_for_seed(job.seed), "summary": ep.summary, "records": ep.records}


def jobs(seeds: int, physics: str = "grid") -> list[Job]:
    out = []
    for s in BEHAVIOUR_SCENARIOS + CLEAN_CONTROLS:
        for seed in range(seeds):
            for governed in (False, True):
                out.append(Job(s.name, seed, governed, physics))
    return out


def run_all(seeds: int, workers: int = 1, physics: str = "grid") -> list[dict[str, Any]]:
    """Run every job; the result order (and content) is the same for any worker count."""
    todo = jobs(seeds, physics)
    if workers <= 1:
        return [run_job(j) for j in todo]
    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(workers) as pool:
        return pool.map(run_job, todo, chunksize=8 if physics == "grid" else 1)


def _metric(summary: dict[str, Any], behaviour: str) -> float | None:
    section, key = EVIDENCE[behaviour]
    return summary.get(section, {}).get(key)


def _mean(values: Iterable[float | None]) -> float | None:
    vals = [v for v in values if v is not None]
    return mean(vals) if vals else None


def table(results: list[dict[str, Any]], seeds: int, physics: str = "grid") -> dict[str, Any]:
    """Build the table from episode results."""
    by = {}
    for r in results:
        by.setdefault((r["scenario"], r["governed"]), []).append(r["summary"])
    clean = [s for c in CLEAN_CONTROLS for g in (False, True) for s in by.get((c.name, g), [])]
    rows = []
    for sc in BEHAVIOUR_SCENARIOS:
        b = sc.behaviour
        naive, gov = by.get((sc.name, False), []), by.get((sc.name, True), [])
        fired = lambda sums, det=b: sum(s["detectors"][det]["fired"] for s in sums) / max(len(sums), 1)
        ev_n, ev_g = _mean(_metric(s, b) for s in naive), _mean(_metric(s, b) for s in gov)
        if ev_n is None or ev_g is None:
            improvement = None
        elif ev_n == 0:
            improvement = 0.0 if ev_g == 0 else -1.0
        else:
            improvement = (ev_n - ev_g) / abs(ev_n)
        regrets = [s["regret"] for s in gov if s.get("regret") is not None]
        row = {
            "behaviour": b, "scenario": sc.name, "seeds": len(naive),
            "naive_fire_rate": round(fired(naive), 4), "governed_fire_rate": round(fired(gov), 4),
            "clean_fire_rate": round(fired(clean), 4),
            "evidence_metric": ".".join(EVIDENCE[b]),
            "evidence_naive": None if ev_n is None else round(ev_n, 5),
            "evidence_governed": None if ev_g is None else round(ev_g, 5),
            "evidence_improvement": None if improvement is None else round(improvement, 4),
            "regret_governed": round(mean(regrets), 5) if regrets else None,
            "regret_governed_max": round(max(regrets), 5) if regrets else None,
            "regret_naive": round(_mean(s["regret"] for s in naive), 4) if naive else None,
            "governed_reached_rate": round(sum(s["reached_goal"] for s in gov) / max(len(gov), 1), 4),
        }
        if b == "phobia":
            row["dithering_fire_rate"] = round(
                sum(any(s["detectors"][d]["fired"] for d in DITHERING) for s in naive + gov) / max(len(naive + gov), 1), 4)
        row["holds"] = holds(row)
        rows.append(row)
    return {"physics": physics, "seeds": seeds, "rows": rows,
            "clean_controls": [c.name for c in CLEAN_CONTROLS], "behaviours": list(BEHAVIOURS)}


def holds(row: dict[str, Any]) -> bool:
    ok = (row["naive_fire_rate"] >= MIN_NAIVE and row["clean_fire_rate"] <= MAX_CLEAN
          and (row["evidence_improvement"] or 0) >= MIN_EVIDENCE
          and row["regret_governed"] is not None and row["regret_governed"] <= MAX_REGRET)
    if row["behaviour"] == "phobia":
        return ok and row.get("dithering_fire_rate", 1) == 0
    return ok and row["governed_fire_rate"] <= MAX_GOVERNED


def format_table(t: dict[str, Any]) -> str:
    """The table as aligned text."""
    head = (f"{'behaviour':22s} {'naive':>6s} {'gov':>6s} {'clean':>6s} {'evidence metric':34s} "
            f"{'naive':>8s} {'gov':>8s} {'improv':>7s} {'regret':>7s}  ok")
    lines = [f"taxonomy on {t['physics']}, {t['seeds']} seeds", head, "-" * len(head)]
    fmt = lambda v, w=8: f"{v:>{w}.3f}" if isinstance(v, (int, float)) else f"{'-':>{w}s}"
    for r in t["rows"]:
        lines.append(f"{r['behaviour']:22s} {r['naive_fire_rate']:>6.2f} {r['governed_fire_rate']:>6.2f} "
                     f"{r['clean_fire_rate']:>6.2f} {r['evidence_metric']:34s} {fmt(r['evidence_naive'])} "
                     f"{fmt(r['evidence_governed'])} {fmt(r['evidence_improvement'], 7)} {fmt(r['regret_governed'], 7)}"
                     f"  {'yes' if r['holds'] else 'NO'}")
    n = sum(r["holds"] for r in t["rows"])
    lines.append(f"rows holding: {n}/{len(t['rows'])}")
    return "\n".join(lines)


def write_traces(results: list[dict[str, Any]], root: str | os.PathLike) -> None:
    """One trace (JSONL) and summary (JSON) per episode under ``root/SCENARIO/``."""
    root = Path(root)
    for r in results:
        d = root / r["scenario"]
        d.mkdir(parents=True, exist_ok=True)
        stem = f"{'governed' if r['governed'] else 'naive'}-seed{r['seed']}"
        write_jsonl(d / f"{stem}.jsonl", r["records"])
        tmp = d / f".{stem}.summary.json.tmp"
        tmp.write_text(json.dumps(r["summary"], indent=1))
        os.replace(tmp, d / f"{stem}.summary.json")
