"""Lifelong adaptation: after training the world changes (the arm's calibration drifts by a few
centimetres) and the robot keeps operating the device. With runtime learning every outcome stays
in the store; without it each trial's data is discarded, so the trained classifier never
changes. Reported: how many trials pass until first-try success is back to >= 90 %."""
from __future__ import annotations

from executive.evaluation.config import derive_seed
from executive.evaluation.trials import TrialSpec, run_trial
from executive.evaluation.worldops import MiscalibratedRobot

__all__ = ["adaptation_plan", "run_adaptation", "trials_to_recover"]


def adaptation_plan(seed: int, home: str, device: str, pair, count: int, n_poses: int
                    ) -> list[TrialSpec]:
    """``count`` trials alternating the pair's skills, from seeded random practice poses."""
    import numpy as np
    plan = []
    for i in range(count):
        skill = pair[i % 2]
        s = derive_seed(seed, "adapt", home, device, i)
        plan.append(TrialSpec(device, skill, 1000 + i,
                              int(np.random.default_rng(s).integers(n_poses)), s))
    return plan


def trials_to_recover(first_try: list[bool], window: int, rate: float = 0.9) -> int | None:
    """Trials before the first window of ``window`` trials whose first-try success rate is at
    least ``rate`` (0: it never dropped); None when no such window exists."""
    for start in range(0, len(first_try) - window + 1):
        chunk = first_try[start:start + window]
        if sum(chunk) >= rate * window - 1e-9:
            return start
    return None


def run_adaptation(session, plan, *, kind: str, pair, tries: int, offset, learn: bool,
                   progress=None) -> list[dict]:
    """Run ``plan`` with the arm miscalibrated by ``offset``; keep the data when ``learn``.

    The drift begins with the run and ends with it: the arm check's correction (``arm_check``)
    starts from none and what it measured is dropped afterwards, so a second run (with
    learning, after the one without) meets the drift afresh."""
    from executive.armcheck import ArmCalibration
    robot, calibration = session.robot, session.arm
    session.robot = MiscalibratedRobot(robot, offset)
    session.arm = ArmCalibration()
    method = "adapt, learning" if learn else "adapt, no learning"
    results = []
    try:
        for spec in plan:
            result = run_trial(session, spec, kind=kind, pair=pair, tries=tries, method=method,
                               keep=learn)
            results.append(result.to_dict())
            if progress is not None:
                progress(f"{method}: trial {len(results)}/{len(plan)} "
                         f"{'ok' if result.success else 'FAILED'} in {result.tries}")
    finally:
        session.robot, session.arm = robot, calibration
    return results
