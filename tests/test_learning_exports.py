"""Tests of the learning package's public names and its lazy imports."""
import subprocess
import sys
from pathlib import Path

import learning


def test_every_public_name_resolves():
    """Each name in learning.__all__ can be imported from the package."""
    for name in learning.__all__:
        assert getattr(learning, name) is not None


def test_errors_module_does_not_load_scikit_learn():
    """Importing the error modules (done by every layer) does not load scikit-learn or open3d."""
    code = ("import sys, homeskills.errors, learning.errors, perception.frame; "
            "print('sklearn' in sys.modules, 'open3d' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).resolve().parents[1]).stdout.split()
    assert out == ["False", "False"]
