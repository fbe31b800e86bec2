"""``report.md``: every table side by side with the paper's numbers, and the pictures."""
from __future__ import annotations

import json
from pathlib import Path

from executive.evaluation.config import PAPER
from executive.evaluation.results import LabelRatio, device_results
from executive.evaluation.tables import evaluated, summarise, table1_rows, tries_histogram
from executive.tracing import environment

__all__ = ["write_report", "load_results", "five_lines"]


def load_results(out: str | Path) -> list[dict]:
    """The per-device results saved under ``out/results``, in file-name order (as saved; read
    them typed with :func:`executive.evaluation.results.device_results`)."""
    return [json.loads(p.read_text()) for p in sorted((Path(out) / "results").glob("*.json"))]


def _pct(k: int, n: int) -> str:
    return f"{k}/{n} ({100.0 * k / n:.1f} %)" if n else "–"


def _table1(results) -> list[str]:
    rows = table1_rows(results)
    lines = ["| home | device | skill | positive | negative | total | (tour + practice) | "
             "all poses converged |", "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['home']} | {r['device']} | {r['skill']} | {r['positive']} | "
                     f"{r['negative']} | {r['total']} | {r['tour']} + {r['practice']} | "
                     f"{'yes' if r['converged'] else 'no'} |")
    s = summarise(results)
    lines += ["", f"| examples per skill | this run ({s['skills']} skills) | paper (12 skills) |",
              "|---|---|---|",
              f"| median | {s['median_examples']} | {PAPER['median_examples']} |",
              f"| max | {s['max_examples']} | {PAPER['max_examples']} |"]
    return lines


def _table2(results, max_tries: int) -> list[str]:
    s = summarise(results)
    cols = [str(k) for k in range(1, max_tries + 1)] + ["later"]
    lines = ["| method | trials | " + " | ".join(_column(c) for c in cols) +
             " | failed | first try | within two | verdict ≠ true state | labels trained on |",
             "|---|---|" + "---|" * (len(cols) + 5)]
    for method, m in s["methods"].items():
        runs = [run for r in results for run in r.all_trials().get(method, ())]
        h = tries_histogram(runs, max_tries)
        lines.append(f"| {method} | {m['trials']} | " + " | ".join(str(h[c]) for c in cols) +
                     f" | {h['failed']} | {_pct(m['first_try'], m['trials'])} | "
                     f"{_pct(m['within_two'], m['trials'])} | "
                     f"{m['verdict_vs_truth_disagreements']} | "
                     f"{'–' if m.get('labels') is None else m['labels']} |")
    paper_tries = [PAPER["first_try"], PAPER["within_two"] - PAPER["first_try"]]
    paper_tries = (paper_tries + [0] * len(cols))[:len(cols)]
    lines.append(f"| **paper** | {PAPER['trials']} | " + " | ".join(map(str, paper_tries)) +
                 f" | 0 | {_pct(PAPER['first_try'], PAPER['trials'])} | "
                 f"{_pct(PAPER['within_two'], PAPER['trials'])} | | |")
    lines += ["", "Per skill (active learner):", "",
              "| home | device | skill | trials | " + " | ".join(_column(c) for c in cols) +
              " | failed |", "|---|---|---|---|" + "---|" * (len(cols) + 1)]
    for r in results:
        for skill in r.pair or ():
            runs = [t for t in r.all_trials().get("active", ()) if t.skill == skill]
            h = tries_histogram(runs, max_tries)
            lines.append(f"| {r.home} | {r.device} | {skill} | {len(runs)} | " +
                         " | ".join(str(h[c]) for c in cols) + f" | {h['failed']} |")
    return lines


def _column(key: str) -> str:
    return "later" if key == "later" else f"try {key}"


