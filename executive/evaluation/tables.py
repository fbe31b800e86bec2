"""The numbers of the report: Table 1 (examples to converge), Table 2 (tries), baselines,
learning curves, adaptation — computed from the per-device results."""
from __future__ import annotations

import statistics

from executive.evaluation.config import PAPER

__all__ = ["evaluated", "table1_rows", "tries_histogram", "summarise", "METHOD_ORDER"]

METHOD_ORDER = ("active", "closest", "random", "open loop (tour)", "open loop (hint)")


def evaluated(results: list[dict]) -> list[dict]:
    """The results of devices that could be evaluated (their home tour succeeded)."""
    return [r for r in results if not r.get("error")]


def table1_rows(results: list[dict]) -> list[dict]:
    """One row per (device, skill): positives, negatives, total examples after training."""
    rows = []
    for r in evaluated(results):
        for skill in r["pair"]:
            c = r["table1"][skill]
            rows.append({"home": r["home"], "device": r["device"], "skill": skill, **c,
                         "converged": r["training"]["converged"]})
    return rows


def tries_histogram(runs: list[dict], max_tries: int) -> dict[str, int]:
    """Trials by the try that succeeded ('1', '2', … ``max_tries``; 'later': after a belief
    check found the device in the other state and the tries began again) and 'failed'."""
    hist = {str(k): 0 for k in range(1, max_tries + 1)}
    hist["later"] = hist["failed"] = 0
    for run in runs:
        if not run["success"]:
            hist["failed"] += 1
        else:
            hist[str(run["tries"]) if run["tries"] <= max_tries else "later"] += 1
    return hist


def _method_runs(results: list[dict]) -> dict[str, list[dict]]:
    methods: dict[str, list[dict]] = {}
    for r in evaluated(results):
        for method, runs in r.get("trials", {}).items():
            methods.setdefault(method, []).extend(runs)
    return {m: methods[m] for m in METHOD_ORDER if m in methods} | \
        {m: v for m, v in methods.items() if m not in METHOD_ORDER}


def summarise(results: list[dict]) -> dict:
    """The headline numbers (also what BENCHMARKS.md and the demo print)."""
    failed = [{"home": r["home"], "device": r["device"], "error": r["error"]}
              for r in results if r.get("error")]
    results = evaluated(results)
    rows = table1_rows(results)
    totals = [row["total"] for row in rows]
    methods = _method_runs(results)
    per_method = {}
    for method, runs in methods.items():
        n = len(runs)
        first = sum(r["success"] and r["tries"] == 1 for r in runs)
        two = sum(r["success"] and r["tries"] <= 2 for r in runs)
        ok = sum(r["success"] for r in runs)
        disagree = sum(bool(r["success"]) != bool(r["truly_done"]) for r in runs)
        per_method[method] = {"trials": n, "first_try": first, "within_two": two,
                              "succeeded": ok, "verdict_vs_truth_disagreements": disagree}
    ratios = [c["ratio"]["ratio"] for r in results for c in r.get("curves", {}).values()
              if c.get("ratio") and c["ratio"]["ratio"] is not None]
    adapt = [r["adaptation"] for r in results if r.get("adaptation")]
    finals: dict[str, list[float]] = {}
    for r in results:
        for c in r.get("curves", {}).values():
            for learner in ("active", "random", "closest"):
                if c.get(learner):
                    finals.setdefault(learner, []).append(c[learner][-1][1])
    return {
        "skills": len(rows), "devices": len(results),
        "median_examples": statistics.median(totals) if totals else None,
        "max_examples": max(totals) if totals else None,
        "all_converged": all(r["training"]["converged"] for r in results),
        "methods": per_method,
        "label_ratio_median": statistics.median(ratios) if ratios else None,
        "label_ratios": ratios,
        "final_accuracy_mean": {k: sum(v) / len(v) for k, v in finals.items()},
        "adaptation": [{"device": r["device"], "home": r["home"],
                        "learning": r["adaptation"]["learning"]["recovered_after"],
                        "no_learning": r["adaptation"]["no_learning"]["recovered_after"],
                        "trials": len(r["adaptation"]["learning"]["runs"])}
                       for r in results if r.get("adaptation")] if adapt else [],
        "not_evaluated": failed,
        "paper": PAPER,
    }
