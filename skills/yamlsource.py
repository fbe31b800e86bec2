"""YAML with positions, for the skill layer and above: see :mod:`homeskills.located`.

Kept so that ``from skills.yamlsource import LocatedDict, load_located`` goes on working; the
loader lives in ``homeskills`` because the schema mechanism (:mod:`homeskills.schema`), which
every layer uses, reads positions from it.
"""
from homeskills.located import LocatedDict, LocatedList, line_of, load_located, position_of

__all__ = ["LocatedDict", "LocatedList", "load_located", "line_of", "position_of"]
