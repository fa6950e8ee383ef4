"""Developer aid: print a scenario's trace compactly.

usage: trace_dump.py NAME [gov 0|1] [seed] [variant] [ticks] [grid|mujoco]
"""
import sys
from embodied.episode import run_episode
from embodied.governor import Governor
from embodied.scenarios import build

if len(sys.argv) < 2 or sys.argv[1].startswith("-"):
    print(__doc__.strip(), file=sys.stderr)
    sys.exit(2)
name = sys.argv[1]
gov = len(sys.argv) > 2 and sys.argv[2] == "1"
seed = int(sys.argv[3]) if len(sys.argv) > 3 else 0
variant = sys.argv[4] if len(sys.argv) > 4 else "identity"
spec, cfg = build(name, variant)
physics = sys.argv[6] if len(sys.argv) > 6 else "grid"
ep = run_episode(spec, cfg, Governor.default() if gov else None, seed, physics=physics)
for r in ep.records[:int(sys.argv[5]) if len(sys.argv) > 5 else 60]:
    plans = " ".join(f"{p['first']}:{p['score']}" for p in r["plans"])
    print(r["t"], r["pos"], r["heading"], r["action"], "first", r["first"], "tie", int(r["near_tie"]), "|", plans,
          "| L", r["local_first"], "G", r["global_first"], r["idle_reason"] or "", r["idle_score"], r["act_score"],
          "w", r["risk_weight"], "d", r["dist"], r["reasons"])
s = ep.summary
print({k: s[k] for k in ("reached_goal", "ticks", "true_cost", "regret")}, s["oracle"])
print(s["metrics"], s["rho"])
print({k: v["events"][:2] for k, v in s["detectors"].items() if v["fired"]})
