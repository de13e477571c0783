"""CSV and whitespace tables (a STAR-CCM+ or MATLAB export): one header line of column names."""

from __future__ import annotations

import shlex
from pathlib import Path

from .common import InputError, Table, numbers


def read_table(path: Path, lines: list[str]) -> Table:
    """Plain CSV or whitespace table with one header line; '#' lines are comments; rows with their line numbers."""
    start = next((i for i, ln in enumerate(lines) if ln.strip() and not ln.lstrip().startswith("#")), None)
    if start is None:
        raise InputError(path, "no header line with column names")
    header = lines[start]
    names = [n.strip().strip('"') for n in header.split(",")] if "," in header else shlex.split(header)
    table = Table(names, [], [], header="".join(lines[: start + 1]), header_line=start + 1)
    for i, line in enumerate(lines[start + 1 :], start=start + 2):
        if line.strip() and not line.lstrip().startswith("#"):
            table.rows.append(numbers(path, line, i, len(names)))
            table.lines.append(i)
    return table
