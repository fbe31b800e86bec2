"""Reproducing the paper's evaluation in simulation: trials, baselines, learning curves,
lifelong adaptation and a report with pictures (``python -m executive.evaluate``).

:func:`evaluate` runs every device (in parallel with joblib), :func:`write_report` turns the
per-device results into ``report.md`` and its tables.
"""
from executive.evaluation.config import EvalConfig
from executive.evaluation.parallel import evaluate, device_jobs
from executive.evaluation.report import write_report

__all__ = ["EvalConfig", "evaluate", "device_jobs", "write_report"]
