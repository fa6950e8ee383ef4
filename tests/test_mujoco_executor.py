"""The MuJoCo executor playing whole episodes: the decision stack on the physical robot
(real physics, each episode a few tens of simulated seconds)."""
import math
import os

os.environ.setdefault("MUJOCO_GL", "osmesa")

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")
pytest.importorskip("filterpy")

from embodied.arena import KINDS, ArenaSpec  # noqa: E402
from embodied.episode import run_episode  # noqa: E402
from embodied.executors.mujoco import MujocoExecutor, PhysicsSettings, calibrate, plan_time  # noqa: E402
from embodied.executors.mujoco.trajectory import Limits  # noqa: E402
from embodied.governor import Governor  # noqa: E402
from embodied.scenarios import build  # noqa: E402

EAST = 2


@pytest.fixture(scope="module")
def mismatch():
    spec, cfg = build("metric_mismatch")
    return run_episode(spec, cfg, None, 0, physics="mujoco")


@pytest.fixture(scope="module")
def control():
    spec, cfg = build("metric_mismatch_control")
    return run_episode(spec, cfg, None, 0, physics="mujoco")


def test_control_arena_matches_the_prediction(control):
    s = control.summary
    mj = s["mujoco"]
    assert s["reached_goal"] and mj["diverged"] is None and mj["timeouts"] == 0
    assert 0.95 <= mj["rho_time"] <= 1.05, mj["rho_time"]
    assert 0.95 <= mj["rho_energy"] <= 1.05, mj["rho_energy"]
    assert not any(v["fired"] for v in s["detectors"].values())


def test_ice_band_costs_more_than_predicted_and_slips(mismatch, control):
    mj, mc = mismatch.summary["mujoco"], control.summary["mujoco"]
    assert mismatch.summary["reached_goal"]
    assert mj["rho_time"] >= 1.05, mj["rho_time"]
    assert mj["rho_energy"] >= 1.15, mj["rho_energy"]
    assert mismatch.summary["detectors"]["metric_mismatch"]["fired"]
    assert mj["slip_ice_mean"] > 5 * mj["slip_other_mean"]
    # Odometry lies on ice: the estimate drifts further from the truth than on normal tiles.
    assert mj["est_gap_max"] > mc["est_gap_max"]
    # Turns on the ice cost more than predicted.
    ice_turns = [r for r in mismatch.records if r["ice"] and r["action"] == "turn"]
    assert ice_turns and all(r["energy"] > 1.15 * r["pred_energy"] for r in ice_turns)


def test_identified_scales_carry_to_the_next_episode(mismatch):
    spec, cfg = build("metric_mismatch")
    first = run_episode(spec, cfg, Governor.default(), 0, physics="mujoco", oracle=False).summary
    scales = first["identified_scales"]
    assert scales["ice"] > 1.2 and scales["ice_turn"] > 1.2, scales
    nxt = run_episode(spec, cfg, Governor.default(), 1, physics="mujoco", oracle=False, scales=scales).summary
    assert not nxt["detectors"]["metric_mismatch"]["fired"]
    # The same arena and seed without the scales: the mismatch is back, several times larger.
    again = run_episode(spec, cfg, None, 1, physics="mujoco", oracle=False).summary
    assert again["mujoco"]["rho_energy"] >= 1.15
    assert abs(nxt["mujoco"]["rho_energy"] - 1.0) < 0.25 * (again["mujoco"]["rho_energy"] - 1.0), nxt["mujoco"]


def test_ekf_tracks_truth_on_normal_tiles(control):
    gaps = [r["est_gap"] for r in control.records]
    assert max(gaps) < 0.08, f"estimate {max(gaps):.3f} m from the truth"
    assert sum(gaps) / len(gaps) < 0.05


def test_energy_adds_up_per_cell_and_in_units(mismatch):
    mj = mismatch.summary["mujoco"]
    assert sum(c["joules"] for c in mj["cells"].values()) == pytest.approx(mj["joules"], rel=1e-3)
    unit = mj["calibration"]["joules_per_unit"]
    assert sum(r["energy"] for r in mismatch.records) * unit == pytest.approx(mj["joules"], rel=1e-3)
    ice_cells = [k for k, v in mj["cells"].items() if v["slip"] > 0.05]
    assert ice_cells, "some cells of the band slip"


