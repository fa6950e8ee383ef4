"""Arenas: the ASCII and JSON forms, their validation, load(), and the variants."""
from __future__ import annotations

import json

import numpy as np
import pytest

from embodied.arena import (KINDS, ArenaError, ArenaSpec, dumps, embed, flip, from_dict, load, mirror,
                            parse_ascii, to_dict, transpose)

N, NE, E, SE, S, SW, W, NW = range(8)


def one_line_error(excinfo: pytest.ExceptionInfo, *needles: str) -> str:
    """The message of an ArenaError: one line, containing every needle."""
    msg = str(excinfo.value)
    assert "\n" not in msg, msg
    assert msg.strip(), "empty error message"
    for needle in needles:
        assert needle in msg, f"{needle!r} not in {msg!r}"
    return msg


def same_layout(a: ArenaSpec, b: ArenaSpec) -> None:
    np.testing.assert_array_equal(a.kinds, b.kinds)
    assert a.start == b.start
    assert sorted(a.goals) == sorted(b.goals)
    assert a.start_heading == b.start_heading


def same_arena(a: ArenaSpec, b: ArenaSpec) -> None:
    same_layout(a, b)
    assert set(a.truth) == set(b.truth)
    for key in a.truth:
        np.testing.assert_array_equal(a.truth[key], b.truth[key], err_msg=f"truth.{key}")
    assert set(a.belief) == set(b.belief)
    for key in a.belief:
        np.testing.assert_array_equal(a.belief[key], b.belief[key], err_msg=f"belief.{key}")
    np.testing.assert_array_equal(a.fog, b.fog)
    assert a.perturbations == b.perturbations
    assert a.cell_size == b.cell_size


# A 4x6 arena with every kind, two goals (F and x), fog, and an east-facing start.
RICH_MAP = """\
; a comment line
>.#o~F
m?r..x
......
; another comment, in the middle
..?...
"""


# ============================================================== ASCII parsing
@pytest.mark.parametrize("char, heading", [("S", N), ("^", N), (">", E), ("v", S), ("<", W)])
def test_start_characters_give_start_cell_and_heading(char, heading):
    spec = parse_ascii(f"...\n.{char}.\n..F\n")
    assert spec.start == (1, 1)
    assert spec.start_heading == heading
    assert spec.kinds[1, 1] == KINDS["free"]


def test_every_character_maps_to_its_kind():
    spec = parse_ascii(RICH_MAP)
    assert spec.shape == (4, 6)
    expected = [
        ["free", "free", "rock", "social", "ice", "food"],
        ["mirage", "free", "risky", "free", "free", "poison"],
        ["free"] * 6,
        ["free"] * 6,
    ]
    assert spec.kinds.tolist() == [[KINDS[k] for k in row] for row in expected]
    assert spec.start == (0, 0) and spec.start_heading == E


def test_goals_are_food_and_poison_cells():
    spec = parse_ascii(RICH_MAP)
    assert sorted(spec.goals) == [(0, 5), (1, 5)]
    assert spec.cells_of("food") == [(0, 5)]
    assert spec.cells_of("poison") == [(1, 5)]


def test_fog_marks_question_marks_as_hidden_free_cells():
    spec = parse_ascii(RICH_MAP)
    assert spec.fog.dtype == bool
    assert sorted(map(tuple, np.argwhere(spec.fog).tolist())) == [(1, 1), (3, 2)]
    assert spec.kinds[1, 1] == KINDS["free"] and spec.kinds[3, 2] == KINDS["free"]


def test_no_fog_without_question_marks():
    spec = parse_ascii("S.F\n")
    assert spec.fog.shape == (1, 3) and not spec.fog.any()


def test_passable_excludes_rock_and_social():
    spec = parse_ascii(RICH_MAP)
    passable = spec.passable()
    assert not passable[0, 2] and not passable[0, 3]
    assert passable[0, 4] and passable[1, 2] and passable[1, 0] and passable[0, 5]


def test_truth_defaults_follow_kinds():
    spec = parse_ascii(RICH_MAP)
    assert spec.truth["friction"][0, 4] == pytest.approx(0.05)   # ice
    assert spec.truth["energy"][0, 4] == pytest.approx(1.6)      # ice
    assert spec.truth["risk"][1, 2] == pytest.approx(0.3)        # risky strip
    assert spec.truth["friction"][2, 0] == 1.0
    assert spec.truth["energy"][2, 0] == 1.0
    assert spec.truth["risk"][2, 0] == 0.0


