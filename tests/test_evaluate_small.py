"""A small evaluation of the hrl_lab rocker: tables well-formed and consistent with the store."""
import json
import re

import numpy as np
import pytest

from executive.evaluate import main
from executive.evaluation.config import derive_seed
from executive.evaluation.lifelong import trials_to_recover
from executive.evaluation.tables import tries_histogram
from executive.evaluation.trials import plan_trials
from executive.evaluation.worldops import MiscalibratedRobot
from learning import DeviceStore


@pytest.fixture(scope="module")
def small_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("evaluation")
    code = main(["--world", "hrl_lab", "--image-size", "160x120", "--candidates", "80",
                 "--trials", "1", "--tries", "2", "--max-visits", "3", "--heldout", "1x6",
                 "--adapt-trials", "2", "--baselines", "open_loop,random", "--out", str(out)])
    assert code == 0
    return out


def _rows(markdown: str, first_cell: str) -> list[list[str]]:
    return [[c.strip() for c in line.strip("|").split("|")]
            for line in markdown.splitlines() if line.startswith(f"| {first_cell} |")]


def test_table1_matches_the_examples_in_the_store(small_run):
    """Every Table 1 row equals the store's tour + practice examples of that skill."""
    report = (small_run / "report.md").read_text()
    section = report[report.index("## Table 1"):report.index("## Table 2")]
    rows = _rows(section, "hrl_lab")
    table1 = {r[2]: r for r in rows if len(r) == 8}
    assert set(table1) == {"rocker.on", "rocker.off"}
    with DeviceStore.open(small_run / "stores" / "hrl_lab__rocker_switch.sqlite") as store:
        for skill, row in table1.items():
            learned = [e for e in store.examples("rocker_switch", skill) if e.origin != "runtime"]
            positives = sum(e.label for e in learned)
            assert [int(row[3]), int(row[4]), int(row[5])] == \
                [positives, len(learned) - positives, len(learned)]
            assert positives >= 1 and len(learned) - positives >= 1    # the tour's pair


def test_table2_counts_every_planned_trial_once(small_run):
    """Table 2: each method ran the 2 planned trials; the try columns add up to the trials."""
    report = (small_run / "report.md").read_text()
    header = next(l for l in report.splitlines() if l.startswith("| method | trials |"))
    methods = {}
    for line in report.splitlines()[report.splitlines().index(header) + 2:]:
        if not line.startswith("|"):
            break
        cells = [c.strip() for c in line.strip("|").split("|")]
        methods[cells[0]] = cells
    assert {"active", "random", "open loop (hint)", "open loop (tour)"} <= set(methods)
    columns = [c.strip() for c in header.strip("|").split("|")]
    counted = columns.index("failed") + 1                      # try 1, try 2, later, failed
    assert columns[2:counted] == ["try 1", "try 2", "later", "failed"]
    for name, cells in methods.items():
        trials = int(cells[1])
        assert sum(int(c) for c in cells[2:counted]) == trials
        if name != "**paper**":
            assert trials == 2
            first = int(re.match(r"(\d+)/", cells[counted]).group(1))
            assert first == int(cells[2])


def test_report_folder_has_the_pictures_and_a_summary(small_run):
    """report.md links PNG overlays, learning curves and the tries histogram that exist."""
    report = (small_run / "report.md").read_text()
    links = re.findall(r"\]\((pictures/[^)]+\.png)\)", report)
    assert any("overlay_" in l for l in links) and any("curve_" in l for l in links)
    assert "pictures/tries_histogram.png" in links
    for link in links:
        data = (small_run / link).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000
    summary = json.loads((small_run / "summary.json").read_text())
    assert summary["methods"]["active"]["trials"] == 2 and summary["skills"] == 2
    # what the numbers were computed with, so a reader can tell whether theirs should match
    env = summary["environment"]
    import numpy
    import pybullet  # noqa: F401
    assert env["numpy"] == numpy.__version__ and "pybullet" in env and env["processor"]
    assert f"numpy {numpy.__version__}" in report and "Built with Python" in report


def test_random_baseline_got_exactly_the_active_label_budget(small_run):
    """The random learner's store holds as many labels per skill as the active learner's."""
    result = json.loads((small_run / "results" / "hrl_lab__rocker_switch.json").read_text())
    for skill, counts in result["table1"].items():
        assert result["baselines"]["random"]["table1"][skill]["total"] == counts["total"]


def test_trial_plan_is_deterministic_by_seed():
    """The same seed plans the same trials; another seed or device plans others."""
    a = plan_trials(3, "hrl_lab", "rocker_switch", ("rocker.on", "rocker.off"), 5, 8)
    b = plan_trials(3, "hrl_lab", "rocker_switch", ("rocker.on", "rocker.off"), 5, 8)
    c = plan_trials(4, "hrl_lab", "rocker_switch", ("rocker.on", "rocker.off"), 5, 8)
    assert a == b and [t.seed for t in a] != [t.seed for t in c]
    assert len({t.seed for t in a}) == 10 and all(0 <= t.pose_index < 8 for t in a)
    assert derive_seed(0, "x", "y") != derive_seed(0, "y", "x")


def test_recovery_count_and_histogram():
    """Recovery is the start of the first window with >= 90 % first-try success."""
    assert trials_to_recover([True] * 10, 10) == 0
    assert trials_to_recover([False] * 3 + [True] * 10, 10) == 2    # 9 of 10 is enough
    assert trials_to_recover([False, True] * 6, 10) is None
    runs = [{"success": True, "tries": 1}, {"success": True, "tries": 2},
            {"success": False, "tries": 3}]
    assert tries_histogram(runs, 3) == {"1": 1, "2": 1, "3": 0, "later": 0, "failed": 1}
    runs.append({"success": True, "tries": 5})       # after a belief check began them again
    assert tries_histogram(runs, 3)["later"] == 1


class _Arm:
    def __init__(self):
        self.at = np.zeros(3)

    def move_tool(self, target, *, speed=0.1, stop_on_contact=False):
        self.at = np.asarray(target, float)
        yield

    def tool_position(self):
        return self.at

    def reachable(self, point):
        return True

    def estimated_pose(self):
        return "belief"


def test_miscalibrated_robot_lands_offset_but_reads_commanded():
    """The shifted arm really moves offset away, yet reports the commanded position."""
    arm = _Arm()
    robot = MiscalibratedRobot(arm, (0.0, 0.0, -0.02))
    for _ in robot.move_tool(np.array([0.5, 0.0, 1.0])):
        pass
    assert np.allclose(arm.at, [0.5, 0.0, 0.98])
    assert np.allclose(robot.tool_position(), [0.5, 0.0, 1.0])
    assert robot.estimated_pose() == "belief"
