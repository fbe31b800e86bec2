"""Seed sweeps: parsing --seeds, the across-seed statistics, and a tiny sweep end to end."""
from __future__ import annotations

import json

import pytest

from executive.evaluation.reproduce import differences, report_body
from executive.evaluation.sweep import aggregate, parse_seeds, seed_row, sweep_markdown
from homeskills.errors import ConfigError

TINY = ["--world", "hrl_lab", "--image-size", "80x60", "--candidates", "40", "--trials", "1",
        "--tries", "2", "--max-visits", "1", "--heldout", "0x0", "--adapt-trials", "0",
        "--baselines", "none", "--no-pictures"]


def test_seed_lists_and_ranges():
    """'0..4' is inclusive, lists and ranges mix, repeats drop; nonsense is one clear error."""
    assert parse_seeds("0..4") == [0, 1, 2, 3, 4]
    assert parse_seeds("3, 1,1,7..8") == [3, 1, 7, 8]
    for bad in ("4..1", "a", "1..", "-2"):
        with pytest.raises(ConfigError, match="--seeds"):
            parse_seeds(bad)


def test_aggregate_gives_median_iqr_and_range_across_seeds():
    """Five seeds' rows → median, quartiles and min–max per metric; missing values skipped."""
    summaries = [{"skills": 2, "median_examples": m, "max_examples": m + 10,
                  "methods": {"active": {"trials": 4, "first_try": f, "within_two": 4}}}
                 for m, f in ((10, 4), (20, 3), (30, 4), (40, 2), (50, 4))]
    rows = [seed_row(s, summary) for s, summary in enumerate(summaries)]
    rows.append(seed_row(9, {"skills": 0, "methods": {}}))          # nothing evaluated
    stats = aggregate(rows)
    assert stats["median_examples"] == {"n": 5, "median": 30.0, "q1": 20.0, "q3": 40.0,
                                        "min": 10.0, "max": 50.0}
    assert stats["first_try"]["median"] == 1.0 and stats["first_try"]["min"] == 0.5
    assert stats["within_two"]["n"] == 5 and stats["within_two"]["max"] == 1.0
    text = sweep_markdown(rows, stats)
    assert "| examples to converge, median over skills | 30 | 20 – 40 | 10 – 50 | 5 |" in text
    assert "| first-try success (active) | 100.0 % | 75.0 % – 100.0 % | 50.0 % – 100.0 % | 5 |" \
        in text


@pytest.fixture(scope="module")
def tiny_sweep(tmp_path_factory):
    from executive.evaluate import main
    out = tmp_path_factory.mktemp("sweep")
    assert main([*TINY, "--seeds", "0,1", "--out", str(out / "sweep")]) == 0
    assert main([*TINY, "--seed", "1", "--out", str(out / "single")]) == 0
    return out


def test_a_sweep_writes_one_report_per_seed_and_the_table(tiny_sweep):
    """seed-0/ and seed-1/ each hold a report; sweep.json's rows are those reports' numbers."""
    sweep = tiny_sweep / "sweep"
    data = json.loads((sweep / "sweep.json").read_text())
    assert [r["seed"] for r in data["seeds"]] == [0, 1]
    for row in data["seeds"]:
        summary = json.loads((sweep / f"seed-{row['seed']}" / "summary.json").read_text())
        assert row == seed_row(row["seed"], summary)
    assert data["across_seeds"]["median_examples"]["n"] == 2
    assert "| seed | skills |" in (sweep / "sweep.md").read_text()


def test_a_sweeps_seed_equals_a_single_run_with_that_seed(tiny_sweep):
    """The sweep's seed 1 reports exactly what `--seed 1` alone does; seed 0 differs from it
    (the comparison can fail)."""
    sweep = tiny_sweep / "sweep"
    assert differences(sweep / "seed-1", tiny_sweep / "single") == []
    assert differences(sweep / "seed-0", sweep / "seed-1") != []


def test_the_report_comparison_ignores_only_run_specific_lines():
    """Command, wall time and the timing table are left out; everything else is compared."""
    a = "# r\n\nCommand: `x`\n\nSettings: seed 0. Wall time 12 s.\n| t | 1 |\n## Timing (seconds)\n| 9 |"
    b = "# r\n\nCommand: `y`\n\nSettings: seed 0. Wall time 99 s.\n| t | 1 |\n## Timing (seconds)\n| 1 |"
    assert report_body(a) == report_body(b)
    assert report_body(a) != report_body(a.replace("| t | 1 |", "| t | 2 |"))
