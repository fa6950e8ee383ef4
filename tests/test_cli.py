"""The `embodied` command line, called in-process through main() (and once as a subprocess)."""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from embodied.arena import load
from embodied.cli import main
from embodied.scenarios import SCENARIOS, build

REPO = Path(__file__).resolve().parents[1]

SMALL_MAP = "; a small open arena\nS....\n.##..\n....F\n"


def strict_json(text: str):
    """Parse JSON, refusing the non-standard NaN / Infinity constants."""
    def refuse(name):
        raise ValueError(f"non-standard JSON constant {name}")
    return json.loads(text, parse_constant=refuse)


def error_line(capsys, *needles: str) -> str:
    """The CLI's stderr: exactly one line starting with 'embodied: error:' holding every needle."""
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert len(lines) == 1, f"expected one line on stderr, got {err!r}"
    line = lines[0]
    assert line.startswith("embodied: error:"), line
    for needle in needles:
        assert needle in line, f"{needle!r} not in {line!r}"
    return line


def write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


@pytest.fixture
def small_txt(tmp_path) -> Path:
    return write(tmp_path / "small.txt", SMALL_MAP)


# ================================================================== run
def run_scenario(tmp_path, name: str, governor: str, out: str) -> tuple[int, Path]:
    d = tmp_path / out
    return main(["run", "--scenario", name, "--governor", governor, "--out", str(d)]), d


def test_run_governed_flip_flop_writes_outputs(tmp_path, capsys):
    rc, out = run_scenario(tmp_path, "flip_flop", "on", "gov")
    assert rc == 0
    assert capsys.readouterr().err == ""
    assert sorted(p.name for p in out.iterdir()) == ["arena.json", "config.json", "summary.json", "trace.jsonl"]

    lines = (out / "trace.jsonl").read_text().splitlines()
    assert lines
    records = [strict_json(line) for line in lines]
    assert all(isinstance(r, dict) for r in records)
    assert [r["t"] for r in records] == list(range(len(records)))

    summary = strict_json((out / "summary.json").read_text())
    for key in ("reached_goal", "regret", "laws", "metrics", "rho", "detectors"):
        assert key in summary, key
    assert summary["ticks"] == len(records)
    assert summary["reached_goal"] is True
    assert summary["detectors"]["flip_flop"]["fired"] is False

    arena = load(out / "arena.json")
    expected, cfg = build("flip_flop")
    np.testing.assert_array_equal(arena.kinds, expected.kinds)
    assert arena.start == expected.start and arena.goals == expected.goals

    config = strict_json((out / "config.json").read_text())
    assert config["scenario"] == "flip_flop" and config["seed"] == 0
    assert config["agent"] == cfg.to_dict()
    assert isinstance(config["governor"], dict) and config["governor"]


def test_run_naive_flip_flop_fires_flip_flop(tmp_path, capsys):
    rc, out = run_scenario(tmp_path, "flip_flop", "off", "naive")
    assert rc == 0
    summary = strict_json((out / "summary.json").read_text())
    assert summary["detectors"]["flip_flop"]["fired"] is True
    assert summary["detectors"]["flip_flop"]["events"]
    assert strict_json((out / "config.json").read_text())["governor"] is None
    assert "flip_flop" in capsys.readouterr().out


def test_run_is_deterministic(tmp_path):
    _, a = run_scenario(tmp_path, "flip_flop", "on", "a")
    _, b = run_scenario(tmp_path, "flip_flop", "on", "b")
    assert (a / "trace.jsonl").read_bytes() == (b / "trace.jsonl").read_bytes()
    assert (a / "summary.json").read_bytes() == (b / "summary.json").read_bytes()


def test_run_arena_txt(tmp_path, small_txt, capsys):
    out = tmp_path / "out"
    assert main(["run", "--arena", str(small_txt), "--out", str(out)]) == 0
    summary = strict_json((out / "summary.json").read_text())
    assert summary["reached_goal"] is True
    assert (out / "trace.jsonl").read_text().strip()
    assert strict_json((out / "config.json").read_text())["arena"] == str(small_txt)
    assert load(out / "arena.json").shape == (3, 5)
    assert "small" in capsys.readouterr().out


