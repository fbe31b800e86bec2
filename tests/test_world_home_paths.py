"""`--world` takes a home name or a path to a home file, in every command that has it."""
from __future__ import annotations

import json
from pathlib import Path

import pytest

from homeskills.errors import ConfigError
from worlds.home import HOMES_DIR, home_path, load_home

LAB = (HOMES_DIR / "hrl_lab.yaml").read_text()


def _copy(folder: Path, name: str = "lab_copy", file: str = "my_lab.yaml") -> Path:
    """hrl_lab under another home name, in a folder outside worlds/homes/."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / file
    path.write_text(LAB.replace("name: hrl_lab", f"name: {name}"))
    return path


def test_a_path_resolves_to_that_file_and_a_name_to_the_shipped_one(tmp_path, monkeypatch):
    """Absolute, relative and ~ paths load the file named; a bare name loads worlds/homes/."""
    path = _copy(tmp_path / "homes")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("HOME", str(tmp_path))
    for ref in (path, str(path), "homes/my_lab.yaml", "~/homes/my_lab.yaml"):
        assert home_path(ref).resolve() == path.resolve()
        assert load_home(ref).name == "lab_copy"
    assert home_path("hrl_lab") == HOMES_DIR / "hrl_lab.yaml"


def test_a_missing_home_file_is_one_line_that_names_it(tmp_path):
    """A missing file names itself; one that looks like a shipped home's file says so."""
    with pytest.raises(ConfigError, match=r"nowhere/home\.yaml: no such home file$"):
        load_home(tmp_path / "nowhere" / "home.yaml")
    with pytest.raises(ConfigError, match="did you mean the shipped home 'hrl_lab'"):
        load_home("hrl_lab.yaml")


def test_a_home_name_that_cannot_name_files_is_refused_at_its_line(tmp_path):
    """The home's name names store and result files: a '/' in it is a located error."""
    path = tmp_path / "home.yaml"
    path.write_text(LAB.replace("name: hrl_lab", "name: lab/two"))
    with pytest.raises(ConfigError) as info:
        load_home(path)
    assert info.value.line == 3 and "'name' 'lab/two' may hold only letters" in str(info.value)
    nameless = tmp_path / "my lab.yaml"
    nameless.write_text(LAB.replace("name: hrl_lab\n", ""))
    with pytest.raises(ConfigError, match="without a 'name' line it is the file's name"):
        load_home(nameless)


def test_evaluation_jobs_carry_the_home_file(tmp_path, monkeypatch):
    """The evaluation hands workers the file's absolute path (a relative --world too); the
    same file twice is one job, two files with one home name are refused."""
    from executive.evaluation import device_jobs
    path = _copy(tmp_path / "homes")
    monkeypatch.chdir(tmp_path)
    jobs = device_jobs(["homes/my_lab.yaml", str(path)])
    assert jobs == [(str(path.resolve()), "rocker_switch")]
    assert device_jobs(["hrl_lab"]) == [(str((HOMES_DIR / "hrl_lab.yaml").resolve()),
                                         "rocker_switch")]
    other = _copy(tmp_path / "elsewhere")
    with pytest.raises(ConfigError, match="home 'lab_copy' is also the name of"):
        device_jobs([str(path), str(other)])


def test_evaluate_runs_a_home_file_outside_the_shipped_homes(tmp_path, monkeypatch, capsys):
    """`executive.evaluate --world PATH` evaluates that file in a worker process; its results
    are named by the file's home name (which no shipped home has)."""
    from executive.evaluate import main
    _copy(tmp_path / "homes")
    monkeypatch.chdir(tmp_path)
    code = main(["--world", "homes/my_lab.yaml", "--image-size", "96x72", "--candidates", "60",
                 "--trials", "1", "--tries", "1", "--max-visits", "1", "--heldout", "0x0",
                 "--adapt-trials", "0", "--baselines", "none", "--no-pictures", "--jobs", "2",
                 "--out", str(tmp_path / "out")])
    assert code == 0, capsys.readouterr().err
    result = json.loads((tmp_path / "out" / "results" / "lab_copy__rocker_switch.json")
                        .read_text())
    assert result["home"] == "lab_copy" and "error" not in result
    assert (tmp_path / "out" / "stores" / "lab_copy__rocker_switch.sqlite").exists()


@pytest.mark.parametrize("verb", ["evaluate", "tour", "train", "run", "tune", "demo"])
def test_commands_say_which_home_file_is_missing_in_one_line(verb, tmp_path, capsys):
    """Every executive command with --world: a missing home file is one line and exit 2."""
    import importlib
    main = importlib.import_module(f"executive.{verb}").main
    missing = tmp_path / "no_such_home.yaml"
    args = ["--world", str(missing)]
    if verb in ("evaluate", "demo"):
        args += ["--out", str(tmp_path / "out")]
    if verb in ("tour", "train", "run"):
        args += ["--store", str(tmp_path / "store.sqlite")]
    if verb == "run":
        args.insert(0, "operate")
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: {missing}: no such home file"


def test_show_cli_takes_a_home_file(tmp_path, capsys):
    """`worlds.show PATH` draws the file's home, named by its home name."""
    from worlds.show import main
    path = _copy(tmp_path)
    assert main([str(path), "--out", str(tmp_path / "show"), "--size", "32x24"]) == 0
    assert sorted(p.name for p in (tmp_path / "show").glob("*.png")) == [
        "lab_copy_rocker_switch_light_off.png", "lab_copy_rocker_switch_light_on.png",
        "lab_copy_top.png"]
