"""Where on the switch does each skill succeed? ``python probe.py [--step MM]``

Presses ``push_button.on`` (from off) and ``push_button.off`` (from on) on a grid over the plate
of the example hall's switch, from the parking pose, and prints one map per skill: ``S`` where
the skill reported success, ``.`` where it did not, ``!`` where its verdict (from the camera)
disagreed with the simulator's ground truth. Works whether or not the package is installed.
"""
from __future__ import annotations

import argparse
import importlib.metadata as metadata
import sys
import tomllib
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def _kinds():
    from worlds.kinds import DeviceKindRegistry
    group = "homeskills.devices"
    installed = list(metadata.entry_points(group=group))
    ours = tomllib.loads((HERE / "pyproject.toml").read_text())["project"]["entry-points"][group]
    names = {ep.name for ep in installed}
    return DeviceKindRegistry(installed + [metadata.EntryPoint(n, v, group)
                                           for n, v in ours.items() if n not in names])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--step", type=float, default=5.0, help="grid step (mm)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(HERE))
    from homeskills_pushbutton.skills import PressOff, PressOn
    from worlds import SimWorld, load_home
    from worlds.bench import finish
    from worlds.kinds import use_kinds
    with use_kinds(_kinds()):
        home = load_home(HERE / "homes" / "button_hall.yaml")
        stop = home.tour[0]
        spec = home.devices[stop.device]
        with SimWorld(home, seed=args.seed, image_size=(160, 120)) as world:
            world.place_robot(stop.parking_pose)
            to_base = np.linalg.inv(world.true_pose().matrix())
            finish(world.robot.look_at((to_base @ np.append(spec.position, 1.0))[:3]))
            step = args.step / 1000
            ys = np.arange(-0.02, 0.02 + 1e-9, step)
            zs = np.arange(0.05, -0.05 - 1e-9, -step)
            agree = total = 0
            for cls, start in ((PressOn, False), (PressOff, True)):
                print(f"{cls.name} from {'on' if start else 'off'}: rows z (mm, plate centre = 0), "
                      f"columns y {ys[0] * 1000:+.0f} .. {ys[-1] * 1000:+.0f} mm")
                for z in zs:
                    cells = []
                    for y in ys:
                        world.set_device_state(stop.device, on=start)
                        point = (to_base @ np.append(spec.to_map([0.0, y, z]), 1.0))[:3]
                        outcome = finish(cls().execute(world.robot, point,
                                                       safe_zone=spec.safe_zone))
                        changed = world.ground_truth(stop.device)["on"] != start
                        agree += outcome.success == changed
                        total += 1
                        cells.append("!" if outcome.success != changed else
                                     "S" if outcome.success else ".")
                    print(f"  z={z * 1000:+4.0f}  {' '.join(cells)}", flush=True)
            print(f"verdict == ground truth in {agree}/{total} presses")
    return 0


if __name__ == "__main__":
    sys.exit(main())
