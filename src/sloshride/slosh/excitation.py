"""Lateral tank excitations of the paper: the step of Eq. 14 and the harmonic motion of Eq. 15.

An excitation is described by a plain dict from config.yaml, e.g.
``{"type": "step", "acceleration": 5.0, "duration": 0.1}`` or
``{"type": "harmonic", "amplitude": 0.02, "frequency": 4.0}``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

KINDS = ("step", "harmonic")


def step_acceleration(time: np.ndarray, *, acceleration: float, duration: float,
                      include_end: bool = False) -> np.ndarray:
    """Eq. 14: a = `acceleration` for 0 <= t < `duration`, else 0 (m/s^2).

    The pulse is half-open, so a zero-order hold of samples every ``dt`` (``duration`` a multiple of ``dt``)
    carries the impulse ``acceleration x duration`` exactly. ``include_end=True`` gives ``t = duration`` the
    step value (the left limit): what a solver that samples the acceleration at the end of each time step
    (interFoam's implicit Euler) must see there for the same impulse; the CFD table and its log check use it.
    """
    t = np.asarray(time, dtype=float)
    inside = (t <= duration) if include_end else (t < duration)
    return np.where((t >= 0) & inside, float(acceleration), 0.0)


def harmonic_acceleration(time: np.ndarray, *, amplitude: float, frequency: float) -> np.ndarray:
    """Eq. 15: acceleration of the displacement ``x = X sin(2 pi f t)``, ``a = -X (2 pi f)^2 sin(2 pi f t)``.

    Eq. 15 gives the velocity ``v = X w cos(w t)`` (``0.16 pi cos 8 pi t``: X = 0.02 m, f = 4 Hz); the
    tank-frame acceleration is ``dv/dt``. The tank's initial velocity does not enter the tank-frame problem.
    """
    w = 2 * np.pi * frequency
    return -amplitude * w**2 * np.sin(w * np.asarray(time, dtype=float))


def acceleration(spec: Mapping, time: np.ndarray) -> np.ndarray:
    """Tank lateral acceleration history (m/s^2) for the excitation `spec`."""
    kind = spec.get("type")
    if kind == "step":
        return step_acceleration(time, acceleration=spec["acceleration"], duration=spec["duration"])
    if kind == "harmonic":
        return harmonic_acceleration(time, amplitude=spec["amplitude"], frequency=spec["frequency"])
    raise ValueError(f"excitation type {kind!r} is not known; allowed: {', '.join(KINDS)}")


def hold(spec: Mapping) -> str:
    """Input hold that makes the discretised response exact (step) or second-order (harmonic)."""
    return "zoh" if spec.get("type") == "step" else "foh"


def end_time(spec: Mapping) -> float:
    """Time (s) at which the forcing ends: the step's duration; 0 for a continuing harmonic."""
    return float(spec["duration"]) if spec.get("type") == "step" else 0.0
