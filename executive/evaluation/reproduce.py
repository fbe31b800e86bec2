"""Whether two evaluation runs gave the same report: what differs between two ``--out`` folders.

Run-specific lines (the command, wall times, the timing table, store paths) are left out; every
table, every trial, every label count and every learning-curve point must agree. Used to show
that a sweep on a Dask cluster or a Ray runtime reports exactly what the local process pool does
with the same seed.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["comparable_result", "report_body", "differences"]

_RUN_SPECIFIC = ("timing", "store", "seconds")


def comparable_result(value: Any) -> Any:
    """A result with its run-specific fields (timings, store paths) removed, recursively."""
    if isinstance(value, dict):
        return {k: comparable_result(v) for k, v in value.items() if k not in _RUN_SPECIFIC}
    if isinstance(value, list):
        return [comparable_result(v) for v in value]
    return value


def report_body(report: str) -> list[str]:
    """``report.md`` without the command line, the wall time and the timing section."""
    body = report.split("## Timing (seconds)", 1)[0]
    lines = []
    for line in body.splitlines():
        if line.startswith("Command: "):
            continue
        if line.startswith("Settings: ") and " Wall time " in line:
            line = line.split(" Wall time ", 1)[0]
        lines.append(line)
    return lines


def differences(a: str | Path, b: str | Path) -> list[str]:
    """Everything that differs between the evaluation folders ``a`` and ``b`` (an empty list
    when their reports, summaries and per-device results agree)."""
    a, b = Path(a), Path(b)
    found: list[str] = []
    names_a = sorted(p.name for p in (a / "results").glob("*.json"))
    names_b = sorted(p.name for p in (b / "results").glob("*.json"))
    if names_a != names_b:
        found.append(f"results: {names_a} vs {names_b}")
    for name in sorted(set(names_a) & set(names_b)):
        ra = comparable_result(json.loads((a / "results" / name).read_text()))
        rb = comparable_result(json.loads((b / "results" / name).read_text()))
        for key in sorted(set(ra) | set(rb)):
            if ra.get(key) != rb.get(key):
                found.append(f"results/{name}: '{key}' differs")
    sa = json.loads((a / "summary.json").read_text())
    sb = json.loads((b / "summary.json").read_text())
    for key in sorted((set(sa) | set(sb)) - {"wall_s", "command"}):
        if sa.get(key) != sb.get(key):
            found.append(f"summary.json: '{key}' differs: {sa.get(key)!r} vs {sb.get(key)!r}")
    la = report_body((a / "report.md").read_text())
    lb = report_body((b / "report.md").read_text())
    if la != lb:
        first = next((i for i, (x, y) in enumerate(zip(la, lb)) if x != y), min(len(la), len(lb)))
        found.append(f"report.md differs from line {first + 1}: "
                     f"{la[first] if first < len(la) else '(end)'!r} vs "
                     f"{lb[first] if first < len(lb) else '(end)'!r}")
    return found
