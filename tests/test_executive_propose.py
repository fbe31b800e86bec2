"""`propose`: a parking pose and practice poses from the map that the home loader accepts."""
import yaml

from executive.propose import practice_poses, tour_entry
from executive.wiring import load_home


def test_proposed_tour_stops_pass_the_home_files_own_checks(tmp_path):
    """For every device of aware_home: the proposal, pasted into the home file in place of the
    shipped stop, loads (free parking pose facing the device, poses free and >= 0.5 m)."""
    home = load_home("aware_home")
    data = yaml.safe_load(home.path.read_text())
    proposed = {d: yaml.safe_load(tour_entry(home, d, seed=1))[0] for d in home.devices}
    data["tour"] = [proposed[stop["device"]] for stop in data["tour"]]
    path = tmp_path / "aware_home.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    again = load_home(path)
    for stop in again.tour:
        assert len(stop.practice_poses) == 8
        assert stop.skills == home.tour_stop(stop.device).skills


def test_practice_poses_are_spread_and_seeded():
    home = load_home("hrl_lab")
    a = practice_poses(home, "rocker_switch", 8, seed=4)
    assert a == practice_poses(home, "rocker_switch", 8, seed=4)
    assert a != practice_poses(home, "rocker_switch", 8, seed=5)
    gaps = [min(((x - u) ** 2 + (y - v) ** 2) ** 0.5 for j, (u, v, _) in enumerate(a) if j != i)
            for i, (x, y, _) in enumerate(a)]
    assert min(gaps) > 1.0            # farthest-point sampling in a 6 x 5 m room
