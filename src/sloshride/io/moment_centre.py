"""Moments about the tank bottom centre from moments about another point (``datasets.<name>.moment_about``).

Tank frame: x along the tank axis, y lateral (the direction of the excitation), z up, origin O at the
bottom centre of the cross-section; the tank axis is at (y, z) = (0, R). The moment about O of a force
system with resultant F and moment M_C about C is (rigid-body transfer)

    M_O = M_C + (C - O) x F,   x-component:  M_x,O = M_x,C + (C_y - O_y) F_z - (C_z - O_z) F_y.

The force and moment components are the file's, so the file's y and z axes must be the tank frame's.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: Allowed words of `moment_about` besides a [y, z] point.
NAMED_CENTRES = ("bottom_centre", "axis")


def centre_in_tank_frame(moment_about: str | Sequence[float], axis_height: float) -> tuple[float, float]:
    """(y, z) of the point the moments are taken about: `bottom_centre` (0, 0), `axis` (0, axis_height) (R for
    the circle, `sloshride.tank.Tank.axis_height`) or a [y, z] point."""
    if isinstance(moment_about, str):
        if moment_about not in NAMED_CENTRES:
            raise ValueError(f"moment_about = {moment_about!r} is not allowed; allowed: "
                             f"{', '.join(NAMED_CENTRES)} or a point [y, z] in m (tank frame)")
        return (0.0, 0.0) if moment_about == "bottom_centre" else (0.0, float(axis_height))
    y, z = (float(v) for v in moment_about)
    return y, z


def moment_about_bottom_centre(moment_x: np.ndarray, force_y: np.ndarray, force_z: np.ndarray,
                               centre: tuple[float, float]) -> np.ndarray:
    """M_x,O = M_x,C + C_y F_z - C_z F_y (module docstring; O the origin, C = `centre` = (C_y, C_z))."""
    cy, cz = centre
    return np.asarray(moment_x, float) + cy * np.asarray(force_z, float) - cz * np.asarray(force_y, float)
