"""Each escape lever, alone, changes what it should; the three overrides cut commitments short;
the paper's perseveration counterexample."""
import numpy as np
import pytest

from embodied.agent import Agent, AgentConfig
from embodied.arena import parse_ascii
from embodied.episode import run_episode
from embodied.governor import LEVERS, Candidate, Context, Governor
from embodied.governor.calibration import FrontierTieBreak
from embodied.governor.commitment import Commitment
from embodied.planning import Plan
from embodied.scenarios import build

#: (lever, scenario) pairs where the lever on its own ends the scenario's behaviour.
CURES = [
    ("commitment", "flip_flop"), ("commitment", "corridor_thrashing"),
    ("heading_change_cost", "tie_break_thrash"), ("heading_change_cost", "optimality_compulsion"),
    ("improvement_budget", "flip_flop"), ("cost_ema", "plan_churn"),
    ("tabu_undo", "perseveration"), ("reversal_cost", "perseveration"), ("visit_penalty", "perseveration"),
    ("margin_to_stay_idle", "paralysis"), ("minimum_step", "paralysis"), ("anti_idle_tax", "paralysis"),
    ("pause_budget", "hypervigilance"), ("lure_calibration", "futile_search"), ("progress_quota", "futile_search"),
    ("fusion", "belief_incoherence"), ("veto_zones", "belief_incoherence"),
    ("region_identification", "metric_mismatch"), ("weight_ema", "policy_oscillation"),
    ("observation_memory", "myopic_ping_pong"), ("information_gain_bonus", "exploration_paralysis"),
    ("extinction", "phobia"),
    ("heading_change_cost", "flip_flop"), ("commitment", "plan_churn"), ("heading_change_cost", "plan_churn"),
    ("anti_idle_tax", "hypervigilance"), ("commitment", "tie_break_thrash"),
    ("heading_change_cost", "corridor_thrashing"), ("commitment", "policy_oscillation"),
    ("tabu_undo", "myopic_ping_pong"), ("minimum_step", "exploration_paralysis"),
]


def episode(name, levers=None, seed=0):
    spec, cfg = build(name)
    gov = None if levers is None else Governor([LEVERS[n]() for n in levers])
    return run_episode(spec, cfg, gov, seed, oracle=False)


@pytest.mark.parametrize("lever,scenario", CURES)
def test_lever_alone_cures(lever, scenario):
    assert episode(scenario).summary["detectors"][scenario]["fired"]
    ep = episode(scenario, [lever])
    assert not ep.summary["detectors"][scenario]["fired"], f"{lever} alone did not end {scenario}"
    assert ep.summary["reached_goal"]
    assert any(r["reasons"] for r in ep.records) or lever in ("heading_change_cost", "cost_ema", "weight_ema",
                                                                  "observation_memory", "information_gain_bonus",
                                                                  "reversal_cost", "visit_penalty"), \
        "levers that change a decision log why"


@pytest.mark.parametrize("scenario", sorted({s for _, s in CURES}))
def test_a_governor_without_levers_cures_nothing(scenario):
    """The cure comes from the levers, not from having a governor at all."""
    spec, cfg = build(scenario)
    ep = run_episode(spec, cfg, Governor([]), 0, oracle=False)
    assert ep.summary["detectors"][scenario]["fired"]


def test_hysteresis_band_gives_two_levels_and_fewer_flips():
    from embodied.governor.smoothing import HysteresisBand
    naive = episode("policy_oscillation")
    spec, cfg = build("policy_oscillation")
    ep = run_episode(spec, cfg, Governor([HysteresisBand(theta_minus=0.2)]), 0, oracle=False)
    extra = {round(r["risk_weight"] - 4.0, 6) for r in ep.records}
    assert all(x == 0.0 or x >= 2.0 for x in extra)
    assert ep.summary["extra"]["route_alternations"] < naive.summary["extra"]["route_alternations"]


def test_canonical_tie_break_straightens_an_insertion_order_planner():
    spec, _ = build("clean_open")
    cfg = AgentConfig(tie_break="insertion")
    plain = run_episode(spec, cfg, None, 0, oracle=False)
    canon = run_episode(spec, cfg, Governor([LEVERS["canonical_tie_break"]()]), 0, oracle=False)
    assert canon.summary["extra"]["turns"] <= plain.summary["extra"]["turns"]
    assert canon.summary["extra"]["turns"] <= 1


def test_frontier_tie_break_prefers_the_revealing_step():
    spec = parse_ascii("?????\n?????\n..^..\n.....\n..F..", "fog")
    agent = Agent(spec, AgentConfig(sensing_radius=1), None, np.random.default_rng(0))
    up = Candidate(Plan(((2, 2), (1, 2)), 10.0), 10.0)
    down = Candidate(Plan(((2, 2), (3, 2)), 10.0), 10.0)
    ctx = Context(tick=0, pos=(2, 2), heading=0, goal_dist=2, candidates=[down, up], incumbent=None,
                  proposal=None, new_cells=[], stationary=0, last_move=None, near_tie=True, agent=agent)
    FrontierTieBreak().shape(ctx)
    assert ctx.best() is up


