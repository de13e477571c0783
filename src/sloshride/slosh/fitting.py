"""Fit of the paper's damped-sinusoid moment form (Eq. 9) with lmfit.

Eq. 9 reads ``M = A e^{Bt} sin(Ct + phi0) + D e^{Bt} cos(Ct + phi0)``. With
``phi0`` free it is not identifiable: ``A sin(x + phi0) + D cos(x + phi0)``
is a single sinusoid of amplitude ``sqrt(A^2 + D^2)``, so any change of
``phi0`` is undone by a rotation of (A, D) and the Jacobian is singular.
This module therefore fits A, B, C, D with ``phi0`` *fixed* (default 0)
and the time origin at the end of the excitation, ``t' = t - t0``. The
coefficients for any other ``phi0`` follow exactly from
:func:`rotate_phase`; the parameter stage uses that to bring them to the
phase the equivalent model's initial conditions imply (Eqs. 6-7).

Fit options mirror the paper's Table 2 (MATLAB Curve Fitting):
trust-region nonlinear least squares -> ``least_squares`` (method ``trf``),
robust "LAR" (least absolute residuals) -> the ``soft_l1`` loss (a smooth
L1), TolFun -> ``ftol``, TolX -> ``xtol``, MaxFunEvals -> ``max_nfev``.
DiffMinChange/DiffMaxChange have no lmfit counterpart.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import lmfit
import numpy as np

COEFFICIENTS = ("A", "B", "C", "D")


def damped_sinusoid(t: np.ndarray, A: float, B: float, C: float, D: float, phi0: float = 0.0) -> np.ndarray:
    """Eq. 9: ``A e^{Bt} sin(Ct + phi0) + D e^{Bt} cos(Ct + phi0)`` (t from the time origin)."""
    x = C * t + phi0
    return np.exp(B * t) * (A * np.sin(x) + D * np.cos(x))


def rotate_phase(A: float, D: float, phi_from: float, phi_to: float) -> tuple[float, float]:
    """Express ``A sin(x + phi_from) + D cos(x + phi_from)`` as ``A' sin(x + phi_to) + D' cos(x + phi_to)``.

    With ``delta = phi_from - phi_to``: ``A' = A cos(delta) - D sin(delta)``,
    ``D' = A sin(delta) + D cos(delta)``.
    """
    delta = phi_from - phi_to
    return A * np.cos(delta) - D * np.sin(delta), A * np.sin(delta) + D * np.cos(delta)


def initial_guess(t: np.ndarray, m: np.ndarray) -> dict[str, float]:
    """Starting values: C from the spectrum peak, B from a log-linear fit of the peaks, A and D linear.

    Given B and C, Eq. 9 is linear in A and D, which a least-squares solve gives.
    """
    dt = np.median(np.diff(t))
    spectrum = np.abs(np.fft.rfft(m - m.mean(), n=8 * m.size))
    freqs = np.fft.rfftfreq(8 * m.size, dt)
    c = 2 * np.pi * freqs[1 + np.argmax(spectrum[1:])]
    peaks = np.flatnonzero((np.abs(m[1:-1]) > np.abs(m[:-2])) & (np.abs(m[1:-1]) >= np.abs(m[2:]))) + 1
    peaks = peaks[np.abs(m[peaks]) > 1e-3 * np.abs(m).max()]
    b = np.polyfit(t[peaks], np.log(np.abs(m[peaks])), 1)[0] if peaks.size >= 2 else -0.1 * c
    b = min(b, -1e-3 * c)
    basis = np.column_stack([np.exp(b * t) * np.sin(c * t), np.exp(b * t) * np.cos(c * t)])
    a, d = np.linalg.lstsq(basis, m, rcond=None)[0]
    return {"A": float(a), "B": float(b), "C": float(c), "D": float(d)}


@dataclass
class FitResult:
    """Outcome of one Eq. 9 fit; `flags` lists every reason not to trust it (empty = good)."""

    values: dict[str, float]
    stderr: dict[str, float]
    phi0: float
    t0: float
    r2: float
    rmse: float
    nrmse: float
    converged: bool
    flags: list[str] = field(default_factory=list)
    message: str = ""

    @property
    def ok(self) -> bool:
        """True when no flag was raised."""
        return not self.flags


def fit_moment(time: np.ndarray, moment: np.ndarray, *, t0: float, phi0: float = 0.0,
               options: Mapping | None = None, min_r2: float) -> FitResult:
    """Fit Eq. 9 to the free decay ``t >= t0`` of a moment history.

    Parameters
    ----------
    time, moment : arrays (s, N m)
    t0 : time origin of Eq. 9, the end of the excitation (s)
    phi0 : fixed phase (rad); see the module docstring
    options : ``method``, ``loss``, ``ftol``, ``xtol``, ``max_nfev`` (Table 2 mapped to lmfit)
    min_r2 : below this R^2 the fit is flagged "poor"
    """
    opts = {"method": "least_squares", "loss": "soft_l1", "ftol": 1e-6, "xtol": 1e-6, "max_nfev": 600}
    opts.update(options or {})
    sel = time >= t0 - 1e-12
    t, m = time[sel] - t0, moment[sel]
    if t.size < 8:
        raise ValueError(f"only {t.size} samples at t >= t0 = {t0} s; Eq. 9 needs the free decay")
    model = lmfit.Model(damped_sinusoid)
    params = model.make_params(**initial_guess(t, m), phi0=phi0)
    params["phi0"].set(vary=False)
    params["B"].set(max=0.0)
    params["C"].set(min=0.0)
    kws = {"loss": opts["loss"], "ftol": opts["ftol"], "xtol": opts["xtol"]}
    result = model.fit(m, params, t=t, method=opts["method"], max_nfev=opts["max_nfev"], fit_kws=kws)
    resid = m - result.best_fit
    rmse = float(np.sqrt(np.mean(resid**2)))
    r2 = float(1 - np.sum(resid**2) / np.sum((m - m.mean()) ** 2))
    values = {k: float(result.params[k].value) for k in COEFFICIENTS}
    stderr = {k: float(result.params[k].stderr) if result.params[k].stderr is not None else np.nan
              for k in COEFFICIENTS}
    flags = _quality_flags(result.success, r2, min_r2, values, stderr)
    return FitResult(values, stderr, phi0, t0, r2, rmse, rmse / float(np.ptp(m)), bool(result.success),
                     flags, str(result.message))


def _quality_flags(success: bool, r2: float, min_r2: float, values: dict, stderr: dict) -> list[str]:
    flags = []
    if not success:
        flags.append("not converged")
    if not r2 >= min_r2:
        flags.append(f"poor fit: R^2 = {r2:.3f} < {min_r2}")
    if values["B"] >= 0:
        flags.append("no decay: B >= 0")
    if not np.isfinite(stderr["C"]) or stderr["C"] > 0.5 * abs(values["C"]):
        flags.append(f"C poorly determined (stderr {stderr['C']:.3g})")
    # B = -xi omega: a nearly undamped decay has a large relative but a small absolute error;
    # flag it only when the damping ratio itself is uncertain by more than 0.01
    if not np.isfinite(stderr["B"]) or (stderr["B"] > 0.5 * abs(values["B"]) and stderr["B"] > 0.01 * values["C"]):
        flags.append(f"B poorly determined (stderr {stderr['B']:.3g})")
    return flags