def test_comment_lines_are_ignored():
    plain = parse_ascii("S.\n.F\n")
    commented = parse_ascii("; header\nS.\n; between rows: ###\n.F\n;trailer\n")
    same_arena(plain, commented)


def test_trailing_blank_lines_and_crlf_are_accepted():
    spec = parse_ascii("S.F\r\n...\r\n\r\n\n")
    assert spec.shape == (2, 3)
    assert spec.goals == [(0, 2)]


@pytest.mark.parametrize("h, w", [(1, 2), (3, 7), (12, 15), (25, 4)])
def test_non_default_sizes(h, w):
    rows = [["."] * w for _ in range(h)]
    rows[0][0] = "S"
    rows[h - 1][w - 1] = "F"
    spec = parse_ascii("\n".join("".join(r) for r in rows))
    assert spec.shape == (h, w)
    assert spec.start == (0, 0) and spec.goals == [(h - 1, w - 1)]
    for layer in spec.truth.values():
        assert layer.shape == (h, w)
    assert spec.fog.shape == (h, w)


def test_name_is_kept():
    assert parse_ascii("S.F", name="tiny").name == "tiny"


# ============================================================= ASCII errors
def test_unknown_character_names_row_column_and_char():
    with pytest.raises(ArenaError) as e:
        parse_ascii("S..\n..q\n..F\n", name="bad")
    one_line_error(e, "row 1", "column 2", "'q'", "bad")


def test_unknown_character_row_counts_map_rows_not_comment_lines():
    with pytest.raises(ArenaError) as e:
        parse_ascii("; comment\nS..\n.Z.\n..F\n")
    one_line_error(e, "row 1", "column 1", "'Z'")


def test_trailing_space_is_an_unknown_character():
    with pytest.raises(ArenaError) as e:
        parse_ascii("S.F \n....\n")
    one_line_error(e, "row 0", "column 3", "' '")


def test_ragged_rows_name_the_row_and_lengths():
    with pytest.raises(ArenaError) as e:
        parse_ascii("S...\n...\n...F\n")
    one_line_error(e, "map", "row 1", "3", "4")


def test_no_start():
    with pytest.raises(ArenaError) as e:
        parse_ascii("...\n..F\n")
    one_line_error(e, "start", "got 0")


def test_two_starts_names_both():
    with pytest.raises(ArenaError) as e:
        parse_ascii("S..\n..>\n..F\n")
    one_line_error(e, "start", "got 2", "row 0 column 0", "row 1 column 2")


def test_no_goal():
    with pytest.raises(ArenaError) as e:
        parse_ascii("S..\n...\n")
    one_line_error(e, "goal")


def test_empty_map():
    for text in ("", "; only a comment\n", "\n\n"):
        with pytest.raises(ArenaError) as e:
            parse_ascii(text)
        one_line_error(e, "map")


def test_arena_error_is_a_value_error():
    assert issubclass(ArenaError, ValueError)


# ================================================================ JSON form
def rich_spec() -> ArenaSpec:
    base = parse_ascii(RICH_MAP, name="rich")
    h, w = base.shape
    friction = base.truth["friction"].copy()
    friction[2, 3] = 0.5
    memory = np.zeros((h, w))
    memory[2, 1] = 0.75
    fear = np.linspace(0.0, 1.0, h * w).reshape(h, w)
    return base.copy(
        truth={**base.truth, "friction": friction},
        belief={"memory": memory, "fear": fear},
        perturbations=[
            {"type": "jitter", "cells": [[2, 0], [2, 1]], "amplitude": 0.2},
            {"type": "threat_cue", "magnitude": 2.0, "cell": [3, 4], "radius": 1},
            {"type": "threat_cue", "magnitude": 1.0, "tick": 5, "every": 3},
            {"type": "weight_drift", "weight": "risk", "rate": 0.01},
        ],
        cell_size=0.25)


def test_round_trip_preserves_everything():
    spec = rich_spec()
    same_arena(spec, from_dict(to_dict(spec)))


