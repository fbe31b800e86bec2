"""The evaluation's headline numbers as a benchmark: ``python -m benchmarks.bench_evaluation``.

Runs a small evaluation (hrl_lab's rocker switch, modest settings) — or, with ``--from DIR``,
reads a finished ``python -m executive.evaluate --out DIR`` — and prints the numbers
BENCHMARKS.md records: examples to converge, first-try and within-two success, open-loop
success, and the active-vs-random label ratio.
"""
from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["run", "summarise_dir", "to_markdown", "SMALL_ARGS"]

SMALL_ARGS = ["--world", "hrl_lab", "--image-size", "320x240", "--candidates", "600",
              "--runtime-candidates", "300", "--trials", "5", "--heldout", "1x20",
              "--adapt-trials", "10", "--no-pictures"]


def summarise_dir(path: str | Path) -> dict:
    """The summary of a finished evaluation folder."""
    from executive.evaluation.report import load_results
    from executive.evaluation.tables import summarise
    return summarise(load_results(path))


def run(args: list[str] | None = None, out: str | Path | None = None) -> dict:
    """Run ``python -m executive.evaluate`` with ``args`` (default :data:`SMALL_ARGS`) into
    ``out`` (a temporary folder by default); its summary plus the wall time and command."""
    from executive.evaluate import main
    args = list(SMALL_ARGS if args is None else args)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(out) if out is not None else Path(tmp)
        t0 = time.perf_counter()
        code = main([*args, "--out", str(folder)])
        wall = time.perf_counter() - t0
        if code != 0:
            raise RuntimeError(f"evaluation exited with {code}")
        summary = summarise_dir(folder)
    return summary | {"wall_s": wall,
                      "command": "python -m executive.evaluate " + " ".join(args)}


def _pct(k, n) -> str:
    return f"{k}/{n} = {100.0 * k / n:.1f} %" if n else "–"


def to_markdown(s: dict) -> str:
    """The headline table, paper beside ours."""
    m = s["methods"]
    act = m.get("active", {"trials": 0, "first_try": 0, "within_two": 0})
    rows = [("examples to converge, median (skills)",
             f"{s['median_examples']} ({s['skills']} skills)", "77 (12 skills)", "≤ 40"),
            ("examples to converge, max", f"{s['max_examples']}", "145", ""),
            ("first-try success", _pct(act["first_try"], act["trials"]), "100/110 = 90.9 %",
             "≥ 98 %"),
            ("success within two tries", _pct(act["within_two"], act["trials"]),
             "110/110 = 100 %", "100 %")]
    for name in ("open loop (hint)", "open loop (tour)", "random", "closest"):
        if name in m:
            rows.append((f"{name}: first-try success", _pct(m[name]["first_try"],
                                                            m[name]["trials"]),
                         "rarely works" if name.startswith("open loop") else "–", ""))
    ratio = s.get("label_ratio_median")
    rows.append(("random / active labels for equal held-out accuracy (median)",
                 "–" if ratio is None else f"{ratio:.2f} (per skill: "
                 f"{', '.join(f'{r:.2f}' for r in s['label_ratios'])})", "–", "> 1"))
    for a in s.get("adaptation", []):
        rows.append((f"adaptation {a['home']}/{a['device']}: trials to ≥ 90 % first-try",
                     f"learning {a['learning']}, no learning {a['no_learning']} "
                     f"(of {a['trials']})", "–", ""))
    if s.get("not_evaluated"):
        rows.append(("devices not evaluated", ", ".join(f["device"] for f in
                                                         s["not_evaluated"]), "", ""))
    if s.get("wall_s"):
        rows.append(("wall time", f"{s['wall_s']:.0f} s", "", ""))
    lines = ["| metric | this run | paper | target |", "|---|---|---|---|"]
    lines += [f"| {a} | {b} | {c} | {d} |" for a, b, c, d in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_evaluation",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--from", dest="source", default=None, metavar="DIR",
                   help="summarise a finished evaluation instead of running one")
    a = p.parse_args(argv)
    summary = summarise_dir(a.source) if a.source else run()
    print(to_markdown(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
