"""The demo's priors table, from two evaluations' results folders."""
import json

from executive.demo import priors_table


def _result(folder, device, totals, firsts):
    pair = list(totals)
    trials = [{"skill": s, "success": ok, "tries": 1 if ok else 3}
              for s in pair for ok in firsts[s]]
    data = {"home": "h", "device": device, "pair": pair,
            "table1": {s: {"total": totals[s]} for s in pair}, "trials": {"active": trials}}
    (folder / "results").mkdir(parents=True, exist_ok=True)
    (folder / "results" / f"h__{device}.json").write_text(json.dumps(data))


def test_priors_table_puts_scratch_and_borrowed_side_by_side(tmp_path):
    """One row per skill: labels from scratch, with priors, first-try with priors; a median."""
    scratch, borrowed = tmp_path / "a", tmp_path / "b"
    _result(scratch, "sw", {"up": 30, "down": 20}, {"up": [True], "down": [True]})
    _result(borrowed, "sw", {"up": 12, "down": 8}, {"up": [True, False], "down": [True, True]})
    _result(borrowed, "only_here", {"up": 5}, {"up": [True]})       # no scratch run: left out
    lines = priors_table(scratch, borrowed)
    assert lines[2] == "| sw | up | 30 | 12 | 1/2 |"
    assert lines[3] == "| sw | down | 20 | 8 | 2/2 |"
    assert lines[-1] == "| **median** | | 25.0 | 10.0 | |" and len(lines) == 5