def test_round_trip_through_json_text():
    spec = rich_spec()
    back = from_dict(json.loads(dumps(spec)))
    same_arena(spec, back)
    assert back.name == "rich"


@pytest.mark.parametrize("heading", range(8))
def test_round_trip_preserves_every_heading(heading):
    spec = parse_ascii("....\n.S..\n...F\n").copy(start_heading=heading)
    same_arena(spec, from_dict(to_dict(spec)))


def test_round_trip_with_explicit_goal_subset():
    # Two food cells, but only one of them is a goal.
    spec = from_dict({"map": ["S.F", "..F"], "goals": [[1, 2]]})
    assert spec.goals == [(1, 2)]
    same_arena(spec, from_dict(to_dict(spec)))


def test_round_trip_start_on_ice():
    spec = from_dict({"map": ["~.F"], "start": [0, 0], "start_heading": "E"})
    assert spec.kinds[0, 0] == KINDS["ice"]
    same_arena(spec, from_dict(to_dict(spec)))


def test_round_trip_goal_on_free_cell():
    spec = from_dict({"map": ["S..", "..."], "goals": [[1, 2]]})
    assert spec.kinds[1, 2] == KINDS["free"]
    same_arena(spec, from_dict(to_dict(spec)))


def test_round_trip_of_catalogue_scenarios():
    from embodied.scenarios import SCENARIOS, build
    for name in SCENARIOS:
        for variant in ("identity", "mirror", "embed"):
            spec, _ = build(name, variant)
            same_arena(spec, from_dict(to_dict(spec)))


def test_json_start_goals_and_heading():
    spec = from_dict({"name": "j", "map": ["....", "....", "...."], "start": [2, 1],
                      "goals": [[0, 3], [0, 0]], "start_heading": "SW"})
    assert spec.name == "j"
    assert spec.start == (2, 1) and sorted(spec.goals) == [(0, 0), (0, 3)]
    assert spec.start_heading == SW


def test_json_fog_layer_overrides_map():
    spec = from_dict({"map": ["S..", "..F"], "fog": [[0, 1, 0], [1, 0, 0]]})
    assert spec.fog.tolist() == [[False, True, False], [True, False, False]]


def test_json_comment_field_is_accepted():
    spec = from_dict({"map": ["S.F"], "comment": "anything"})
    assert spec.goals == [(0, 2)]


def test_json_start_on_rock_fails():
    with pytest.raises(ArenaError) as e:
        from_dict({"map": ["..F", ".#."], "start": [1, 1]})
    one_line_error(e, "start", "[1, 1]", "rock")


@pytest.mark.parametrize("kind_char, kind", [("#", "rock"), ("o", "social")])
def test_json_goal_on_blocking_cell_fails(kind_char, kind):
    with pytest.raises(ArenaError) as e:
        from_dict({"map": ["S.F", f".{kind_char}."], "goals": [[1, 1]]})
    one_line_error(e, "goals", "[1, 1]", kind)


GOOD = ["S..", "...", "..F"]
ZEROS = [[0.0] * 3 for _ in range(3)]


def layer_with(value, r=1, c=1):
    rows = [list(row) for row in ZEROS]
    rows[r][c] = value
    return rows


