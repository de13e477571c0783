"""Pieces every reader shares: the error type, a file's metadata, the parsed table, number parsing."""

from __future__ import annotations

import copy
from dataclasses import dataclass, field, fields
from pathlib import Path


class InputError(ValueError):
    """Bad input file: the message names the file, the line (if any) and the problem."""

    def __init__(self, path: str | Path, problem: str, line: int | None = None) -> None:
        where = f"{path}, line {line}" if line is not None else f"{path}"
        super().__init__(f"{where}: {problem}")


@dataclass(kw_only=True)
class FileMetadata:
    """What a file says besides its numbers; a parsed :class:`Table` and the resolved ``History`` both carry it.

    `header` is the header text and `header_line` the line naming the columns (for messages); `aliases` maps
    other accepted column names to the file's (the OpenFOAM readers' pre-canonical names, e.g. ``total_x``);
    `kind` is ``"moment"``, ``"force"``, ``"forces"`` (both) or None where the format does not say; `centre`
    the centre of moments the header names; `generation` the format variant (e.g. OpenFOAM ``esi-grouped``);
    `notes` the reader's decisions.
    """

    header: str = ""
    aliases: dict[str, str] = field(default_factory=dict)
    kind: str | None = None
    centre: tuple[float, ...] | None = None
    generation: str = ""
    notes: list[str] = field(default_factory=list)
    header_line: int | None = None

    def metadata(self) -> dict[str, object]:
        """The :class:`FileMetadata` fields as keyword arguments (containers copied), to pass it on."""
        return {f.name: copy.copy(getattr(self, f.name)) for f in fields(FileMetadata)}


@dataclass
class Table(FileMetadata):
    """Rows of numbers read from one file, with the line number of each row, and the file's metadata."""

    columns: list[str]
    rows: list[list[float]]
    lines: list[int]


def numbers(path: Path, text: str, lineno: int, expected: int | None) -> list[float]:
    """The numbers of one data row (commas or whitespace); `expected` of them, if given."""
    try:
        values = [float(tok) for tok in text.replace(",", " ").split()]
    except ValueError:
        raise InputError(path, f"cannot read numbers from {text.strip()[:60]!r}", lineno) from None
    if expected is not None and len(values) != expected:
        raise InputError(path, f"{len(values)} columns, expected {expected} (mixed column counts)", lineno)
    return values
