"""Lateral tank excitations of the paper: the step of Eq. 14 and the harmonic motion of Eq. 15.

An excitation is described by a plain dict from config.yaml, e.g.
``{"type": "step", "acceleration": 5.0, "duration": 0.1}`` or
``{"type": "harmonic", "amplitude": 0.02, "frequency": 4.0}``.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

KINDS = ("step", "harmonic")


def step_acceleration(time: np.ndarray, *, acceleration: float, duration: float) -> np.ndarray:
    """Eq. 14: a = `acceleration` for 0 <= t < `duration`, else 0 (m/s^2)."""
    t = np.asarray(time, dtype=float)
    return np.where((t >= 0) & (t < duration), acceleration, 0.0)


def harmonic_acceleration(time: np.ndarray, *, amplitude: float, frequency: float) -> np.ndarray:
    """Acceleration of the displacement ``x = X sin(2 pi f t)`` (m/s^2).

    Eq. 15 gives the velocity ``v = 0.16 pi cos(8 pi t)``, i.e. X = 0.02 m and
    f = 4 Hz: ``a = -X (2 pi f)^2 sin(2 pi f t)``.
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
