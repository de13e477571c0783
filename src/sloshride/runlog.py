"""Logging for workflow jobs: messages and uncaught tracebacks go to the rule's log file."""

from __future__ import annotations

import logging
import sys
from pathlib import Path


def configure(log_path: str | Path | None, *, level: int = logging.INFO) -> None:
    """Send log records (and any uncaught exception) to `log_path` and to stderr."""
    handlers: list[logging.Handler] = [logging.StreamHandler(sys.stderr)]
    if log_path:
        Path(log_path).parent.mkdir(parents=True, exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w"))
    logging.basicConfig(level=level, handlers=handlers, force=True,
                        format="%(asctime)s %(levelname)s %(name)s: %(message)s")

    def hook(exc_type, exc, tb):
        logging.getLogger("sloshride").error("job failed", exc_info=(exc_type, exc, tb))

    sys.excepthook = hook
