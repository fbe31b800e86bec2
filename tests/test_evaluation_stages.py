"""The evaluation's typed stage results: DeviceResult reads every result JSON back exactly,
tolerates missing parts, and the tables read it as they read the saved dicts."""
from __future__ import annotations

import copy
import json

from executive.evaluation.results import DeviceResult, device_results
from executive.evaluation.tables import summarise, table1_rows


def _run(skill: str, index: int, method: str, success=True, tries=1) -> dict:
    return {"device": "rocker_switch", "skill": skill, "index": index, "method": method,
            "success": success, "tries": tries, "truly_done": success, "reason": "ok"}


def _counts(pos: int, neg: int, tour: int) -> dict:
    return {"positive": pos, "negative": neg, "total": pos + neg, "tour": tour,
            "practice": pos + neg - tour}


PAIR = ["rocker.on", "rocker.off"]
CONFIG = {"seed": 0, "image_size": [160, 120], "max_tries": 5, "max_visits": 4}


def full_result() -> dict:
    """A result as the evaluation writes it with every stage run (keys in its order)."""
    trials = {m: [_run(s, i, m, tries=1 + (i + k) % 2) for s in PAIR for i in range(2)]
              for k, m in enumerate(("active", "open loop (hint)", "open loop (tour)",
                                     "random"))}
    curve = [[2, 0.5], [10, 0.75], [22, 0.8]]
    return {
        "home": "hrl_lab", "device": "rocker_switch", "config": CONFIG,
        "timing": {"tour_s": 1.5, "train_s": 15.0, "pictures_s": 3.0, "trials_s": 2.0,
                   "heldout_s": 5.7, "adaptation_s": 5.8, "total_s": 70.7},
        "kind": "rocker", "pair": PAIR, "store": "/tmp/x/stores/hrl_lab__rocker_switch.sqlite",
        "training": {"visits": 4, "poses_done": 0, "poses_total": 16, "converged": False},
        "table1": {"rocker.on": _counts(11, 11, 2), "rocker.off": _counts(11, 9, 1)},
        "pictures": [{"skill": s, "which": w, "path": f"pictures/overlay_{s}_{w}.png",
                      "positive_fraction": None if w == "new_view" else 0.14,
                      "chosen_succeeded": w == "converged"}
                     for s in PAIR for w in ("converged", "new_view")],
        "trials": trials,
        "heldout": {s: {"size": 20, "positives": 10} for s in PAIR},
        "curves": {s: {"active": curve, "random": curve[:2], "closest": [],
                       "ratio": {"target": 0.75, "active": 8, "random": 8, "ratio": 1.0}}
                   for s in PAIR},
        "baselines": {"random": {"visits": 5, "table1": {"rocker.on": _counts(4, 18, 2),
                                                         "rocker.off": _counts(5, 15, 1)},
                                 "seconds": 13.5},
                      "closest": {"error": "navigation failed"}},
        "adaptation": {"offset_m": [0.0, 0.0, -0.02], "window": 10,
                       "no_learning": {"runs": [_run("rocker.on", 1000, "adapt, no learning",
                                                     False, 5)],
                                       "first_try": [False], "recovered_after": None},
                       "learning": {"runs": [_run("rocker.on", 1000, "adapt, learning")],
                                    "first_try": [True], "recovered_after": 0}},
        "curve_pictures": {s: f"pictures/curve_{s}.png" for s in PAIR},
    }


def error_result() -> dict:
    """A device whose home tour failed, as the evaluation writes it."""
    return {"home": "hrl_lab", "device": "drawer", "config": CONFIG, "timing": {"total_s": 3.0},
            "kind": "drawer", "pair": ["drawer.open", "drawer.close"],
            "store": "/tmp/x/stores/hrl_lab__drawer.sqlite", "error": "tour: no success"}


def test_a_result_reads_back_exactly_typed():
    """from_dict → to_dict gives the same JSON text, key order included; the typed fields."""
    d = full_result()
    r = DeviceResult.from_dict(copy.deepcopy(d))
    assert json.dumps(r.to_dict(), indent=1) == json.dumps(d, indent=1)
    assert r.evaluated and r.pair == tuple(PAIR) and r.table1["rocker.on"].total == 22
    assert set(r.trials.runs) == {"active", "open loop (hint)", "open loop (tour)"}
    assert r.baselines["random"].ok and len(r.baselines["random"].runs) == 4
    assert not r.baselines["closest"].ok and r.baselines["closest"].runs == ()
    assert list(r.all_trials()) == list(d["trials"])
    assert r.curves.ratio["rocker.on"].ratio == 1.0 and r.curves.heldout["rocker.off"].size == 20
    assert r.adaptation.learning.recovered_after == 0
    assert r.pictures.pictures[1].positive_fraction is None


