"""Developer probe: run scenarios naive and governed over a few seeds; print who fired."""
import sys
from embodied.episode import run_episode
from embodied.governor import Governor
from embodied.scenarios import SCENARIOS, build, variant_for_seed

names = sys.argv[1:] or list(SCENARIOS)
for name in names:
    beh = SCENARIOS[name].behaviour
    for gov in (False, True):
        fired_own, others, regrets, reached = 0, {}, [], 0
        for seed in range(5):
            spec, cfg = build(name, variant_for_seed(seed))
            ep = run_episode(spec, cfg, Governor.default() if gov else None, seed)
            d = ep.summary["detectors"]
            if beh and d[beh]["fired"]:
                fired_own += 1
            for k, v in d.items():
                if v["fired"] and k != beh:
                    others[k] = others.get(k, 0) + 1
            regrets.append(ep.summary["regret"])
            reached += ep.summary["reached_goal"]
        print(f"{name:24s} gov={int(gov)} own={fired_own}/5 reached={reached}/5 regret={[round(r,3) for r in regrets]} others={others}")