def test_run_arena_json(tmp_path):
    arena = tmp_path / "open.json"
    arena.write_text(json.dumps({"name": "open", "map": ["S...", "....", "...F"], "start_heading": "E"}))
    out = tmp_path / "out"
    assert main(["run", "--arena", str(arena), "--out", str(out)]) == 0
    summary = strict_json((out / "summary.json").read_text())
    assert summary["reached_goal"] is True
    back = load(out / "arena.json")
    assert back.name == "open" and back.start_heading == 2


def test_run_into_existing_empty_dir(tmp_path, small_txt):
    out = tmp_path / "empty"
    out.mkdir()
    assert main(["run", "--arena", str(small_txt), "--out", str(out)]) == 0
    assert (out / "summary.json").exists()


def test_run_with_governor_file(tmp_path, small_txt):
    gov = write(tmp_path / "gov.json", json.dumps({"commitment": {}}))
    out = tmp_path / "out"
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(out)]) == 0
    assert list(strict_json((out / "config.json").read_text())["governor"]) == ["commitment"]


def test_run_with_agent_file(tmp_path, small_txt):
    agent = write(tmp_path / "agent.json", json.dumps({"connectivity": 8, "max_ticks": 40}))
    out = tmp_path / "out"
    assert main(["run", "--arena", str(small_txt), "--agent", str(agent), "--out", str(out)]) == 0
    cfg = strict_json((out / "config.json").read_text())["agent"]
    assert cfg["connectivity"] == 8 and cfg["max_ticks"] == 40


# =========================================================== run errors
def test_run_missing_arena_file(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", "--arena", str(tmp_path / "nope.txt"), "--out", str(out)]) == 2
    error_line(capsys, "nope.txt", "not found")
    assert not out.exists()


def test_run_malformed_arena(tmp_path, capsys):
    bad = write(tmp_path / "bad.txt", "S...\n..q.\n...F\n")
    out = tmp_path / "out"
    assert main(["run", "--arena", str(bad), "--out", str(out)]) == 2
    error_line(capsys, "row 1", "column 2", "'q'")
    assert not out.exists()


def test_run_ragged_arena(tmp_path, capsys):
    bad = write(tmp_path / "ragged.txt", "S...\n..\n...F\n")
    assert main(["run", "--arena", str(bad), "--out", str(tmp_path / "out")]) == 2
    error_line(capsys, "row 1")


def test_run_invalid_json_arena(tmp_path, capsys):
    bad = write(tmp_path / "bad.json", '{"map": ["S.F"],\n "name": }')
    assert main(["run", "--arena", str(bad), "--out", str(tmp_path / "out")]) == 2
    error_line(capsys, "line 2", "column")


def test_run_unknown_scenario(tmp_path, capsys):
    assert main(["run", "--scenario", "no_such_thing", "--out", str(tmp_path / "out")]) == 2
    error_line(capsys, "no_such_thing")


@pytest.mark.parametrize("which", ["both", "neither"])
def test_run_needs_exactly_one_of_arena_and_scenario(tmp_path, small_txt, capsys, which):
    args = ["run", "--out", str(tmp_path / "out")]
    if which == "both":
        args += ["--arena", str(small_txt), "--scenario", "flip_flop"]
    assert main(args) == 2
    error_line(capsys, "--arena", "--scenario")
    assert not (tmp_path / "out").exists()


def test_run_refuses_non_empty_output_dir(tmp_path, small_txt, capsys):
    out = tmp_path / "out"
    out.mkdir()
    keep = out / "keep.json"
    payload = b'{"precious": true}\n\x00\xff'
    keep.write_bytes(payload)
    assert main(["run", "--arena", str(small_txt), "--out", str(out)]) == 2
    error_line(capsys, "--out", "--force")
    assert keep.read_bytes() == payload
    assert sorted(p.name for p in out.iterdir()) == ["keep.json"]


def test_run_force_writes_into_non_empty_dir(tmp_path, small_txt):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("keep")
    assert main(["run", "--arena", str(small_txt), "--out", str(out), "--force"]) == 0
    assert (out / "summary.json").exists() and (out / "keep.txt").read_text() == "keep"


def test_run_out_is_a_file(tmp_path, small_txt, capsys):
    out = write(tmp_path / "file", "x")
    assert main(["run", "--arena", str(small_txt), "--out", str(out)]) == 2
    error_line(capsys, "--out")
    assert out.read_text() == "x"


def test_run_governor_invalid_json(tmp_path, small_txt, capsys):
    gov = write(tmp_path / "gov.json", '{"commitment": ')
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "--governor", "line 1", "column")
    assert not (tmp_path / "o").exists()