def _num(value, digits: int) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def _curves(results) -> list[str]:
    lines = ["| home | device | skill | held-out (successes/size) | active final | random "
             "final | closest final | target acc. | labels active | labels random | ratio |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    fmt = lambda c: f"{c[-1][1]:.3f} @ {c[-1][0]}" if c else "–"   # noqa: E731
    for r in results:
        if r.curves is None:
            continue
        for skill, c in r.curves.curves.items():
            ratio = r.curves.ratio.get(skill) or LabelRatio()
            h = r.curves.heldout[skill]
            lines.append(
                f"| {r.home} | {r.device} | {skill} | {h.positives}/{h.size} | "
                f"{fmt(c.get('active'))} | {fmt(c.get('random'))} | {fmt(c.get('closest'))} | "
                f"{_num(ratio.target, 3)} | {ratio.active or '–'} | "
                f"{ratio.random or '–'} | {_num(ratio.ratio, 2)} |")
    return lines


def _adaptation(results) -> list[str]:
    lines = ["| home | device | offset (m) | condition | first-try successes | trials until "
             "≥ 90 % first-try (window) | sequence (1 = first-try success) |",
             "|---|---|---|---|---|---|---|"]
    for r in results:
        a = r.adaptation
        if a is None:
            continue
        for run, name in ((a.no_learning, "without runtime learning"),
                          (a.learning, "with runtime learning")):
            first, rec = run.first_try, run.recovered_after
            lines.append(f"| {r.home} | {r.device} | {list(a.offset_m)} | {name} | "
                         f"{sum(first)}/{len(first)} | "
                         f"{'not within the run' if rec is None else rec} ({a.window}) | "
                         f"{''.join('1' if f else '0' for f in first)} |")
    return lines


def five_lines(summary: dict) -> list[str]:
    """The five-line summary the demo ends with."""
    m = summary["methods"]
    active = m.get("active", {"trials": 0, "first_try": 0, "within_two": 0})
    ratio = summary.get("label_ratio_median")
    missing = summary.get("not_evaluated") or []
    note = (f" ({len(missing)} device(s) not evaluated: "
            f"{', '.join(f['device'] for f in missing)})") if missing else ""
    return [
        f"examples to converge per skill: median {summary['median_examples']}, max "
        f"{summary['max_examples']} over {summary['skills']} skills (paper: 77 / 145){note}",
        f"first-try success: {_pct(active['first_try'], active['trials'])} (paper: 100/110 = "
        f"90.9 %)",
        f"success within two tries: {_pct(active['within_two'], active['trials'])} "
        f"(paper: 110/110)",
        "baselines, first try: " + ", ".join(
            f"{k} {_pct(v['first_try'], v['trials'])}" for k, v in m.items() if k != "active"),
        "active vs random labels for equal held-out accuracy: " +
        (f"median ratio {ratio:.2f} (>1: active needs fewer)" if ratio else "not measured"),
    ]


def write_report(out: str | Path, results: list[dict] | None = None, *, command: str = "",
                 wall_s: float | None = None) -> Path:
    """Write ``out/report.md`` (+ ``summary.json`` and the tries histogram); returns its path."""
    from executive.evaluation.plots import plot_tries
    out = Path(out)
    results = device_results(results if results is not None else load_results(out))
    summary = summarise(results)
    failed = summary["not_evaluated"]
    results = evaluated(results)
    max_tries = max((r.max_tries for r in results if r.max_tries is not None), default=5)
    hist = {m: tries_histogram([t for r in results for t in r.all_trials().get(m, ())],
                               max_tries)
            for m in summary["methods"]}
    (out / "pictures").mkdir(parents=True, exist_ok=True)
    plot_tries(out / "pictures" / "tries_histogram.png", hist, max_tries)
    cfg = results[0].config if results else {}
    env = environment()
    lines = ["# homeskills evaluation — the paper's experiments in simulation", ""]
    if command:
        lines += [f"Command: `{command}`", ""]
    lines += [f"Devices: {', '.join(r.home + '/' + r.device for r in results)}.",
              f"Settings: image {cfg.get('image_size')}, candidates practice/runtime "
              f"{cfg.get('candidates_practice')}/{cfg.get('candidates_runtime')}, ≤ "
              f"{cfg.get('labels_per_visit')} labels per visit, ≤ {cfg.get('max_visits')} "
              f"visits, ≤ {max_tries} tries per trial, seed {cfg.get('seed')}."
              + (f" Wall time {wall_s:.0f} s." if wall_s else ""),
              f"Built with {_environment_line(env)} — the same seed gives the same "
              f"numbers with the same libraries on the same kind of processor; another "
              f"processor or library release can round differently and move them.", "",
              "Each test trial starts at a random practice pose (seeded per trial, the same for "
              "every method), drives to the device and operates it; the data a trial recorded "
              "is discarded before the next. 'verdict ≠ true state' counts trials where the "
              "skill's own verification disagreed with the simulator's ground truth.", "",
              "## Five-line summary", ""] + [f"- {l}" for l in five_lines(summary)] + (
              ["", "## Not evaluated", ""] + [f"- **{f['home']} / {f['device']}**: {f['error']}"
                                              for f in failed] if failed else []) + [
              "", "## Table 1 — examples to converge", ""] + _table1(results) + [
              "", "## Table 2 — test trials by the try that succeeded", ""] + \
        _table2(results, max_tries) + [
              "", "Baselines: *open loop (hint)* drives to the stored parking pose and acts at "
              "the pointer hint, transformed with the believed pose; *open loop (tour)* acts at "
              "the first point where the skill succeeded during the tour; *random* and "
              "*closest* are learners trained from the same tour with random selection and "
              "with closest-to-boundary selection (no stop rule), each trained until it holds "
              "the labels the active learner used per skill; 'labels trained on' says how many "
              "each got (a learner that never succeeds cannot reset the device for the "
              "complement and stops short).", "",
              "![tries](pictures/tries_histogram.png)", "",
              "## Learning curves — held-out balanced accuracy vs labels", "",
              "The held-out set of each skill: fresh views (navigation error included), "
              "candidates from the skill's search prior, each labelled by executing the skill. "
              "'ratio' = practice labels (beyond the shared tour) the random learner needs to "
              "reach the target accuracy (the lower of the two final accuracies) / practice "
              "labels the active learner needs; none when the target is about chance.", ""] + \
        _curves(results) + ["", "Mean final held-out balanced accuracy (each learner with "
                             "its labels): " + ", ".join(
                                 f"{k} {v:.3f}" for k, v in
                                 summary.get("final_accuracy_mean", {}).items()) + ".",
                             "", "## Lifelong adaptation", "",
                            "After training, the arm's calibration is shifted (every tool "
                            "target lands the offset away) and the device is operated again; "
                            "with runtime learning every outcome stays in the store, without "
                            "it each trial's data is discarded. The arm check (`arm_check`, on "
                            "by default), which corrects the arm's commands by what the camera "
                            "sees, is not runtime learning: when on, it acts in both runs, each "
                            "starting with no correction.", ""] + _adaptation(results)
    lines += ["", "## Pictures", ""]
    for r in results:
        for pic in r.pictures.pictures if r.pictures is not None else ():
            lines += [f"### {r.home} / {r.device} / {pic.skill} — {pic.which}", "",
                      f"![{pic.skill}]({pic.path})", ""]
        for skill, path in (r.curves.pictures if r.curves is not None else {}).items():
            lines += [f"![curve {skill}]({path})", ""]
    lines += ["## Timing (seconds)", "", "| home | device | tour | train | trials | held-out | "
              "adaptation | total |", "|---|---|---|---|---|---|---|---|"]
    for r in results:
        t = r.timing
        lines.append(f"| {r.home} | {r.device} | " + " | ".join(
            f"{t.get(k, 0):.0f}" for k in ("tour_s", "train_s", "trials_s", "heldout_s",
                                            "adaptation_s", "total_s")) + " |")
    path = out / "report.md"
    path.write_text("\n".join(lines) + "\n")
    (out / "summary.json").write_text(json.dumps(summary | {
        "wall_s": wall_s, "command": command, "environment": env}, indent=1))
    return path


def _environment_line(env: dict[str, str]) -> str:
    parts = [f"{k} {v}" for k, v in env.items() if k not in ("python", "processor")]
    return f"Python {env['python']} ({', '.join(parts)}) on {env['processor']}"