def test_the_tables_read_dicts_and_typed_results_alike():
    """summarise gives the same numbers from the saved dicts as from DeviceResults."""
    results = [full_result(), error_result()]
    s = summarise(results)
    assert s == summarise(device_results(results))
    assert s["methods"]["active"]["trials"] == 4 and s["methods"]["active"]["labels"] == 42
    assert s["methods"]["random"]["labels"] == 42 and "closest" not in s["methods"]
    assert s["methods"]["open loop (hint)"]["labels"] is None
    assert s["label_ratios"] == [1.0, 1.0] and s["adaptation"][0]["trials"] == 1
    assert s["final_accuracy_mean"] == {"active": 0.8, "random": 0.75}
    assert [row["total"] for row in table1_rows(results)] == [22, 20]


def test_an_error_result_reads_as_not_evaluated(tmp_path):
    """A device whose tour failed: not evaluated, round-trips, listed in the report."""
    from executive.evaluation.report import write_report
    d = error_result()
    r = DeviceResult.from_dict(d)
    assert not r.evaluated and r.training is None and r.trials is None
    assert r.to_dict() == d
    s = summarise([d, full_result()])
    assert s["not_evaluated"] == [{"home": "hrl_lab", "device": "drawer",
                                   "error": "tour: no success"}]
    assert s["devices"] == 1
    report = write_report(tmp_path, [d, full_result()]).read_text()
    assert "- **hrl_lab / drawer**: tour: no success" in report


def test_a_result_without_adaptation_curves_or_pictures_reads_fine(tmp_path):
    """A --heldout 0x0 --adapt-trials 0 --no-pictures result: those parts are empty or None."""
    from executive.evaluation.report import write_report
    d = full_result()
    for key in ("pictures", "adaptation", "curve_pictures"):
        del d[key]
    d["heldout"], d["curves"], d["baselines"] = {}, {}, {}
    d["trials"] = {"active": d["trials"]["active"]}
    r = DeviceResult.from_dict(d)
    assert r.adaptation is None and r.pictures is None and r.curves.curves == {}
    assert json.dumps(r.to_dict()) == json.dumps(d)
    s = summarise([d])
    assert s["adaptation"] == [] and s["label_ratio_median"] is None
    assert list(s["methods"]) == ["active"]
    report = write_report(tmp_path, [d]).read_text()
    assert "## Lifelong adaptation" in report and "| hrl_lab | rocker_switch | rocker.on | 2 |" \
        in report


def test_an_old_result_missing_optional_keys_still_loads():
    """Only home and device are needed; every missing part reads as absent."""
    r = DeviceResult.from_dict({"home": "h", "device": "d", "extra_key": 1})
    assert r.evaluated and r.table1 == {} and r.all_trials() == {}
    assert r.to_dict() == {"home": "h", "device": "d", "config": {}, "timing": {},
                           "extra_key": 1}


def test_a_failed_tour_saves_an_error_result(tmp_path, monkeypatch):
    """The tour stage's RobotError ends the device: its JSON has the error and no stages."""
    import executive.api
    from executive.evaluation.config import EvalConfig
    from executive.evaluation.device import evaluate_device
    from skills.errors import RobotError

    def tour(*args, **kwargs):
        raise RobotError("no path to the device")
    monkeypatch.setattr(executive.api, "tour", tour)
    cfg = EvalConfig(image_size=(80, 60), candidates_practice=40, candidates_runtime=40)
    result = evaluate_device("hrl_lab", "rocker_switch", cfg.to_dict(), str(tmp_path))
    saved = json.loads((tmp_path / "results" / "hrl_lab__rocker_switch.json").read_text())
    assert saved == result
    assert list(saved) == ["home", "device", "config", "timing", "kind", "pair", "store",
                           "error"]
    assert list(saved["timing"]) == ["total_s"] and saved["error"] == "no path to the device"
    assert not DeviceResult.from_dict(saved).evaluated