def test_every_lever_is_registered_with_named_parameters():
    assert len(LEVERS) >= 22
    gov = Governor.default()
    cfg = gov.config()
    assert set(cfg) == set(LEVERS)
    assert cfg["commitment"]["commit_steps"] == 3 and cfg["commitment"]["beta"] > 1
    assert Governor.from_config(cfg).config() == cfg
    with pytest.raises(ValueError, match="unknown lever"):
        Governor.from_config({"no_such": {}})
    with pytest.raises(ValueError, match="commitment.beta"):
        Governor.from_config({"commitment": {"beta": "big"}})


# ------------------------------------------------------------------ overrides
OPEN = "\n".join(["F.........", "..........", "..........", "..........", ">........."])


def committed_agent(commitment, text=OPEN, cfg=None):
    spec = parse_ascii(text, "t")
    agent = Agent(spec, cfg or AgentConfig(replan_every_tick=True), Governor([commitment]), np.random.default_rng(0))
    new, _ = agent.beliefs.observe(agent.pos, 0)
    first = agent.decide(0, new, 4.0)
    return agent, first


def test_override_safety_breach():
    for cap, expect in ((0.8, True), (100.0, False)):
        agent, first = committed_agent(Commitment(risk_cap=cap, beta=1e9))
        nxt = first.ctx.proposal.plan.cells[1]
        agent.beliefs.risk[nxt] = 5.0
        agent.beliefs.touch()
        d = agent.decide(1, [], 4.0)
        breached = any("safety breach" in r for r in d.ctx.reasons)
        assert breached is expect
        assert (d.ctx.proposal.plan.cells[1] != nxt) is expect


def test_override_large_gain():
    for beta, expect in ((3.0, True), (1e9, False)):
        agent, first = committed_agent(Commitment(beta=beta))
        inc_first = first.ctx.proposal.plan.cells[1]
        # Make the other first step's route far cheaper than the committed one.
        other = [(3, 0), (2, 0), (1, 0), (0, 0)] if inc_first != (3, 0) else [(4, 1), (4, 2), (4, 3)]
        for c in other:
            agent.beliefs.energy[c] = 0.0
        agent.beliefs.energy[inc_first] = 50.0
        agent.beliefs.touch()
        d = agent.decide(1, [], 4.0)
        assert any("large gain" in r for r in d.ctx.reasons) is expect


def test_override_novel_observation():
    text = "\n".join(["..........", ">...?....F"])
    spec = parse_ascii(text, "fog")
    agent = Agent(spec, AgentConfig(sensing_radius=2), Governor([Commitment(lookahead=1)]), np.random.default_rng(0))
    spec.kinds[1, 4] = 1                     # the fogged cell is really a rock
    ep_reasons = []
    new, _ = agent.beliefs.observe(agent.pos, 0)
    for t in range(6):
        d = agent.decide(t, new, 8.0)
        ep_reasons += d.ctx.reasons
        # A kinematic move straight along the plan, so the reveal comes mid-commitment.
        nxt = d.ctx.proposal.plan.cells[1]
        agent.after_step(d, nxt, d.direction, True, 1.0)
        new, _ = agent.beliefs.observe(agent.pos, t + 1)
        if any("novel observation" in r for r in d.ctx.reasons):
            break
    assert any("novel observation" in r for r in ep_reasons)


# ------------------------------------------------------ the paper's counterexample
POCKET = "\n".join(["...F", "#>.#", "...."])


def pocket_agent(levers):
    spec = parse_ascii(POCKET, "pocket")
    fear = np.ones(spec.shape)
    a, b = (1, 1), (1, 2)
    fear[a], fear[b] = 0.1, 0.3                   # A = 0.1, its neighbours {B = 0.3, 0.9, 0.9}
    fear[0, 1] = fear[2, 1] = 0.9
    fear[0, 2] = fear[2, 2] = 0.4                 # B's other neighbours {0.4, 0.4}
    fear[0, 3] = 0.0
    spec = spec.copy(belief={"fear": fear})
    return run_episode(spec, AgentConfig(policy="greedy_fear", max_ticks=30),
                       Governor([LEVERS[n]() for n in levers]) if levers else None, 0, oracle=False)


def test_perseveration_counterexample_two_cycle():
    ep = pocket_agent(None)
    cells = [tuple(r["pos"]) for r in ep.records if r["moved"]]    # the cell each move leaves
    assert cells[:6] == [(1, 1), (1, 2)] * 3, "A, B, A, B: the deterministic two-state orbit"
    assert not ep.summary["reached_goal"]
    assert ep.summary["detectors"]["perseveration"]["fired"]
    assert ep.summary["detectors"]["perseveration"]["events"][0]["period"] == 2


def test_one_step_tabu_breaks_the_cycle():
    ep = pocket_agent(["tabu_undo"])
    assert ep.summary["reached_goal"]
    assert not ep.summary["detectors"]["perseveration"]["fired"]
    cells = [tuple(r["pos"]) for r in ep.records if r["moved"]]
    assert cells[:3] == [(1, 1), (1, 2), (0, 2)], "from B the tabu forbids A, so it takes a 0.4 neighbour"
