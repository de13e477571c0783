"""Figures for each stage; one module per stage, functions take and return matplotlib Axes/Figures."""

#: Report figures must fit a laptop window when scaled to its width (tests/test_report.py, 1366 x 768): at most
#: this height / width.
MAX_ASPECT = 0.55


def report_figsize(width: float, height: float) -> tuple[float, float]:
    """Figure size (in): `width`, and `height` capped at :data:`MAX_ASPECT` x `width`."""
    return width, min(height, MAX_ASPECT * width)
