"""The demo's recording: one device operated with the store the demo trained, recorded for the
Rerun viewer (``out/demo/operate.rrd``) and traced (``out/demo/operate.jsonl``).

Like the evaluation's trials it starts the device in the skill's start state (ground truth is
the evaluation's business, never a skill's), then runs the ``operate`` subtree — perceive,
classify, act at the mode, retry after a failure — with the recorder and a trace attached.
"""
from __future__ import annotations

from pathlib import Path

__all__ = ["record_operation"]


def record_operation(world: str, store: Path, device: str, out: Path, *, seed: int = 0,
                     image_size: tuple[int, int] = (320, 240), candidates: int = 300,
                     tries: int = 3) -> tuple[Path, Path, str]:
    """Operate ``device`` (its tour's first skill) once, recording it; returns the .rrd path,
    the trace path and a one-line result."""
    from executive.api import operate
    from executive.evaluation.worldops import start_state
    from executive.recording import Recorder
    from executive.settings import Settings
    from executive.tracing import Tracer
    from executive.wiring import open_session
    settings = Settings.for_image(image_size[0])
    settings.candidates_practice = settings.candidates_runtime = candidates
    session = open_session(world, store, seed=seed, image_size=image_size, settings=settings,
                           persist_world=False)
    rrd, trace = out / "operate.rrd", out / "operate.jsonl"
    try:
        stop = session.home.tour_stop(device)
        skill = stop.skills[0]
        kind = session.home.devices[device].kind
        session.world.set_device_state(device, **start_state(kind, tuple(stop.skills), skill))
        tracer = Tracer(trace, clock=session.robot.time,
                        meta={"home": session.home.name, "seed": seed, "store": str(store),
                              "command": f"make demo: operate {device} {skill}"},
                        sinks=[Recorder(rrd, recording_id=f"demo-{device}")])
        try:
            result = operate(session, device, skill, tries=tries, tag="demo-recording",
                             trace=tracer)
        finally:
            tracer.close()
    finally:
        session.close()
    verdict = "succeeded" if result.success else "failed"
    return rrd, trace, (f"{skill} on {device} {verdict} after {result.tries} "
                        f"{'try' if result.tries == 1 else 'tries'}: {result.reason}")
