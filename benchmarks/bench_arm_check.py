"""How well the arm check sees a drifted arm: every device of the homes, seeded drifts.

Run ``python -m benchmarks.bench_arm_check [--home H ...] [--drifts 3] [--image-size 320x240]
[--picture out/armcheck.png]``. For each device the robot drives to its parking pose, its arm is
miscalibrated by a drift (the evaluation's 2 cm drop, then ``--drifts − 1`` seeded ones of
1–3 cm in any direction, and none), and one arm check runs (:class:`executive.nodes.armcheck.
CheckArm`, as operate runs it after a failed try). Reported: the correction it made against the
true drift (the error is what the arm is still off by), and the checks that made none. The
picture shows one check: what the camera saw of the tool, and the tool drawn where the arm said
it was and where the check found it.
"""
from __future__ import annotations

import argparse
import dataclasses
import statistics
import tempfile
from pathlib import Path

import numpy as np

__all__ = ["drifts", "check_once", "run", "to_markdown", "main"]

DROP = (0.0, 0.0, -0.02)


def drifts(count: int, seed: int) -> list[np.ndarray]:
    """The evaluation's drop, ``count − 1`` seeded drifts of 1–3 cm, and no drift."""
    rng = np.random.default_rng(seed)
    out = [np.array(DROP)]
    for _ in range(max(0, count - 1)):
        v = rng.normal(size=3)
        out.append(v / np.linalg.norm(v) * rng.uniform(0.01, 0.03))
    return out + [np.zeros(3)]


def check_once(home: str, device: str, drift, *, image_size=(320, 240), seed: int = 0,
               picture: Path | None = None) -> dict:
    """One arm check in front of ``device`` with the arm drifted by ``drift`` (m)."""
    from executive.context import Context
    from executive.evaluation.worldops import MiscalibratedRobot, drive
    from executive.nodes import RegisterDevice
    from executive.nodes.armcheck import CheckArm
    from executive.runner import run_tree
    from executive.wiring import open_session
    drift = np.asarray(drift, float)
    with tempfile.TemporaryDirectory() as tmp:
        session = open_session(home, Path(tmp) / "s.sqlite", seed=seed, image_size=image_size,
                               persist_world=False)
        try:
            session.settings = dataclasses.replace(session.settings, arm_check=True)
            stop = session.home.tour_stop(device)
            run_tree(RegisterDevice(device=device), context=Context(), **session.handles())
            drive(session.robot, stop.parking_pose)
            session.robot = MiscalibratedRobot(session.robot, drift)
            if picture is not None:
                _watch(picture)
            node = CheckArm(device=device, skill=stop.skills[0])
            run_tree(node, context=Context(), **session.handles())
            found = session.arm.offset.copy()
        finally:
            session.close()
    return {"home": home, "device": device, "drift": drift, "correction": found,
            "corrected": bool(np.any(found)), "error": float(np.linalg.norm(found - drift)),
            "message": node.feedback_message}


def _watch(path: Path) -> None:
    """Write the next check's captures as one picture (seen tool, drawn tool before / after)."""
    import perception.toolsight as sight
    original = sight.locate_tool

    def spying(before, after, boxes, **kwargs):
        found = original(before, after, boxes, **kwargs)
        sight.locate_tool = original
        _picture(path, before, after, boxes, found)
        return found
    sight.locate_tool = spying


def _picture(path: Path, before, after, boxes, found) -> None:
    import cv2
    from perception.toolsight import changed_pixels, draw_tool
    h, w = after.depth.shape
    image = after.rgb.copy()
    seen = changed_pixels(before, after)
    flat = image.reshape(-1, 3)
    flat[seen] = (0.5 * flat[seen] + 0.5 * np.array([230, 60, 60])).astype(np.uint8)

    def outline(offset, colour):
        mask = np.zeros(h * w, np.uint8)
        mask[draw_tool(boxes, after, offset)[0]] = 255
        contours, _ = cv2.findContours(mask.reshape(h, w), cv2.RETR_EXTERNAL,
                                       cv2.CHAIN_APPROX_NONE)
        cv2.drawContours(image, contours, -1, colour, 1)
    outline(np.zeros(3), (60, 90, 255))
    if found.found:
        outline(found.offset, (40, 220, 40))
    scale = max(1, 640 // w)
    image = cv2.resize(image, (w * scale, h * scale), interpolation=cv2.INTER_NEAREST)
    text = found.reason if found.found else f"not found: {found.reason}"
    cv2.putText(image, "red: seen  blue: where the arm says  green: found", (8, 18),
                cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1, cv2.LINE_AA)
    cv2.putText(image, text[:90], (8, 38), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255), 1,
                cv2.LINE_AA)
    path.parent.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(path), cv2.cvtColor(image, cv2.COLOR_RGB2BGR))


def run(homes, *, count: int = 3, image_size=(320, 240), seed: int = 0,
        picture: Path | None = None, progress=print) -> list[dict]:
    from worlds.home import load_home
    rows = []
    for home in homes:
        for k, stop in enumerate(load_home(home).tour):
            for j, drift in enumerate(drifts(count, seed + 1000 * k)):
                shot = picture if (picture is not None and not rows) else None
                row = check_once(home, stop.device, drift, image_size=image_size, seed=seed,
                                 picture=shot)
                rows.append(row)
                if progress is not None:
                    progress(f"{home}/{stop.device} drift {np.round(drift * 100, 1).tolist()} "
                             f"cm: corrected by {np.round(row['correction'] * 100, 1).tolist()}"
                             f" cm, {row['error'] * 1000:.1f} mm off")
    return rows


def to_markdown(rows: list[dict], min_correction: float = 0.006) -> str:
    drifted = [r for r in rows if np.linalg.norm(r["drift"]) >= min_correction]
    still = [r for r in rows if np.linalg.norm(r["drift"]) < min_correction]
    errors = [r["error"] * 1000 for r in drifted if r["corrected"]]
    lines = ["| drifts | corrected | error after the correction, median / max (mm) | no drift: "
             "left alone |", "|---|---|---|---|"]
    lines.append(f"| {len(drifted)} | {sum(r['corrected'] for r in drifted)} | "
                 f"{statistics.median(errors) if errors else float('nan'):.1f} / "
                 f"{max(errors) if errors else float('nan'):.1f} | "
                 f"{sum(not r['corrected'] for r in still)} of {len(still)} |")
    missed = [f"{r['home']}/{r['device']}: {r['message']}" for r in drifted if not r["corrected"]]
    if missed:
        lines += ["", "Not corrected:", *(f"- {m}" for m in missed)]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.bench_arm_check",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--home", action="append", default=[],
                   help="home name or file (repeatable; default the three shipped homes)")
    p.add_argument("--drifts", type=int, default=3, help="drifts per device, besides none")
    p.add_argument("--image-size", default="320x240", help="WxH of the camera (default 320x240)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--picture", type=Path, default=None, help="write the first check here (PNG)")
    args = p.parse_args(argv)
    size = tuple(int(v) for v in args.image_size.lower().split("x"))
    homes = args.home or ["hrl_lab", "aware_home", "canal_flat"]
    rows = run(homes, count=args.drifts, image_size=size, seed=args.seed, picture=args.picture)
    print(to_markdown(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
