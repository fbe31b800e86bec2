"""A seed sweep: the evaluation repeated per seed, aggregated — one seed is one sample.

``evaluate --seeds 0..4`` runs the whole evaluation once per seed (each into ``OUT/seed-S``, a
report of its own) and writes ``OUT/sweep.md`` and ``OUT/sweep.json``: per seed the examples to
converge (median and max over skills), first-try and within-two success of the active learner;
across seeds the median, the interquartile range and the min–max of each.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from homeskills.errors import ConfigError

__all__ = ["parse_seeds", "seed_row", "aggregate", "across_seeds_table", "sweep_markdown",
           "write_sweep", "METRICS"]

METRICS = (
    ("median_examples", "examples to converge, median over skills"),
    ("max_examples", "examples to converge, max over skills"),
    ("first_try", "first-try success (active)"),
    ("within_two", "success within two tries (active)"),
)


def parse_seeds(text: str) -> list[int]:
    """``'0..4'`` (inclusive) or ``'0,1,2'`` (or a mix: ``'0..2,7'``) → the seeds, in order,
    without repeats; ConfigError on anything else."""
    seeds: list[int] = []
    for part in str(text).split(","):
        part = part.strip()
        try:
            if ".." in part:
                lo, hi = (int(v) for v in part.split(".."))
                if hi < lo:
                    raise ValueError
                seeds += range(lo, hi + 1)
            else:
                seeds.append(int(part))
        except ValueError:
            raise ConfigError(f"--seeds expects A..B or a comma-separated list such as "
                              f"0..4 or 0,1,2; '{part}' is neither") from None
    unique = list(dict.fromkeys(seeds))
    if any(s < 0 for s in unique):
        raise ConfigError("--seeds: seeds are non-negative integers")
    return unique


def seed_row(seed: int, summary: dict) -> dict:
    """One seed's numbers from its evaluation summary (``tables.summarise``)."""
    active = summary.get("methods", {}).get("active", {})
    trials = active.get("trials", 0)
    return {"seed": seed, "skills": summary.get("skills", 0),
            "median_examples": summary.get("median_examples"),
            "max_examples": summary.get("max_examples"),
            "all_converged": summary.get("all_converged"),
            "trials": trials,
            "first_try": active.get("first_try", 0) / trials if trials else None,
            "within_two": active.get("within_two", 0) / trials if trials else None,
            "not_evaluated": len(summary.get("not_evaluated", []))}


def aggregate(rows: list[dict]) -> dict[str, dict]:
    """Per metric across seeds: ``n``, ``median``, ``q1``/``q3`` (interquartile range), ``min``
    and ``max``; seeds without a value for a metric are left out of it."""
    stats = {}
    for key, _ in METRICS:
        values = np.array([r[key] for r in rows if r.get(key) is not None], dtype=float)
        if values.size == 0:
            stats[key] = {"n": 0}
            continue
        q1, median, q3 = np.percentile(values, [25, 50, 75])
        stats[key] = {"n": int(values.size), "median": float(median), "q1": float(q1),
                      "q3": float(q3), "min": float(values.min()), "max": float(values.max())}
    return stats


def _fmt(key: str, value: float | None) -> str:
    if value is None:
        return "–"
    return f"{100 * value:.1f} %" if key in ("first_try", "within_two") else f"{value:g}"


def across_seeds_table(stats: dict[str, dict]) -> list[str]:
    """The median / IQR / min–max table as markdown lines."""
    lines = ["| metric | median | IQR (q1–q3) | min–max | seeds |", "|---|---|---|---|---|"]
    for key, label in METRICS:
        s = stats[key]
        if not s["n"]:
            lines.append(f"| {label} | – | – | – | 0 |")
            continue
        lines.append(f"| {label} | {_fmt(key, s['median'])} | {_fmt(key, s['q1'])} – "
                     f"{_fmt(key, s['q3'])} | {_fmt(key, s['min'])} – {_fmt(key, s['max'])} | "
                     f"{s['n']} |")
    return lines


def sweep_markdown(rows: list[dict], stats: dict[str, dict], *, command: str = "") -> str:
    """The sweep as markdown: the across-seed table, then one row per seed."""
    lines = [f"# Seed sweep over {len(rows)} seeds", ""]
    if command:
        lines += [f"Command: `{command}`", ""]
    lines += across_seeds_table(stats)
    lines += ["", "| seed | skills | examples median | examples max | all converged | trials | "
              "first try | within two | not evaluated |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['seed']} | {r['skills']} | {_fmt('n', r['median_examples'])} | "
                     f"{_fmt('n', r['max_examples'])} | {'yes' if r['all_converged'] else 'no'} | "
                     f"{r['trials']} | {_fmt('first_try', r['first_try'])} | "
                     f"{_fmt('within_two', r['within_two'])} | {r['not_evaluated']} |")
    return "\n".join(lines) + "\n"


def write_sweep(out: str | Path, rows: list[dict], *, command: str = "") -> Path:
    """Write ``out/sweep.md`` and ``out/sweep.json``; returns the markdown's path."""
    out = Path(out)
    stats = aggregate(rows)
    (out / "sweep.json").write_text(json.dumps({"command": command, "seeds": rows,
                                                "across_seeds": stats}, indent=1))
    path = out / "sweep.md"
    path.write_text(sweep_markdown(rows, stats, command=command))
    return path
