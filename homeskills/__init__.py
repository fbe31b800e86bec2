"""homeskills: the pieces every layer shares — the version, the error base, the schema mechanism.

The layers (``executive`` → ``skills`` → ``perception`` → ``learning``, and ``worlds``) all sit
on top of this package; it imports none of them.
"""
from __future__ import annotations

__all__ = ["__version__"]

try:
    from importlib.metadata import PackageNotFoundError, version as _version
    __version__ = _version("homeskills")
except PackageNotFoundError:        # running from a source tree that was never installed
    __version__ = "0+unknown"
