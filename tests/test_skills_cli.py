"""``python -m skills list|show``: the table, the broken plugins, and the exit codes."""
from __future__ import annotations

import importlib.metadata as metadata
import io
import subprocess
import sys

from skills.__main__ import main
from skills.registry import ENTRY_POINT_GROUP, SkillRegistry


def registry_with_one_broken() -> SkillRegistry:
    eps = [metadata.EntryPoint("touch.on", "skills.testing:TouchOn", ENTRY_POINT_GROUP),
           metadata.EntryPoint("touch.off", "skills.testing:TouchOff", ENTRY_POINT_GROUP),
           metadata.EntryPoint("ghost.on", "no_such_plugin_module:GhostOn", ENTRY_POINT_GROUP)]
    return SkillRegistry(eps)


def run_cli(*argv: str) -> tuple[int, str]:
    out = io.StringIO()
    code = main(list(argv), registry=registry_with_one_broken(), out=out)
    return code, out.getvalue()


def test_list_shows_a_row_per_skill_and_the_broken_plugin():
    """list prints name, complement, sigma, source and parameter count, then the broken plugin."""
    code, text = run_cli("list")
    assert code == 0
    header, *rows = text.split("\n\n")[0].splitlines()
    assert header.split()[:2] == ["NAME", "COMPLEMENT"]
    assert [r.split()[:2] for r in rows] == [["touch.off", "touch.on"], ["touch.on", "touch.off"]]
    assert "0.020, 0.030, 0.030" in rows[0] and rows[0].rstrip().endswith("3")
    assert "broken plugins (1)" in text
    assert "ghost.on = no_such_plugin_module:GhostOn" in text
    assert "ModuleNotFoundError" in text


def test_strict_list_exits_1_when_something_is_broken():
    """list --strict exits 1 when a plugin is broken, 0 otherwise."""
    assert run_cli("list", "--strict")[0] == 1
    clean = SkillRegistry(metadata.EntryPoint(n, f"skills.testing:{c}", ENTRY_POINT_GROUP)
                          for n, c in (("touch.on", "TouchOn"), ("touch.off", "TouchOff")))
    assert main(["list", "--strict"], registry=clean, out=io.StringIO()) == 0


def test_show_prints_description_and_one_line_per_parameter():
    """show NAME prints the description and each parameter's describe() line."""
    code, text = run_cli("show", "touch.on")
    assert code == 0
    assert "complement: touch.off" in text and "Touch the top" in text
    assert "speed (number, default 0.2, range [0.01, 0.5]): reach speed in m/s" in text
    assert "parameters (3):" in text


def test_show_unknown_name_exits_2_with_suggestion(capsys):
    """show of an unknown name exits 2 and suggests the closest name."""
    code, _ = run_cli("show", "touch.of")
    assert code == 2
    assert "did you mean 'touch.off'" in capsys.readouterr().err


def test_module_runs_as_a_program():
    """`python -m skills list` runs against the installed metadata, exits 0 and lists the six
    built-in skills under its header."""
    done = subprocess.run([sys.executable, "-m", "skills", "list"], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].split()[:2] == ["NAME", "COMPLEMENT"], done.stdout
    listed = {line.split()[0] for line in lines[1:] if line.strip()}
    assert {"drawer.open", "drawer.close", "light_switch.up", "light_switch.down", "rocker.on",
            "rocker.off"} <= listed, done.stdout
