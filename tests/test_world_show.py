"""`python -m worlds.show` writes the device views (lights on and off) and the top view."""
from __future__ import annotations

import cv2

from worlds.show import main


def test_show_writes_views_of_every_device_and_a_top_view(tmp_path, capsys):
    """hrl_lab: a top view and the rocker with its light on and off, each a readable PNG."""
    assert main(["hrl_lab", "--out", str(tmp_path), "--size", "80x60"]) == 0
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["hrl_lab_rocker_switch_light_off.png", "hrl_lab_rocker_switch_light_on.png",
                     "hrl_lab_top.png"]
    on = cv2.imread(str(tmp_path / "hrl_lab_rocker_switch_light_on.png"))
    off = cv2.imread(str(tmp_path / "hrl_lab_rocker_switch_light_off.png"))
    assert on.shape == (60, 80, 3)
    assert on.mean() > off.mean() + 0.05 * 255
    assert cv2.imread(str(tmp_path / "hrl_lab_top.png")).shape[0] > 300
    assert len(capsys.readouterr().out.splitlines()) == 3
