"""`--record FILE.rrd`: a Rerun recording, opened again with the Rerun SDK and checked."""
import numpy as np
import pytest

from executive.context import Context
from executive.recording import Recorder, contents, decision_colors
from executive.runner import run_tree
from executive.subtrees import BuildEnv, operate, tour
from executive.testing import DEVICE, scripted_pair, stand_in_handles
from executive.tracing import Tracer

rr = pytest.importorskip("rerun", reason="the 'viz' extra (rerun-sdk) is not installed")


def _arrays(path, entity, component):
    """Every value logged to ``entity``'s ``component`` column, as numpy arrays, in order."""
    out = []
    for chunk in rr.chunk.RrdReader(str(path)).stream():
        if chunk.entity_path != entity:
            continue
        batch = chunk.to_record_batch()
        for name in (n for n in batch.schema.names if n.endswith(f":{component}")):
            out += [np.asarray(v) for v in batch.column(name).to_pylist() if v is not None]
    return out


@pytest.fixture
def recorded(tmp_path):
    """Tour and operate the stand-in device with a recorder attached."""
    handles = stand_in_handles(tmp_path / "s.db", seed=2,
                               skills=scripted_pair(lambda p: p[2] > 1.0))
    path = tmp_path / "run.rrd"
    tracer = Tracer(sinks=[Recorder(path)])
    env = BuildEnv(handles["home"], handles["registry"])
    try:
        run_tree(tour(env, DEVICE), context=Context(origin="tour"), tracer=tracer, **handles)
        result = run_tree(operate(env, DEVICE, "scripted.on", tries=4, skip_if_done=False),
                          context=Context(origin="runtime"), tracer=tracer, **handles)
    finally:
        tracer.close()
        handles["store"].close()
    return path, tracer, result


def test_the_recording_holds_image_cloud_candidates_choice_outcome_and_tree(recorded):
    """Every entity of the recording's layout is in the file, on the tick timeline."""
    path, tracer, _ = recorded
    found = contents(path)
    for entity in ("/world/camera/image", "/world/cloud", "/world/candidates", "/world/chosen",
                   "/world/camera/image/candidates", "/outcome", "/outcome/success",
                   "/decision/chosen", "/tree/events", "/tree/status", "/tree/root"):
        assert entity in found, sorted(found)
        assert "tick" in found[entity]["timelines"]
    perceives = [d for d in tracer.decisions if d["step"] == "perceive"]
    images = _arrays(path, "/world/camera/image", "buffer")
    assert len(images) == len(perceives) > 0


def test_candidates_are_coloured_by_their_decision_value(recorded):
    """At a selection the candidates' colours are the decision values through the colour map
    (packed 0xRRGGBBAA in the file); the outcomes logged are the tree's outcomes."""
    path, tracer, _ = recorded
    selects = [d for d in tracer.decisions if d["step"] == "select" and d["decisions"]]
    assert selects
    expected = decision_colors(np.array(selects[-1]["decisions"]), 40)
    packed = [c for c in _arrays(path, "/world/candidates", "colors") if c.size == 40][-1]
    rgb = np.stack([(packed >> 24) & 255, (packed >> 16) & 255, (packed >> 8) & 255], axis=1)
    assert np.array_equal(rgb.astype(np.uint8), expected)
    assert len(np.unique(rgb, axis=0)) > 1                  # not one colour for all
    successes = [float(np.ravel(s)[0]) for s in _arrays(path, "/outcome/success", "scalars")]
    acts = [d for d in tracer.decisions if d["step"] == "act"]
    assert successes == [1.0 if a["success"] else 0.0 for a in acts]


def test_record_without_the_sdk_says_how_to_get_it(monkeypatch, tmp_path):
    """Without rerun-sdk, --record is one clear error naming the extra."""
    import builtins
    real = builtins.__import__

    def no_rerun(name, *args, **kwargs):
        if name == "rerun" or name.startswith("rerun."):
            raise ImportError("no rerun")
        return real(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_rerun)
    from homeskills.errors import ConfigError
    with pytest.raises(ConfigError, match=r"pip install 'homeskills\[viz\]'"):
        Recorder(tmp_path / "x.rrd")
