"""Synthetic reconstruction of the paper's moment histories from its Table 3.

The paper's Fluent exports are not public. Its Table 3 gives Eq. 9
coefficients A, B, C, D per fill but no phi0 and no time origin. We
reconstruct, and label as SYNTHETIC everywhere:

- the free decay only, ``t`` from the end of the step ``t0`` (0.1 s) to the
  paper's 5 s at its 0.01 s step: Eq. 9 says nothing about the excitation
  phase, so none is invented;
- Eq. 9 with time origin ``t0`` and the phase phi0 that the step leaves the
  equivalent oscillator in (omega, xi from B, C; Eqs. 6-7 corrected), so
  that the paper's recipe can be followed on it exactly;
- plus white Gaussian noise of standard deviation ``noise_fraction`` x the
  peak |M|, from a seed (per fill: ``seed + round(1000 fill)``).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from . import equivalent, excitation
from .fitting import damped_sinusoid


def reconstruct_moment(coefficients: Mapping[str, float], *, fill: float, spec: Mapping, dt: float,
                       end_time: float, noise_fraction: float, seed: int) -> tuple[np.ndarray, np.ndarray, float]:
    """Return (time, moment, phi0) of the synthetic free decay for one fill."""
    t0 = excitation.end_time(spec)
    B, C = coefficients["B"], coefficients["C"]
    omega = float(np.hypot(B, C))
    y0, v0 = equivalent.step_end_state(spec, omega=omega, xi=-B / omega)
    _, phi0 = equivalent.amplitude_phase(y0, v0, omega=omega, xi=-B / omega)
    n = int(round((end_time - t0) / dt))
    time = t0 + dt * np.arange(n + 1)
    clean = damped_sinusoid(time - t0, coefficients["A"], B, C, coefficients["D"], phi0)
    rng = np.random.default_rng(seed + int(round(1000 * fill)))
    noise = noise_fraction * np.abs(clean).max() * rng.standard_normal(time.size)
    return time, clean + noise, phi0
