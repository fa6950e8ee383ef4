"""A fast taxonomy table (two seeds: two variants) holds on every row, and the table does
not depend on the number of worker processes."""
import json
import subprocess
import sys
from pathlib import Path

from embodied.taxonomy import format_table, run_all, table

ROOT = Path(__file__).resolve().parents[1]
CHECKER = ROOT.parent / "shared" / "tools" / "check_taxonomy.py"


def test_two_seed_table_holds_every_row(tmp_path):
    t = table(run_all(2), 2)
    bad = [r["behaviour"] for r in t["rows"] if not r["holds"]]
    assert bad == []
    assert len(t["rows"]) == 15
    for r in t["rows"]:
        assert r["naive_fire_rate"] >= 0.9 and r["clean_fire_rate"] <= 0.05
        assert r["evidence_improvement"] >= 0.5 and r["regret_governed"] <= 0.05
    text = format_table(t)
    assert "rows holding: 15/15" in text
    if CHECKER.exists():
        path = tmp_path / "t.json"
        path.write_text(json.dumps(t))
        out = subprocess.run([sys.executable, str(CHECKER), str(path), "2"], capture_output=True, text=True)
        assert out.returncode == 0, out.stdout


def test_workers_do_not_change_results():
    serial = run_all(1, workers=1)
    pooled = run_all(1, workers=2)
    key = lambda r: json.dumps(r, sort_keys=True)
    assert [key(r) for r in serial] == [key(r) for r in pooled]
