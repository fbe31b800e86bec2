"""The numbers of the report: Table 1 (examples to converge), Table 2 (tries), baselines,
learning curves, adaptation — computed from the per-device results (read as
:class:`~executive.evaluation.results.DeviceResult`)."""
from __future__ import annotations

import statistics

from executive.evaluation.config import PAPER
from executive.evaluation.results import DeviceResult, device_results
from executive.evaluation.trials import TrialResult

__all__ = ["evaluated", "table1_rows", "tries_histogram", "method_runs", "summarise",
           "METHOD_ORDER"]

METHOD_ORDER = ("active", "closest", "random", "open loop (tour)", "open loop (hint)")


def evaluated(results) -> list[DeviceResult]:
    """The results (saved dicts or DeviceResults) of devices that could be evaluated (their
    home tour and practice succeeded), as DeviceResults."""
    return [r for r in device_results(results) if r.evaluated]


def table1_rows(results) -> list[dict]:
    """One row per (device, skill): positives, negatives, total examples after training."""
    rows = []
    for r in evaluated(results):
        for skill in r.pair or ():
            rows.append({"home": r.home, "device": r.device, "skill": skill,
                         **r.table1[skill].to_dict(), "converged": r.converged})
    return rows


def _field(run, key: str):
    return run[key] if isinstance(run, dict) else getattr(run, key)


def tries_histogram(runs, max_tries: int) -> dict[str, int]:
    """Trials (TrialResults or their dicts) by the try that succeeded ('1', '2', …
    ``max_tries``; 'later': after a belief check found the device in the other state and the
    tries began again) and 'failed'."""
    hist = {str(k): 0 for k in range(1, max_tries + 1)}
    hist["later"] = hist["failed"] = 0
    for run in runs:
        tries = _field(run, "tries")
        if not _field(run, "success"):
            hist["failed"] += 1
        else:
            hist[str(tries) if tries <= max_tries else "later"] += 1
    return hist


def method_runs(results) -> dict[str, list[TrialResult]]:
    """Every method's trials over the evaluated devices, in the report's method order."""
    methods: dict[str, list[TrialResult]] = {}
    for r in evaluated(results):
        for method, runs in r.all_trials().items():
            methods.setdefault(method, []).extend(runs)
    return {m: methods[m] for m in METHOD_ORDER if m in methods} | \
        {m: v for m, v in methods.items() if m not in METHOD_ORDER}


def _labels_of(results: list[DeviceResult], method: str) -> int | None:
    """Labels the learner of ``method`` was trained with, over every device that ran it (the
    active learner's Table 1; a baseline learner's own store: one that cannot reset the device
    stops short of the active learner's budget); None for a method that does not learn."""
    total, found = 0, False
    for r in results:
        if method not in r.all_trials():
            continue
        baseline = (r.baselines or {}).get(method)
        table = r.table1 if method == "active" else \
            (baseline.table1 if baseline is not None else None)
        if table:
            total += sum(c.total for c in table.values())
            found = True
    return total if found else None


def summarise(results) -> dict:
    """The headline numbers (also what BENCHMARKS.md and the demo print); ``results``: the
    saved result dicts or DeviceResults."""
    results = device_results(results)
    failed = [{"home": r.home, "device": r.device, "error": r.error}
              for r in results if not r.evaluated]
    results = evaluated(results)
    rows = table1_rows(results)
    totals = [row["total"] for row in rows]
    per_method = {}
    for method, runs in method_runs(results).items():
        n = len(runs)
        first = sum(r.success and r.tries == 1 for r in runs)
        two = sum(r.success and r.tries <= 2 for r in runs)
        ok = sum(r.success for r in runs)
        disagree = sum(bool(r.success) != bool(r.truly_done) for r in runs)
        per_method[method] = {"trials": n, "first_try": first, "within_two": two,
                              "succeeded": ok, "verdict_vs_truth_disagreements": disagree,
                              "labels": _labels_of(results, method)}
    curves = [r.curves for r in results if r.curves is not None]
    ratios = [ratio.ratio for c in curves for s, ratio in c.ratio.items()
              if s in c.curves and ratio.ratio is not None]
    finals: dict[str, list[float]] = {}
    for c in curves:
        for lines in c.curves.values():
            for learner, curve in lines.items():
                if curve:
                    finals.setdefault(learner, []).append(curve[-1][1])
    adapt = [r for r in results if r.adaptation is not None]
    return {
        "skills": len(rows), "devices": len(results),
        "median_examples": statistics.median(totals) if totals else None,
        "max_examples": max(totals) if totals else None,
        "all_converged": all(r.converged for r in results),
        "methods": per_method,
        "label_ratio_median": statistics.median(ratios) if ratios else None,
        "label_ratios": ratios,
        "final_accuracy_mean": {k: sum(v) / len(v) for k, v in finals.items()},
        "adaptation": [{"device": r.device, "home": r.home,
                        "learning": r.adaptation.learning.recovered_after,
                        "no_learning": r.adaptation.no_learning.recovered_after,
                        "trials": len(r.adaptation.learning.runs)} for r in adapt],
        "not_evaluated": failed,
        "paper": PAPER,
    }
