"""A* is optimal, honours connectivity and tie-break policies, and exposes near-ties."""
import math

import numpy as np
import pytest

from embodied.arena import KINDS, ArenaSpec
from embodied.episode import distance_map
from embodied.planning import GridPlanner, LocalPlanner, plan_cost


def random_costs(seed, shape=(10, 10), rock=0.2):
    rng = np.random.default_rng(seed)
    cost = np.where(rng.random(shape) < rock, np.inf, 2.0)
    cost[0, 0] = cost[-1, -1] = 2.0
    return cost


@pytest.mark.parametrize("seed", range(20))
def test_astar_length_matches_bfs(seed):
    cost = random_costs(seed)
    kinds = np.where(np.isinf(cost), KINDS["rock"], KINDS["free"])
    spec = ArenaSpec("r", kinds, (0, 0), [(9, 9)])
    bfs = distance_map(spec)[0, 0]
    plan = GridPlanner((10, 10), [(9, 9)]).plan(cost, (0, 0))
    if math.isinf(bfs):
        assert plan is None
    else:
        assert plan.cost == pytest.approx(2.0 * bfs)
        assert plan.cells[0] == (0, 0) and plan.cells[-1] == (9, 9)
        assert plan_cost(plan.cells, cost) == pytest.approx(plan.cost)


def test_eight_connectivity_uses_diagonals():
    cost = np.full((5, 5), 1.0)
    p4 = GridPlanner((5, 5), [(4, 4)], 4).plan(cost, (0, 0))
    p8 = GridPlanner((5, 5), [(4, 4)], 8).plan(cost, (0, 0))
    assert p4.cost == pytest.approx(8.0)
    assert p8.cost == pytest.approx(4 * math.sqrt(2))


def test_heading_tie_break_prefers_straight_paths():
    cost = np.full((6, 6), 2.0)
    plan = GridPlanner((6, 6), [(0, 5)], tie_break="heading").plan(cost, (5, 0), heading=0)
    dirs = plan.directions()
    turns = sum(a != b for a, b in zip(dirs, dirs[1:]))
    assert turns == 1 and dirs[0] == 0, "north first (the heading), then one turn east"


def test_canonical_tie_break_ignores_insertion_order():
    cost = np.full((6, 6), 2.0)
    a = GridPlanner((6, 6), [(0, 5)], tie_break="canonical")
    b = GridPlanner((6, 6), [(0, 5)], tie_break="canonical")
    b.dirs = tuple(reversed(b.dirs))
    assert a.plan(cost, (5, 0)).cells == b.plan(cost, (5, 0)).cells


def test_alternatives_show_near_ties():
    cost = np.full((5, 5), 2.0)
    cost[1, 2] = np.inf           # a blocker between S and F
    alts = GridPlanner((5, 5), [(0, 2)]).alternatives(cost, (2, 2), heading=0)
    firsts = {p.first for p in alts}
    assert (2, 1) in firsts and (2, 3) in firsts
    left = next(p for p in alts if p.first == (2, 1))
    right = next(p for p in alts if p.first == (2, 3))
    assert left.cost == pytest.approx(right.cost), "the two routes round the blocker tie"
    assert alts == sorted(alts, key=lambda p: p.cost)


def test_unreachable_goal_gives_none():
    cost = np.full((3, 3), 2.0)
    cost[1, :] = np.inf
    assert GridPlanner((3, 3), [(0, 0)]).plan(cost, (2, 2)) is None
    assert GridPlanner((3, 3), [(0, 0)]).alternatives(cost, (2, 2)) == []


def test_turn_cost_counts_heading_changes():
    cost = np.full((4, 4), 2.0)
    planner = GridPlanner((4, 4), [(0, 3)])
    planner.turn_cost = 0.5
    plan = planner.plan(cost, (3, 0), heading=0)
    assert plan.cost == pytest.approx(6 * 2.0 + 0.5 * 2)   # one 90-degree turn = two 45-degree steps
    assert plan_cost(plan.cells, cost, 0.5, 0) == pytest.approx(plan.cost)


def test_local_planner_sees_only_its_window():
    cost = np.full((7, 7), 2.0)
    cost[0:6, 3] = np.inf            # a wall the radius-1 view cannot see around
    local = LocalPlanner((7, 7), [(0, 6)], radius=1)
    alts = local.alternatives(cost, (3, 1))
    assert alts and all(max(abs(c[0] - 3), abs(c[1] - 1)) <= 1 for p in alts for c in p.cells)
    with pytest.raises(ValueError, match="radius"):
        LocalPlanner((7, 7), [(0, 6)], radius=0)


def test_bad_tie_break_is_refused():
    with pytest.raises(ValueError, match="tie_break"):
        GridPlanner((3, 3), [(0, 0)], tie_break="random")
