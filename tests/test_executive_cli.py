"""One `homeskills` command with every verb, --version, logging, tree-file limits, checks first."""
import importlib.metadata as metadata
import re
import subprocess
import sys

import pytest

from executive.__main__ import VERBS, _function
from executive.loader import parse_tree
from homeskills import __version__
from homeskills.errors import ConfigError
from skills.registry import SkillRegistry


def cli(*args, env=None, cwd=None, timeout=120):
    return subprocess.run([sys.executable, "-m", "executive", *args], capture_output=True,
                          text=True, timeout=timeout, env=env, cwd=cwd)


def test_python_m_executive_lists_every_verb_and_each_resolves():
    proc = cli()
    assert proc.returncode == 0
    listed = [line.split()[0] for line in proc.stdout.splitlines() if line.startswith("  ")]
    assert listed == list(VERBS)
    for verb in VERBS:
        assert callable(_function(verb)), verb


def test_the_homeskills_console_script_is_the_dispatcher_and_says_its_version():
    scripts = {ep.name: ep.value for ep in metadata.entry_points(group="console_scripts")}
    assert scripts["homeskills"] == "executive.__main__:main"
    assert cli("--version").stdout.strip() == f"homeskills {__version__}"
    assert cli("run", "--version").stdout.strip() == f"homeskills {__version__}"


def test_a_mistyped_verb_gets_one_line_with_a_suggestion():
    proc = cli("tarce")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "no verb 'tarce' — did you mean 'trace'?" in proc.stderr


def test_verbose_and_quiet_set_the_homeskills_logger(tmp_path):
    """-v shows debug lines on stderr, -q hides the informational ones."""
    out = tmp_path / "op.dot"
    loud = cli("-v", "show", "operate", "--out", str(out))
    assert loud.returncode == 0 and "debug: " in loud.stderr
    quiet = cli("-q", "store", "--store", str(tmp_path / "none.sqlite"))
    assert quiet.returncode == 2 and quiet.stderr.startswith("error: ")
    normal = cli("show", "operate")
    assert normal.returncode == 0 and normal.stderr == ""


def test_a_3000_deep_tree_is_one_line_not_a_recursion_error(tmp_path):
    path = tmp_path / "deep.yaml"
    path.write_text("tree: " + "{inverter: {child: " * 3000 + "{verify: {device: a, skill: b}}"
                    + "}}" * 3000 + "\n")
    proc = subprocess.run([sys.executable, "-m", "executive.run", str(path), "--check"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr[-400:]
    assert f"{path}:1:" in proc.stderr and "nested more than 200 levels" in proc.stderr


def test_a_5_mb_tree_file_is_refused_by_its_size(tmp_path):
    path = tmp_path / "big.yaml"
    path.write_text("tree:\n  verify: {device: a, skill: b, name: '" + "x" * 5_000_000 + "'}\n")
    proc = subprocess.run([sys.executable, "-m", "executive.run", str(path), "--check"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "the file is 5.0 MB; a task tree may be at most 1 MB" in proc.stderr


def test_run_checks_the_tree_before_it_opens_a_store_or_builds_the_world(tmp_path):
    """A bad tree: one line, and no store file (nor its folder) created."""
    tree = tmp_path / "bad.yaml"
    tree.write_text("tree:\n  operate: {device: orange_switch, skill: light_switch.dwn}\n")
    store = tmp_path / "new" / "store.sqlite"
    proc = subprocess.run([sys.executable, "-m", "executive.run", str(tree), "--store",
                           str(store)], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "did you mean 'light_switch.down'" in proc.stderr
    assert not store.parent.exists()


def test_a_broken_skill_plugin_is_called_broken_not_unknown(tmp_path):
    eps = [*metadata.entry_points(group="homeskills.skills"),
           metadata.EntryPoint("drawer.wipe", "no_such_module:Wipe", "homeskills.skills")]
    tree = tmp_path / "t.yaml"
    tree.write_text("tree:\n  operate: {device: d, skill: drawer.wipe}\n")
    with pytest.raises(ConfigError) as err:
        parse_tree(tree, registry=SkillRegistry(eps))
    text = str(err.value)
    assert "skill 'drawer.wipe' is installed but broken" in text and "did you mean" not in text
    assert "t.yaml:2:" in text


def test_a_mapping_for_skill_says_where_the_parameters_go_without_loader_types(tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text("tree:\n  operate: {device: d, skill: {name: rocker.on, params: {a: 1}}}\n")
    with pytest.raises(ConfigError) as err:
        parse_tree(tree)
    text = str(err.value)
    assert "Located" not in text and "its parameters go in 'params:'" in text


def test_operate_takes_the_skills_params_and_checks_them(tmp_path):
    """`params:` of operate reach the skill's Act node; an unknown one is named with a
    suggestion from the skill's declared parameters."""
    from executive.loader import load_tree
    from executive.wiring import load_home
    home, registry = load_home("aware_home"), SkillRegistry.discover()
    good = tmp_path / "good.yaml"
    good.write_text("tree:\n  operate: {device: orange_switch, skill: light_switch.down, "
                    "params: {speed: 0.1}}\n")
    root = load_tree(good, home=home, registry=registry)
    acts = [n for n in root.iterate() if type(n).__name__ == "Act"
            and n.config["skill"] == "light_switch.down"]
    assert acts and all(a.config["params"] == {"speed": 0.1} for a in acts)
    bad = tmp_path / "bad.yaml"
    bad.write_text("tree:\n  operate: {device: orange_switch, skill: light_switch.down, "
                   "params: {speeed: 0.1}}\n")
    with pytest.raises(ConfigError, match=r"'speeed' is not known to skill 'light_switch.down' "
                                          r"— did you mean 'speed'\?"):
        parse_tree(bad, home=home, registry=registry)


def test_skills_list_all_and_executive_plugins_read_every_group():
    """`python -m skills list --all` and `python -m executive plugins` show every group of
    homeskills.plugins.GROUPS, with the built-in nodes among them."""
    from homeskills.plugins import GROUPS
    listed = subprocess.run([sys.executable, "-m", "skills", "list", "--all"],
                            capture_output=True, text=True, timeout=120)
    plugins = cli("plugins")
    assert listed.returncode == 0 and plugins.returncode == 0, plugins.stderr
    for what, group in GROUPS.items():
        assert f"{what} — {group}:" in plugins.stdout
        if what != "skills":
            assert f"{what} ({group}):" in listed.stdout
    assert re.search(r"^\s+operate\s+homeskills \S+\s+executive.subtrees:OPERATE$", listed.stdout,
                     re.MULTILINE)
    assert "executive.subtrees:OPERATE" in plugins.stdout


def test_too_few_candidates_and_a_range_error_are_one_line_before_anything_opens(tmp_path):
    """--candidates 1 is an argument error; --set working_radius=-1 a one-line config error;
    neither writes the store."""
    store = tmp_path / "s.sqlite"
    proc = cli("tour", "--store", str(store), "--candidates", "1")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "argument --candidates: 1 candidates per capture are too few (at least 2)" \
        in proc.stderr
    proc = cli("tour", "--store", str(store), "--set", "working_radius=-1")
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1
    assert "working_radius must not be negative" in proc.stderr
    assert not store.exists()