BAD_JSON = [
    pytest.param([1, 2], "object", id="not-an-object"),
    pytest.param({"name": "x"}, "map", id="map-missing"),
    pytest.param({"map": "S.F"}, "map", id="map-a-string"),
    pytest.param({"map": ["S.F", 3]}, "map", id="map-with-a-number"),
    pytest.param({"map": [["S", ".", "F"]]}, "map", id="map-of-lists"),
    pytest.param({"map": ["S.F", ".q."]}, "map", id="map-unknown-char"),
    pytest.param({"map": GOOD, "name": 3}, "name", id="name-not-string"),
    pytest.param({"map": GOOD, "truth": {"risk": layer_with("high")}}, "truth.risk", id="layer-string-value"),
    pytest.param({"map": GOOD, "truth": {"risk": layer_with(True)}}, "truth.risk", id="layer-bool-value"),
    pytest.param({"map": GOOD, "truth": {"risk": layer_with(None)}}, "truth.risk", id="layer-null-value"),
    pytest.param({"map": GOOD, "truth": {"risk": layer_with(float("nan"))}}, "truth.risk", id="layer-nan"),
    pytest.param({"map": GOOD, "truth": {"energy": layer_with(float("inf"))}}, "truth.energy", id="layer-inf"),
    pytest.param({"map": GOOD, "belief": {"fear": layer_with(float("nan"))}}, "belief.fear", id="belief-nan"),
    pytest.param({"map": GOOD, "truth": {"friction": layer_with(-0.1)}}, "truth.friction", id="layer-negative"),
    pytest.param({"map": GOOD, "belief": {"memory": layer_with(-1)}}, "belief.memory", id="belief-negative"),
    pytest.param({"map": GOOD, "truth": {"energy": layer_with(1e6 + 1)}}, "truth.energy", id="layer-too-big"),
    pytest.param({"map": GOOD, "belief": {"fear": layer_with(2e6)}}, "belief.fear", id="belief-too-big"),
    pytest.param({"map": GOOD, "truth": {"risk": [[0, 0, 0], [0, 0], [0, 0, 0]]}}, "truth.risk",
                 id="layer-ragged"),
    pytest.param({"map": GOOD, "truth": {"risk": [[0, 0, 0], [0, 0, 0]]}}, "truth.risk", id="layer-wrong-rows"),
    pytest.param({"map": GOOD, "belief": {"fear": [[0] * 4] * 3}}, "belief.fear", id="layer-wrong-cols"),
    pytest.param({"map": GOOD, "truth": {"risk": [0, 0, 0]}}, "truth.risk", id="layer-flat-list"),
    pytest.param({"map": GOOD, "truth": {"risk": []}}, "truth.risk", id="layer-empty"),
    pytest.param({"map": GOOD, "truth": [ZEROS]}, "truth", id="truth-not-object"),
    pytest.param({"map": GOOD, "truth": {"temperature": ZEROS}}, "truth.temperature", id="unknown-truth-layer"),
    pytest.param({"map": GOOD, "belief": {"hope": ZEROS}}, "belief.hope", id="unknown-belief-layer"),
    pytest.param({"map": GOOD, "fog": [[0, 1], [1, 0]]}, "fog", id="fog-wrong-shape"),
    pytest.param({"map": GOOD, "fog": [[0, 1, "x"], [0, 0, 0], [0, 0, 0]]}, "fog", id="fog-string"),
    pytest.param({"map": GOOD, "colour": "red"}, "colour", id="unknown-top-level-field"),
    pytest.param({"map": GOOD, "perturbations": {"type": "jitter"}}, "perturbations", id="perturbations-not-list"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "earthquake"}]}, "perturbations[0].type",
                 id="unknown-perturbation-type"),
    pytest.param({"map": GOOD, "perturbations": ["jitter"]}, "perturbations[0].type", id="perturbation-not-object"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "jitter", "cells": [[1, 1], [3, 0]], "amplitude": 0.1}]},
                 "perturbations[0].cells", id="jitter-cell-out-of-bounds"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "jitter", "cells": [[1, -1]], "amplitude": 0.1}]},
                 "perturbations[0].cells", id="jitter-cell-negative"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "jitter", "cells": [], "amplitude": 0.1}]},
                 "perturbations[0].cells", id="jitter-no-cells"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "jitter", "cells": [[1, 1]], "amplitude": "big"}]},
                 "perturbations[0].amplitude", id="jitter-amplitude-string"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "jitter", "cells": [[1, 1]], "amplitude": 0.1},
                                                 {"type": "threat_cue"}]},
                 "perturbations[1]", id="threat-cue-without-magnitude"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "threat_cue", "magnitude": 1.0}]},
                 "perturbations[0]", id="threat-cue-without-cell-or-tick"),
    pytest.param({"map": GOOD, "perturbations": [{"type": "weight_drift", "weight": "joy", "rate": 0.1}]},
                 "perturbations[0].weight", id="weight-drift-unknown-weight"),
    pytest.param({"map": GOOD, "start_heading": 3}, "start_heading", id="start-heading-int"),
    pytest.param({"map": GOOD, "start_heading": None}, "start_heading", id="start-heading-null"),
    pytest.param({"map": GOOD, "start_heading": "Q"}, "start_heading", id="start-heading-unknown-name"),
    pytest.param({"map": GOOD, "start": [1]}, "start", id="start-not-pair"),
    pytest.param({"map": GOOD, "start": [5, 0]}, "start", id="start-out-of-bounds"),
    pytest.param({"map": GOOD, "goals": [[0, 1, 2]]}, "goals", id="goals-not-pairs"),
    pytest.param({"map": GOOD, "goals": [[0, 7]]}, "goals", id="goal-out-of-bounds"),
    pytest.param({"map": GOOD, "goals": []}, "goals", id="goals-empty"),
    pytest.param({"map": GOOD, "cell_size": 0}, "cell_size", id="cell-size-zero"),
    pytest.param({"map": GOOD, "cell_size": "big"}, "cell_size", id="cell-size-string"),
]


