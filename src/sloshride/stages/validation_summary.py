"""Validation summary: pass/fail against the ``validation:`` thresholds and the one-page Markdown report.

The two checks of the validation stage (:mod:`sloshride.stages.validation_bench`, the free surface, paper
Eq. 13 and Table 6; :mod:`sloshride.stages.validation_equivalent`, the equivalent model against the
dataset's moments, Figs. 11-12) each turn their metrics into :class:`Check` rows with :func:`within`;
:func:`summary_markdown` states pass/fail of every check against the ``validation:`` thresholds of
config.yaml and lists the checks that could not run and why.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

#: How each dataset provenance (config.yaml `datasets.<name>.provenance`) is named in the outputs.
PROVENANCE_LABELS = {"synthetic": "SYNTHETIC (not CFD, not measured)", "cfd": "CFD", "measured": "measured"}


def within(values: np.ndarray, *, minimum: float | None = None, maximum: float | None = None) -> np.ndarray:
    """True where ``minimum <= value`` and ``|value| <= maximum`` (each if given); NaN never passes."""
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v)
    if minimum is not None:
        ok &= np.where(ok, v, -np.inf) >= minimum
    if maximum is not None:
        ok &= np.abs(np.where(ok, v, np.inf)) <= maximum
    return ok


@dataclass(frozen=True)
class Check:
    """One line of the summary: what was checked on which data, and whether it passed."""

    name: str
    data: str
    criterion: str
    passed: bool | None  # None: nothing could be assessed
    detail: str


def summary_markdown(*, dataset: str, dataset_config: Mapping, checks: Sequence[Check],
                     not_run: Sequence[tuple[str, str]], thresholds: Mapping, notes: Sequence[str] = ()) -> str:
    """One-page Markdown summary: every check with PASS/FAIL, the data it used, and the checks not run."""
    kind = dataset_config.get("provenance", "unknown")
    lines = [f"# Validation summary: dataset `{dataset}`", "",
             f"Data: {PROVENANCE_LABELS.get(kind, kind)}. "
             + " ".join(str(dataset_config.get("description", "")).split()), "",
             "Thresholds (config.yaml `validation:`): "
             + "; ".join(f"{k} {', '.join(f'{n} = {v}' for n, v in t.items())}" for k, t in thresholds.items()), "",
             "| check | data used | criterion | result | details |", "|---|---|---|---|---|"]
    for c in checks:
        result = "NOT ASSESSED" if c.passed is None else ("PASS" if c.passed else "FAIL")
        cells = [c.name, c.data, c.criterion, f"**{result}**", c.detail]
        lines.append("| " + " | ".join(cell.replace("|", "\\|") for cell in cells) + " |")
    if not checks:
        lines.append("| (none could run) | | | | |")
    if notes:
        lines += ["", "## Notes", ""] + [f"* {n}" for n in notes]
    lines += ["", "## Checks that could not run", ""]
    lines += [f"* **{name}**: {reason}" for name, reason in not_run] or ["* none"]
    return "\n".join(lines) + "\n"
