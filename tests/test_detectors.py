"""Each detector fires on its behaviour's scenario with the governor off, stays quiet
with it on, and stays quiet on every clean control; variants give the same answer."""
import pytest

from embodied.detectors import BEHAVIOURS, DITHERING, DetectorBank
from embodied.episode import run_episode
from embodied.governor import Governor
from embodied.scenarios import BEHAVIOUR_SCENARIOS, CLEAN_CONTROLS, VARIANTS, build

SCENARIOS = [s.name for s in BEHAVIOUR_SCENARIOS]


def fired(name, variant="identity", governed=False, seed=0, oracle=False):
    spec, cfg = build(name, variant)
    ep = run_episode(spec, cfg, Governor.default() if governed else None, seed, oracle=oracle)
    return {k for k, v in ep.summary["detectors"].items() if v["fired"]}, ep


def test_one_scenario_per_behaviour():
    assert sorted(s.behaviour for s in BEHAVIOUR_SCENARIOS) == sorted(BEHAVIOURS)
    assert len(BEHAVIOURS) == 15


@pytest.mark.parametrize("name", SCENARIOS)
def test_fires_naive_quiet_governed(name):
    behaviour = name
    naive, ep = fired(name)
    assert behaviour in naive, f"{behaviour} did not fire on its naive scenario"
    events = ep.summary["detectors"][behaviour]["events"]
    assert events and all(isinstance(e["t"], int) for e in events)
    assert len(events[0]) > 1, "an event carries the numbers that made it fire"
    governed, gep = fired(name, governed=True)
    assert behaviour not in governed, f"{behaviour} still fires with the governor on"
    assert gep.summary["reached_goal"]


@pytest.mark.parametrize("name", SCENARIOS)
@pytest.mark.parametrize("variant", [v for v in VARIANTS if v != "identity"])
def test_variants_give_the_same_answer(name, variant):
    naive, _ = fired(name, variant)
    governed, _ = fired(name, variant, governed=True)
    assert name in naive and name not in governed


@pytest.mark.parametrize("clean", [c.name for c in CLEAN_CONTROLS])
@pytest.mark.parametrize("governed", [False, True])
def test_quiet_on_clean_controls(clean, governed):
    got, ep = fired(clean, governed=governed, seed=3)
    assert got == set(), f"false positives on {clean}: {got}"
    assert ep.summary["reached_goal"]


def test_phobia_is_decisive_not_dithering():
    got, ep = fired("phobia", oracle=True)
    assert "phobia" in got
    assert not got & set(DITHERING)
    assert ep.summary["reached_goal"] and ep.summary["metrics"]["detour_inflation"] > 20


def test_detectors_read_records_only():
    """Feeding a recorded trace to a fresh bank reproduces the episode's reports."""
    _, ep = fired("corridor_thrashing")
    bank = DetectorBank()
    for rec in ep.records:
        bank.update(rec)
    assert bank.report() == ep.summary["detectors"]


def test_thresholds_are_named_parameters():
    bank = DetectorBank({"flip_flop": {"min_change_rate": 1.01}})
    _, ep = fired("flip_flop")
    for rec in ep.records:
        bank.update(rec)
    assert not bank.detectors["flip_flop"].fired, "an impossible threshold must silence the detector"
    assert "min_change_rate" in bank.detectors["flip_flop"].params()


@pytest.mark.parametrize("name", SCENARIOS + [c.name for c in CLEAN_CONTROLS])
def test_bank_triggers_change_no_report(name):
    """The bank skips a detector only while its trigger fails: the same events as the
    detector fed every record on its own."""
    from embodied.detectors import DETECTORS
    for governed in (False, True):
        _, ep = fired(name, "mirror", governed=governed, seed=1)
        for det_name, cls in DETECTORS.items():
            alone = cls()
            for rec in ep.records:
                alone.update(rec)
            assert alone.events == ep.summary["detectors"][det_name]["events"], det_name