def test_run_governor_missing_file(tmp_path, small_txt, capsys):
    gov = tmp_path / "nothing.json"
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "--governor", "not found")


def test_run_governor_unknown_lever(tmp_path, small_txt, capsys):
    gov = write(tmp_path / "gov.json", json.dumps({"telepathy": {}}))
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "telepathy", "unknown lever")


def test_run_governor_unknown_parameter(tmp_path, small_txt, capsys):
    gov = write(tmp_path / "gov.json", json.dumps({"commitment": {"bogus": 1}}))
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "commitment", "bogus")


def test_run_governor_string_parameter(tmp_path, small_txt):
    gov = write(tmp_path / "gov.json", json.dumps({"canonical_tie_break": {"policy": "canonical"}}))
    out = tmp_path / "o"
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(out)]) == 0
    config = strict_json((out / "config.json").read_text())
    assert config["governor"]["canonical_tie_break"]["policy"] == "canonical"


@pytest.mark.parametrize("levers", [
    pytest.param({"progress_quota": {"window": 2.5}}, id="float-for-integer-window"),
    pytest.param({"commitment": {"commit_steps": float("inf")}}, id="infinite-commit-steps"),
    pytest.param({"commitment": {"commit_steps": -1}}, id="negative"),
    pytest.param({"commitment": {"commit_steps": True}}, id="bool"),
    pytest.param({"commitment": {"commit_steps": "3"}}, id="string-for-number"),
    pytest.param({"canonical_tie_break": {"policy": 7}}, id="number-for-string"),
    pytest.param({"commitment": 3}, id="params-not-object"),
    pytest.param([["commitment"]], id="not-an-object"),
])
def test_run_governor_bad_parameter_values(tmp_path, small_txt, capsys, levers):
    gov = write(tmp_path / "gov.json", json.dumps(levers))
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "governor")