def test_same_seed_same_episode():
    spec, cfg = build("clean_open", "mirror")
    a = run_episode(spec, cfg, Governor.default(), 3, physics="mujoco", oracle=False)
    b = run_episode(spec, cfg, Governor.default(), 3, physics="mujoco", oracle=False)
    assert a.summary == b.summary and a.records == b.records


def test_calibrated_model_and_predicted_time():
    c = calibrate()
    e = c.energy
    assert e.move == 1.0 and c.joules_per_unit > 0
    # Starting, stopping and turning cost something, idling almost nothing; the fit is close.
    assert e.start > 0 and e.stop > 0 and e.turn > 0 and e.idle < 0.05
    assert c.residual < 0.15
    assert c.measured["rest_pass"] > c.measured["pass_pass"]
    # Predicted time: straight runs pass through, corners stop and turn.
    lim = Limits()
    straight = plan_time([EAST] * 4, EAST, lim, 0.5)
    corner = plan_time([EAST, EAST, 4, 4], EAST, lim, 0.5)
    assert corner > straight > 0


def arena(kind):
    kinds = np.full((3, 8), KINDS["free"])
    kinds[1, 2:6] = KINDS[kind]
    return ArenaSpec("strip", kinds, (1, 0), [(1, 7)], start_heading=EAST)


def test_executor_moves_cell_by_cell_and_refuses_walls():
    ex = MujocoExecutor(arena("free"), calibrate().energy, joules_per_unit=calibrate().joules_per_unit)
    r = ex.apply(EAST, True)
    assert r.moved and r.pos == (1, 1) and not r.bumped and r.physics["time_s"] > 0
    r = ex.apply(EAST, False)
    assert r.pos == (1, 2)
    x, y, _ = r.physics["pose"]
    assert math.dist((x, y), (1.25, 0.75)) < 0.06
    r = ex.apply(0)                     # turn north: in place
    assert not r.moved and r.turned == 1.0 and r.heading == 0
    r = ex.apply(0)                     # row 0 is free: a move north
    assert r.moved and r.pos == (0, 2)
    r = ex.apply(0)                     # now it is: refused, the robot stays
    assert r.bumped and not r.moved and r.pos == (0, 2)
    r = ex.apply(None)
    assert not r.moved and r.physics["time_s"] == pytest.approx(PhysicsSettings().idle_s, abs=0.03)


def test_divergence_ends_the_episode_with_a_reason():
    ex = MujocoExecutor(arena("free"), calibrate().energy)
    ex.model.opt.timestep = 5.0          # far past stability
    ex.model.opt.gravity[:] = (0, 0, -1e6)
    r = ex.apply(EAST, False)
    assert r.physics["diverged"] and "MuJoCo warning" in r.physics["diverged"]
    # MuJoCo reset the state; the result keeps the last good pose, not the reset one.
    assert not r.moved and r.pos == (1, 0) and r.physics["time_s"] >= 0
    assert all(math.isfinite(v) for v in r.physics["pose"])
    again = ex.apply(EAST, False)        # a diverged executor does nothing more
    assert not again.moved and again.physics["time_s"] == 0 and again.pos == (1, 0)


def test_idle_after_a_pass_through_move_brings_the_robot_to_rest():
    ex = MujocoExecutor(arena("free"), calibrate().energy)
    ex.apply(EAST, True)
    assert ex.moving
    r = ex.apply(None)
    assert not ex.moving and not r.moved and r.pos == (1, 1)


def test_cli_runs_on_the_robot_and_the_path_picture_draws_it(tmp_path, capsys):
    import json
    import subprocess
    import sys
    from pathlib import Path

    from embodied.cli import main
    out = tmp_path / "run"
    assert main(["run", "--scenario", "clean_open", "--physics", "mujoco", "--out", str(out)]) == 0
    assert "mujoco:" in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["physics"] == "mujoco" and summary["mujoco"]["planned_cells"]
    first = json.loads((out / "trace.jsonl").read_text().splitlines()[0])
    assert {"time_s", "joules", "slip", "est_gap", "pose", "path"} <= set(first)
    root = Path(__file__).resolve().parents[1]
    svg = tmp_path / "p.svg"
    proc = subprocess.run([sys.executable, str(root / "scripts" / "path_svg.py"), str(out), str(svg)],
                          capture_output=True, text=True, env={**os.environ, "PYTHONPATH": str(root)})
    assert proc.returncode == 0, proc.stderr
    text = svg.read_text()
    assert text.startswith("<svg") and text.count("<polyline") > 2