@pytest.mark.parametrize("data, field", BAD_JSON)
def test_from_dict_errors_are_one_line_and_name_the_field(data, field):
    with pytest.raises(ArenaError) as e:
        from_dict(data)
    one_line_error(e, field)


@pytest.mark.parametrize("field, value", [("start", [1.7, 0]), ("start", [True, 0]), ("goals", [[2.5, 2]])])
def test_non_integer_cells_are_rejected(field, value):
    with pytest.raises(ArenaError) as e:
        from_dict({"map": GOOD, field: value})
    one_line_error(e, field)


def test_string_start_coordinate_is_an_arena_error():
    with pytest.raises(ArenaError) as e:
        from_dict({"map": GOOD, "start": ["a", 0]})
    one_line_error(e, "start")


def test_arena_name_appears_in_errors():
    with pytest.raises(ArenaError) as e:
        from_dict({"name": "castle", "map": GOOD, "truth": {"risk": layer_with(-1)}})
    one_line_error(e, "castle", "row 1", "column 1")


# ===================================================================== load
def test_load_missing_file(tmp_path):
    path = tmp_path / "nowhere.txt"
    with pytest.raises(ArenaError) as e:
        load(path)
    one_line_error(e, "nowhere.txt", "not found")


def test_load_invalid_json_reports_line_and_column(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text('{\n  "map": ["S.F"],\n  "name": \n}\n')
    with pytest.raises(ArenaError) as e:
        load(path)
    one_line_error(e, "broken.json", "line 4", "column 1")


def test_load_unsupported_suffix(tmp_path):
    path = tmp_path / "arena.yaml"
    path.write_text("S.F\n")
    with pytest.raises(ArenaError) as e:
        load(path)
    one_line_error(e, "arena.yaml", ".txt", ".json")


def test_load_txt(tmp_path):
    path = tmp_path / "small.txt"
    path.write_text(RICH_MAP)
    spec = load(path)
    assert spec.name == "small"
    same_arena(spec, parse_ascii(RICH_MAP, name="small"))


def test_load_txt_reports_map_errors(tmp_path):
    path = tmp_path / "bad.txt"
    path.write_text("S.F\n.!.\n")
    with pytest.raises(ArenaError) as e:
        load(str(path))
    one_line_error(e, "row 1", "column 1", "'!'")


def test_load_json(tmp_path):
    spec = rich_spec()
    path = tmp_path / "rich.json"
    path.write_text(dumps(spec))
    same_arena(spec, load(path))


def test_load_json_without_name_uses_file_stem(tmp_path):
    path = tmp_path / "stemmed.json"
    path.write_text(json.dumps({"map": GOOD}))
    assert load(path).name == "stemmed"


def test_load_json_validation_error_names_field(tmp_path):
    path = tmp_path / "neg.json"
    path.write_text(json.dumps({"map": GOOD, "belief": {"fear": layer_with(-3)}}))
    with pytest.raises(ArenaError) as e:
        load(path)
    one_line_error(e, "belief.fear")


# =============================================================== transforms
def transform_spec() -> ArenaSpec:
    """An asymmetric, non-square arena with layers, fog and cell scripts."""
    spec = parse_ascii("#....\n.>.~.\n..#?F\n.r..x\n", name="t")
    fear = np.arange(20, dtype=float).reshape(4, 5) / 20
    return spec.copy(belief={"fear": fear},
                     perturbations=[{"type": "jitter", "cells": [[0, 1], [3, 3]], "amplitude": 0.1},
                                    {"type": "threat_cue", "magnitude": 1.0, "cell": [1, 3], "radius": 1}])


@pytest.mark.parametrize("op", [mirror, flip, transpose], ids=["mirror", "flip", "transpose"])
def test_transform_twice_is_identity(op):
    spec = transform_spec()
    twice = op(op(spec))
    same_arena(spec, twice.copy(name=spec.name))


def test_mirror_once_moves_cells():
    spec = transform_spec()
    m = mirror(spec)
    np.testing.assert_array_equal(m.kinds, spec.kinds[:, ::-1])
    assert m.start == (1, 3)
    assert sorted(m.goals) == sorted((r, 4 - c) for r, c in spec.goals)
    np.testing.assert_array_equal(m.fog, spec.fog[:, ::-1])
    np.testing.assert_array_equal(m.belief["fear"], spec.belief["fear"][:, ::-1])
    np.testing.assert_array_equal(m.truth["friction"], spec.truth["friction"][:, ::-1])
    assert m.perturbations[0]["cells"] == [[0, 3], [3, 1]]
    assert m.perturbations[1]["cell"] == [1, 1]
    assert spec.perturbations[0]["cells"] == [[0, 1], [3, 3]]  # the original is untouched


@pytest.mark.parametrize("before, after", [(E, W), (W, E), (N, N), (S, S), (NE, NW), (SW, SE)])
def test_mirror_maps_heading(before, after):
    spec = transform_spec().copy(start_heading=before)
    assert mirror(spec).start_heading == after


@pytest.mark.parametrize("before, after", [(N, S), (E, E), (NE, SE)])
def test_flip_maps_heading(before, after):
    spec = transform_spec().copy(start_heading=before)
    assert flip(spec).start_heading == after


@pytest.mark.parametrize("before, after", [(N, W), (E, S), (S, E), (W, N), (NE, SW)])
def test_transpose_maps_heading(before, after):
    spec = transform_spec().copy(start_heading=before)
    assert transpose(spec).start_heading == after


def test_transpose_once_swaps_axes():
    spec = transform_spec()
    t = transpose(spec)
    assert t.shape == (5, 4)
    np.testing.assert_array_equal(t.kinds, spec.kinds.T)
    assert t.start == (1, 1)
    assert sorted(t.goals) == sorted((c, r) for r, c in spec.goals)


def test_embed_places_arena_at_offset_and_fills_with_rock():
    spec = transform_spec()
    out = embed(spec, (9, 12), (3, 5))
    assert out.shape == (9, 12)
    np.testing.assert_array_equal(out.kinds[3:7, 5:10], spec.kinds)
    outside = np.ones((9, 12), dtype=bool)
    outside[3:7, 5:10] = False
    assert (out.kinds[outside] == KINDS["rock"]).all()
    assert out.start == (spec.start[0] + 3, spec.start[1] + 5)
    assert out.start_heading == spec.start_heading
    assert sorted(out.goals) == sorted((r + 3, c + 5) for r, c in spec.goals)
    np.testing.assert_array_equal(out.fog[3:7, 5:10], spec.fog)
    assert not out.fog[outside].any()
    for key in spec.truth:
        np.testing.assert_array_equal(out.truth[key][3:7, 5:10], spec.truth[key])
    assert (out.truth["friction"][outside] == 1.0).all()
    assert (out.truth["energy"][outside] == 1.0).all()
    assert (out.truth["risk"][outside] == 0.0).all()
    np.testing.assert_array_equal(out.belief["fear"][3:7, 5:10], spec.belief["fear"])
    assert (out.belief["fear"][outside] == 0.0).all()
    assert out.perturbations[0]["cells"] == [[3, 6], [6, 8]]
    assert out.perturbations[1]["cell"] == [4, 8]


def test_embed_at_origin_with_same_shape_is_identity():
    spec = transform_spec()
    same_arena(spec, embed(spec, spec.shape, (0, 0)).copy(name=spec.name))


@pytest.mark.parametrize("shape, offset", [((3, 5), (0, 0)), ((4, 4), (0, 0)), ((10, 10), (7, 0)), ((10, 10), (-1, 0))])
def test_embed_refuses_what_does_not_fit(shape, offset):
    with pytest.raises(ValueError) as e:
        embed(transform_spec(), shape, offset)
    assert "\n" not in str(e.value) and "embed" in str(e.value)