def test_run_governor_file_not_utf8(tmp_path, small_txt, capsys):
    gov = tmp_path / "gov.json"
    gov.write_bytes(b"\xff\xfe{}")
    assert main(["run", "--arena", str(small_txt), "--governor", str(gov), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "--governor", "gov.json")


@pytest.mark.parametrize("settings, needle", [
    ({"telekinesis": True}, "telekinesis"),
    ({"connectivity": 5}, "connectivity"),
    ({"max_ticks": -3}, "max_ticks"),
    ({"risk_weight": "high"}, "risk_weight"),
    ({"tie_break": "coin"}, "tie_break"),
    ([1, 2], "--agent"),
])
def test_run_agent_bad_settings(tmp_path, small_txt, capsys, settings, needle):
    agent = write(tmp_path / "agent.json", json.dumps(settings))
    assert main(["run", "--arena", str(small_txt), "--agent", str(agent), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, needle)
    assert not (tmp_path / "o").exists()


def test_run_agent_invalid_json(tmp_path, small_txt, capsys):
    agent = write(tmp_path / "agent.json", "{connectivity: 4}")
    assert main(["run", "--arena", str(small_txt), "--agent", str(agent), "--out", str(tmp_path / "o")]) == 2
    error_line(capsys, "--agent", "line 1")


def test_subprocess_bad_arena_exits_2_with_one_line(tmp_path):
    bad = write(tmp_path / "bad.txt", "S..\n.%.\n..F\n")
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    proc = subprocess.run([sys.executable, "-m", "embodied", "run", "--arena", str(bad), "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, env=env, cwd=tmp_path, timeout=60)
    assert proc.returncode == 2
    lines = proc.stderr.splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("embodied: error:")
    assert "row 1" in lines[0] and "column 1" in lines[0] and "'%'" in lines[0]
    assert proc.stdout == ""
    assert not (tmp_path / "o").exists()


# ============================================================= taxonomy
@pytest.mark.parametrize("command", ["taxonomy", "run"])
def test_unknown_physics(tmp_path, capsys, command):
    out = tmp_path / "t.json"
    extra = ["--seeds", "1"] if command == "taxonomy" else ["--scenario", "clean_open"]
    with pytest.raises(SystemExit) as exc:
        main([command, "--physics", "bullet", *extra, "--out", str(out)])
    assert exc.value.code == 2
    error_line(capsys, "--physics", "bullet")
    assert not out.exists()


@pytest.mark.parametrize("seeds", ["0", "-1"])
def test_taxonomy_non_positive_seeds(tmp_path, capsys, seeds):
    out = tmp_path / "t.json"
    assert main(["taxonomy", "--seeds", seeds, "--out", str(out)]) == 2
    error_line(capsys, "--seeds", seeds)
    assert not out.exists()


def test_taxonomy_non_positive_workers(tmp_path, capsys):
    out = tmp_path / "t.json"
    assert main(["taxonomy", "--seeds", "1", "--workers", "0", "--out", str(out)]) == 2
    error_line(capsys, "--workers")
    assert not out.exists()


# ============================================================ scenarios
@pytest.mark.parametrize("argv", [["scenarios"], ["scenarios", "list"]])
def test_scenarios_lists_every_name(capsys, argv):
    assert main(argv) == 0
    out = capsys.readouterr().out
    first_words = [line.split()[0] for line in out.splitlines() if line.strip()]
    assert sorted(first_words) == sorted(SCENARIOS)


def test_scenarios_export_round_trips(tmp_path, capsys):
    path = tmp_path / "sub" / "phobia.json"
    assert main(["scenarios", "export", "phobia", "--out", str(path)]) == 0
    data = strict_json(path.read_text())
    assert "comment" in data
    spec = load(path)
    expected, _ = build("phobia")
    assert spec.name == "phobia"
    np.testing.assert_array_equal(spec.kinds, expected.kinds)
    assert spec.start == expected.start and sorted(spec.goals) == sorted(expected.goals)
    assert spec.start_heading == expected.start_heading
    assert set(spec.belief) == set(expected.belief)
    for key in expected.belief:
        np.testing.assert_array_equal(spec.belief[key], expected.belief[key])
    for key in expected.truth:
        np.testing.assert_array_equal(spec.truth[key], expected.truth[key])
    assert spec.perturbations == expected.perturbations
    assert str(path) in capsys.readouterr().out


def test_scenarios_export_variant(tmp_path):
    path = tmp_path / "m.json"
    assert main(["scenarios", "export", "phobia", "--variant", "mirror", "--out", str(path)]) == 0
    np.testing.assert_array_equal(load(path).kinds, build("phobia", "mirror")[0].kinds)


def test_exported_arena_runs(tmp_path):
    path = tmp_path / "ff.json"
    assert main(["scenarios", "export", "flip_flop", "--out", str(path)]) == 0
    out = tmp_path / "out"
    assert main(["run", "--arena", str(path), "--out", str(out)]) == 0
    assert "reached_goal" in strict_json((out / "summary.json").read_text())


def test_scenarios_export_refuses_existing_file(tmp_path, capsys):
    path = tmp_path / "phobia.json"
    payload = b"not an arena \x00 keep me\n"
    path.write_bytes(payload)
    assert main(["scenarios", "export", "phobia", "--out", str(path)]) == 2
    error_line(capsys, "--out", "--force")
    assert path.read_bytes() == payload
    assert sorted(p.name for p in tmp_path.iterdir()) == ["phobia.json"]


def test_scenarios_export_force_replaces(tmp_path):
    path = write(tmp_path / "phobia.json", "old")
    assert main(["scenarios", "export", "phobia", "--out", str(path), "--force"]) == 0
    assert load(path).name == "phobia"


def test_scenarios_export_unknown_name(tmp_path, capsys):
    path = tmp_path / "x.json"
    assert main(["scenarios", "export", "no_such_thing", "--out", str(path)]) == 2
    error_line(capsys, "no_such_thing")
    assert not path.exists()


@pytest.mark.parametrize("argv, needle", [
    (["scenarios", "export"], "NAME"),
    (["scenarios", "export", "phobia"], "--out"),
])
def test_scenarios_export_missing_arguments(capsys, argv, needle):
    assert main(argv) == 2
    error_line(capsys, needle)
