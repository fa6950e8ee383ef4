"""Inputs that could make physics or planning misbehave are refused or clamped."""
import json

import numpy as np
import pytest

from embodied.agent import AgentConfig
from embodied.arena import ArenaError, from_dict, parse_ascii
from embodied.cli import main
from embodied.episode import distance_map, run_episode
from embodied.governor import Governor

GOOD = ["S..", "...", "..F"]


@pytest.mark.parametrize("extra, field", [
    ({"perturbations": [{"type": "jitter", "cells": [[0, 1]], "amplitude": 1.5}]}, "amplitude"),
    ({"perturbations": [{"type": "threat_cue", "cell": [0, 1], "tick": 2, "magnitude": 1}]}, "not both"),
    ({"perturbations": [{"type": "threat_cue", "tick": 0, "every": 0, "magnitude": 1}]}, "every"),
    ({"perturbations": [{"type": "weight_drift", "weight": "memory", "rate": 0.1}]}, "weight"),
    ({"cell_size": 1e-9}, "cell_size"),
    ({"cell_size": True}, "cell_size"),
])
def test_bad_scripts_and_sizes_are_refused(extra, field):
    with pytest.raises(ArenaError, match=field):
        from_dict({"map": GOOD, **extra})


def test_negative_drift_never_makes_the_risk_weight_negative():
    spec = from_dict({"map": GOOD, "perturbations": [{"type": "weight_drift", "weight": "risk", "rate": -10}]})
    ep = run_episode(spec, AgentConfig(), None, 0)
    assert min(r["risk_weight"] for r in ep.records) >= 0.0
    assert all(p["cost"] is None or p["cost"] >= 0 for r in ep.records for p in r["plans"])


def test_drift_accumulates():
    spec = from_dict({"map": ["S.........", ".........F"],
                      "perturbations": [{"type": "weight_drift", "weight": "risk", "rate": 0.5}]})
    ep = run_episode(spec, AgentConfig(), None, 0)
    w = [r["risk_weight"] for r in ep.records]
    assert w[-1] == pytest.approx(4.0 + 0.5 * len(w))


def test_diagonal_moves_do_not_cut_corners():
    spec = parse_ascii("F.#\n.#.\n#.S", "diag")
    assert not np.isfinite(distance_map(spec, 8)[spec.start])
    assert run_episode(spec, AgentConfig(connectivity=8)).summary.get("infeasible")
    open_spec = parse_ascii("F..\n...\n..S", "open")
    s = run_episode(open_spec, AgentConfig(connectivity=8)).summary
    assert s["reached_goal"] and s["extra"]["path_length"] == pytest.approx(2 * 2 ** 0.5, abs=1e-3)


def test_integer_settings_given_as_floats_are_integers():
    cfg = AgentConfig.from_dict({"max_ticks": 10.0, "sensing_radius": 2.0, "poison_trail": 3.0})
    assert cfg.max_ticks == 10 and isinstance(cfg.sensing_radius, int) and isinstance(cfg.poison_trail, int)
    with pytest.raises(ValueError, match="agent.max_ticks"):
        AgentConfig.from_dict({"max_ticks": 10.5})


@pytest.mark.parametrize("config, field", [
    ({"cost_ema": {"alpha": 2.0}}, "cost_ema.alpha"),
    ({"commitment": {"beta": 0.5}}, "commitment.beta"),
    ({"hysteresis_band": {"theta_minus": 3.0, "theta_plus": 1.0}}, "theta_minus"),
    ({"progress_quota": {"window": 2.5}}, "progress_quota.window"),
])
def test_lever_parameters_are_range_checked(config, field):
    with pytest.raises(ValueError, match=field):
        Governor.from_config(config)


def test_variant_applies_to_arena_files(tmp_path, capsys):
    f = tmp_path / "a.txt"
    f.write_text(">..\n...\n..F\n")
    assert main(["run", "--arena", str(f), "--variant", "mirror", "--out", str(tmp_path / "o")]) == 0
    arena = json.loads((tmp_path / "o" / "arena.json").read_text())
    assert arena["map"][0] == "..<" and arena["map"][2] == "F.."


def test_unwritable_output_is_one_line(tmp_path, capsys):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        rc = main(["scenarios", "export", "flip_flop", "--out", str(ro / "x.json")])
    finally:
        ro.chmod(0o700)
    err = capsys.readouterr().err
    import os
    if os.geteuid() == 0:
        pytest.skip("root can write anywhere")
    assert rc == 2 and err.count("\n") == 1 and err.startswith("embodied: error:")
