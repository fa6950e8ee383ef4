"""Episodes: determinism, the energy model, summary contents, and untuned random arenas."""
import json

import numpy as np
import pytest

from embodied.agent import AgentConfig
from embodied.arena import KINDS, ArenaSpec, parse_ascii
from embodied.episode import distance_map, run_episode
from embodied.executors import GridExecutor
from embodied.governor import Governor
from embodied.scenarios import build

SUMMARY_KEYS = {"reached_goal", "regret", "laws", "metrics", "rho", "detectors"}
METRICS = {"flip_rate", "mismatch_persistence", "prefix_edit_rate", "meander_index", "freeze_ticks",
           "detour_inflation", "energy"}
LAWS = {"time_to_aid", "proceed_latency", "energy_per_m", "compute_per_m"}


def random_arena(seed):
    rng = np.random.default_rng(seed)
    kinds = np.where(rng.random((10, 10)) < 0.15, KINDS["rock"], KINDS["free"])
    free = np.argwhere(kinds == KINDS["free"])
    s, g = free[rng.choice(len(free), 2, replace=False)]
    return ArenaSpec(f"random{seed}", kinds, tuple(s), [tuple(g)], start_heading=int(rng.integers(0, 4)) * 2)


@pytest.mark.parametrize("seed", range(25))
def test_untuned_random_arenas_are_clean(seed):
    spec = random_arena(seed)
    if not np.isfinite(distance_map(spec)[spec.start]):
        pytest.skip("goal unreachable in this draw")
    for gov in (None, Governor.default()):
        s = run_episode(spec, AgentConfig(), gov, seed).summary
        assert s["reached_goal"]
        assert [k for k, v in s["detectors"].items() if v["fired"]] == []
        assert s["regret"] <= 0.05


def test_summary_has_the_contract_fields():
    spec, cfg = build("metric_mismatch")
    s = run_episode(spec, cfg, None, 0).summary
    assert SUMMARY_KEYS <= set(s)
    assert METRICS <= set(s["metrics"]) and LAWS <= set(s["laws"])
    assert set(s["rho"]) == {"energy", "time"}
    assert len(s["detectors"]) == 15 and all(set(v) == {"fired", "events"} for v in s["detectors"].values())
    json.dumps(s)                 # serialisable, no NaN
    assert "NaN" not in json.dumps(s)


def test_same_seed_same_trace_and_different_seed_differs():
    spec, cfg = build("plan_churn")
    a = run_episode(spec, cfg, None, 7).records
    b = run_episode(spec, cfg, None, 7).records
    c = run_episode(spec, cfg, None, 8).records
    assert json.dumps(a) == json.dumps(b)
    assert json.dumps(a) != json.dumps(c)


def test_unmodelled_ice_costs_more_than_predicted():
    spec, cfg = build("metric_mismatch")
    naive = run_episode(spec, cfg, None, 0).summary
    known = run_episode(spec, AgentConfig(), None, 0).summary
    assert naive["rho"]["energy"] > 1.1
    assert known["rho"]["energy"] == pytest.approx(1.0)
    assert naive["laws"]["energy_per_m"] > 2.0    # 0.5 m cells: 2 units per metre on normal tiles


def test_executor_turns_in_place_then_moves_and_charges_energy():
    spec = parse_ascii(">..F\n....", "t")
    ex = GridExecutor(spec)
    r = ex.apply(4)                      # south: turn first
    assert not r.moved and r.turned == 1.0 and r.energy == pytest.approx(0.3)
    r = ex.apply(4)
    assert r.moved and r.pos == (1, 0) and r.energy == pytest.approx(1.3)   # from rest: +0.3
    r = ex.apply(4)                      # off the grid: a bump
    assert r.bumped and not r.moved
    idle = ex.apply(None)
    assert idle.energy == pytest.approx(0.05)


def test_infeasible_arena_is_reported_not_raised():
    spec = parse_ascii(">#F", "walled")
    s = run_episode(spec).summary
    assert s["reached_goal"] is False and "infeasible" in s


def test_oracle_regret_is_zero_for_the_default_agent():
    spec, _ = build("clean_rocks")
    s = run_episode(spec).summary
    assert s["regret"] == 0.0 and s["oracle"]["reached_goal"]


def test_trace_round_trips_through_jsonl(tmp_path):
    from embodied.trace import read_jsonl, write_jsonl
    spec, cfg = build("myopic_ping_pong")
    records = run_episode(spec, cfg, None, 0, oracle=False).records
    write_jsonl(tmp_path / "t.jsonl", records)
    assert read_jsonl(tmp_path / "t.jsonl") == json.loads(json.dumps(records))
    (tmp_path / "cut.jsonl").write_text((tmp_path / "t.jsonl").read_text()[:-40])
    with pytest.raises(ValueError, match="not valid JSON"):
        read_jsonl(tmp_path / "cut.jsonl")


def test_identified_ice_scale_reroutes_the_planner():
    """Region tagging: with the ice's energy scale carried from an earlier episode, the
    planner takes the detour it did not know it needed (grid executor, no physics)."""
    spec = parse_ascii(".........\n>~~~~~~~F\n.........\n", "ice_shortcut")
    cfg = AgentConfig(unmodelled_terrain=True)
    naive = run_episode(spec, cfg, Governor.default(), 0, oracle=False)
    assert naive.records[0]["first"] == "E" and sum(r["ice"] for r in naive.records) == 7
    told = run_episode(spec, cfg, Governor.default(), 0, oracle=False, scales={"ice": 1.75})
    assert told.records[0]["first"] in ("N", "S") and not any(r["ice"] for r in told.records)
    assert told.summary["reached_goal"]
