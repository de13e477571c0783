"""Expected response of the linear half-car to a two-track ISO 8608 road (random-vibration theory).

Where both tyres stay on the ground the half-car is linear, ``x' = A x + B u``, ``y = C x + D u``
(:class:`sloshride.vehicle.halfcar.HalfCarSystem`), and the road ``u = (z_L, z_R)`` is a stationary Gaussian
process with the one-sided cross-spectral matrix (Dodds and Robson 1973; Newland, *Random Vibrations*, ch. 7)::

    S(f) = G(f) [[1, gamma(f)], [gamma(f), 1]],   G(f) = Gd(n0) n0^2 u / (f^2 + (n00 u)^2)

(:func:`sloshride.vehicle.road.iso8608_temporal_psd`, the PSD of the corrected Eq. 25 that the time-domain roads
have) with the coherence ``gamma`` of the road stage: ``x K1(x)`` at ``n = f / u`` (isotropic), 0 (independent)
or a constant rho. Every output then has the one-sided PSD and variance

    G_y(f) = H(f) S(f) H(f)^H,   H(f) = C (j 2 pi f I - A)^-1 B + D,   sigma_y^2 = int_0^inf G_y(f) df,

the ISO 2631-1 weighted outputs with ``|W(f)|^2`` of the analytic weighting
(:func:`sloshride.vehicle.metrics.iso2631_weighting`, whose digital form the time-domain metrics use).

Quadrature (:func:`frequency_grid`): Gauss-Legendre panels of :data:`PANEL_ORDER` nodes between breakpoints on a
logarithmic grid (:data:`PANELS_PER_DECADE`) from ``LOW_FACTOR n00 u`` to ``max(HIGH_FREQUENCY, HIGH_FACTOR
f_max)``, refined around every lightly damped pole ``lambda`` of A at ``|Im lambda| / 2 pi + t |Re lambda| / 2 pi``
(:data:`RESONANCE_OFFSETS`); below the grid the integrand is taken constant, above it as ``f^-2`` (the tyre
load's direct term on the ``f^-2`` road; every other output falls faster). The relative error is below
:data:`QUADRATURE_RTOL` on every output (tests/test_spectral.py: Lyapunov equation of the augmented state space).
Derivation and accuracy: docs/model/spectral.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr

from . import metrics, road
from .halfcar import LINEAR_OUTPUTS, HalfCarSystem

#: Gauss-Legendre nodes per panel.
PANEL_ORDER = 6
#: Logarithmic breakpoints per decade of frequency.
PANELS_PER_DECADE = 3
#: Lowest frequency of the grid in units of the road's corner n00 u; below it the integrand is constant.
LOW_FACTOR = 1e-6
#: Highest frequency of the grid, Hz (at least HIGH_FACTOR times the fastest pole); above it the integrand ~ f^-2.
HIGH_FREQUENCY = 1e3
HIGH_FACTOR = 100.0
#: Breakpoints around a resonance f_k, in half-widths |Re lambda| / 2 pi from it.
RESONANCE_OFFSETS = (0.5, 1.0, 2.0, 4.0, 8.0, 16.0)
#: Stated relative accuracy of every variance: tested against the Lyapunov solution (worst measured 5.5e-8, slosh
#: damping ratios 0.001-0.3, speeds 0.5-20 m/s) and against a 4x finer rule on the isotropic road.
QUADRATURE_RTOL = 1e-6
#: Upper spatial frequency of ISO 8608's classification range, cycles/m: the road of the Rice rate of lift-off is
#: cut here (the tyre load's rate is unbounded on the non-differentiable road; the contact patch filters it).
ISO8608_N_MAX = 2.83
#: Euler-Mascheroni constant of Davenport's peak factor.
EULER_GAMMA = 0.5772156649015329

#: Weighted outputs: name -> (linear output, ISO 2631-1 weighting).
WEIGHTED_OUTPUTS = {"body_acceleration_wk": ("body_acceleration", "Wk"),
                    "roll_acceleration_we": ("roll_acceleration", "We")}
#: Outputs of :func:`output_psd`: the half-car's linear outputs, the weighted ones and the linearised LTR.
SPECTRAL_OUTPUTS = (*LINEAR_OUTPUTS, *WEIGHTED_OUTPUTS, "load_transfer_ratio")


@dataclass(frozen=True)
class TwoTrackRoad:
    """Two-track ISO 8608 road at speed u: ``G(f)`` and coherence ``gamma(f)`` of the road stage.

    `coherence` is ``"isotropic"`` (needs `track_width`), ``"independent"`` or a number rho in [0, 1], as in
    :func:`sloshride.vehicle.road.two_track_profiles`.
    """

    road_class: str
    speed: float
    coherence: str | float = "isotropic"
    track_width: float | None = None
    n00: float = road.DEFAULT_N00
    n0: float = road.ISO8608_N0

    def __post_init__(self) -> None:
        road.iso8608_gd0(self.road_class)  # clear error for a bad class
        kind, _ = road._coherence_kind(self.coherence)
        if kind == "isotropic" and self.track_width is None:
            raise ValueError("coherence='isotropic' needs track_width (m, the vehicle's halfcar.vehicle.track_width)")

    @property
    def corner(self) -> float:
        """Corner frequency ``n00 u`` of the temporal PSD, Hz."""
        return self.n00 * self.speed

    def psd(self, f: np.ndarray) -> np.ndarray:
        """``G(f)``, m^2/Hz, one track."""
        return road.iso8608_temporal_psd(f, self.road_class, self.speed, n00=self.n00, n0=self.n0)

    def gamma(self, f: np.ndarray) -> np.ndarray:
        """Left/right coherence at temporal frequency f (the real cross-spectrum / G)."""
        kind, rho = road._coherence_kind(self.coherence)
        if kind == "isotropic":
            return road.isotropic_coherence(np.asarray(f) / self.speed, self.track_width, n00=self.n00)
        return np.full(np.shape(f), rho)


def frequency_response(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, f: np.ndarray) -> np.ndarray:
    """``H(f) = C (j 2 pi f I - A)^-1 B + D``, shape (F, p, m), by modal decomposition ``A = V diag(lambda) V^-1``.

    ``H = sum_k (C v_k)(w_k B) / (s - lambda_k) + D``; a nearly defective A (eigenvector condition above 1e8) is
    solved directly at every frequency instead.
    """
    s = 2j * np.pi * np.asarray(f, dtype=float)
    lam, v = np.linalg.eig(a)
    if np.linalg.cond(v) > 1e8:
        eye = np.eye(a.shape[0])
        x = np.linalg.solve(s[:, None, None] * eye - a, np.broadcast_to(b, (s.size, *b.shape)).astype(complex))
        return c @ x + d
    cv, wb = c @ v, np.linalg.solve(v, b.astype(complex))
    modal = 1.0 / (s[:, None] - lam[None, :])
    return np.einsum("fk,pk,km->fpm", modal, cv, wb) + d


def active_state_space(system: HalfCarSystem) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C_out, D_out)`` on the moving states only (a frozen slosh coordinate and its rate removed)."""
    keep = np.concatenate([system.active, system.active])
    return (system.a[np.ix_(keep, keep)], system.b[keep], system.c_out[:, keep], system.d_out)


def frequency_grid(poles: np.ndarray, corner: float, *, order: int = PANEL_ORDER,
                   per_decade: int = PANELS_PER_DECADE) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Nodes f (Hz) and weights of the composite Gauss-Legendre rule, and the grid's ends (f_lo, f_hi).

    Breakpoints: ``per_decade`` per decade from ``LOW_FACTOR corner`` to ``f_hi = max(HIGH_FREQUENCY, HIGH_FACTOR
    max|lambda| / 2 pi)``, plus ``f_k +- t h_k`` for every pole with ``f_k = Im lambda / 2 pi > 0``,
    ``h_k = |Re lambda| / 2 pi`` and t in :data:`RESONANCE_OFFSETS`.
    """
    f_lo = LOW_FACTOR * corner
    f_hi = max(HIGH_FREQUENCY, HIGH_FACTOR * float(np.max(np.abs(poles), initial=0.0)) / (2 * np.pi))
    decades = np.log10(f_hi / f_lo)
    edges = [np.logspace(np.log10(f_lo), np.log10(f_hi), int(np.ceil(decades * per_decade)) + 1)]
    for lam in poles[poles.imag > 0]:
        fk, hk = lam.imag / (2 * np.pi), abs(lam.real) / (2 * np.pi)
        t = np.asarray(RESONANCE_OFFSETS)
        edges.append(fk + hk * np.concatenate([-t[::-1], [0.0], t]))
    e = np.unique(np.concatenate(edges))
    e = e[(e >= f_lo) & (e <= f_hi)]
    x, w = np.polynomial.legendre.leggauss(order)
    half, mid = np.diff(e) / 2, (e[1:] + e[:-1]) / 2
    return (mid[:, None] + half[:, None] * x).ravel(), (half[:, None] * w).ravel(), float(e[0]), float(e[-1])


def integrate(f: np.ndarray, w: np.ndarray, f_lo: float, f_hi: float, psd: np.ndarray) -> np.ndarray:
    """``int_0^inf psd df`` over the last axis: the rule, a constant below ``f_lo`` and ``c / f^2`` above ``f_hi``.

    The tails take their constants from the first and last node ``f_1``, ``f_F`` (``f`` is increasing):
    ``psd(f_1) f_lo`` and ``psd(f_F) f_F^2 / f_hi``.
    """
    return psd @ rule_weights(f, w, f_lo, f_hi)


def rule_weights(f: np.ndarray, w: np.ndarray, f_lo: float, f_hi: float) -> np.ndarray:
    """The weights of :func:`integrate`: Gauss-Legendre weights plus the tails on the first and last node."""
    out = np.array(w, dtype=float)
    out[0] += f_lo
    out[-1] += f[-1] ** 2 / f_hi
    return out


@dataclass(frozen=True)
class Spectra:
    """One-sided PSDs of :data:`SPECTRAL_OUTPUTS` on the quadrature nodes, and the rule to integrate them."""

    frequency: np.ndarray  # Hz
    weights: np.ndarray
    f_lo: float
    f_hi: float
    psd: Mapping[str, np.ndarray]  # name -> (F,), units^2 / Hz

    def variance(self, name: str, *, derivative: int = 0, max_frequency: float | None = None) -> float:
        """``int (2 pi f)^(2 derivative) G_y(f) df``, over ``f <= max_frequency`` if given (no upper tail then)."""
        g = self.psd[name] * (2 * np.pi * self.frequency) ** (2 * derivative)
        if max_frequency is None:
            return float(integrate(self.frequency, self.weights, self.f_lo, self.f_hi, g))
        return float(band_integral(self.frequency, self.weights, self.f_lo, g, max_frequency))


def band_integral(f: np.ndarray, w: np.ndarray, f_lo: float, g: np.ndarray, max_frequency: float) -> float:
    """``int_0^max_frequency g df``: the nodes up to it (the panel containing it split at its node) and the low tail.

    Exact up to the panel containing ``max_frequency``, where the rule is cut at the nearest node: the error is at
    most that panel's share, O(panel width / max_frequency) of the band's last part.
    """
    inside = f <= max_frequency
    return float(g[inside] @ w[inside] + g[0] * f_lo)


def response_rows(system: HalfCarSystem, f: np.ndarray) -> dict[str, np.ndarray]:
    """Rows ``(H_L, H_R)`` (F, 2) of the frequency response of every spectral output at frequencies `f`.

    The weighted rows carry the analytic ISO 2631-1 weighting ``|W(f)|`` (its phase does not enter a PSD); the
    load transfer ratio is linearised about the static loads ``F_s``::

        dLTR = (dF_R - dF_L) / (F_sL + F_sR) - (F_sR - F_sL) (dF_L + dF_R) / (F_sL + F_sR)^2.
    """
    h = frequency_response(*active_state_space(system), f)  # (F, p, 2)
    rows = {name: h[:, i] for i, name in enumerate(LINEAR_OUTPUTS)}
    for name, (base, weighting) in WEIGHTED_OUTPUTS.items():
        rows[name] = rows[base] * metrics.iso2631_weighting(f, weighting)[:, None]
    fl, fr = system.static_tyre_load
    total = fl + fr
    rows["load_transfer_ratio"] = ((rows["tyre_load_dynamic_right"] - rows["tyre_load_dynamic_left"]) / total
                                   - (fr - fl) * (rows["tyre_load_dynamic_left"] + rows["tyre_load_dynamic_right"])
                                   / total**2)
    return rows


def _auto_and_cross(rows: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``|H_L|^2 + |H_R|^2`` and ``2 Re(H_L conj(H_R))``, each (F, outputs) in the order of `rows`."""
    r = np.stack(list(rows.values()), axis=-1)  # (F, 2, p)
    return np.abs(r[:, 0]) ** 2 + np.abs(r[:, 1]) ** 2, 2 * (r[:, 0] * r[:, 1].conj()).real


def output_psd(system: HalfCarSystem, tracks: TwoTrackRoad, *, order: int = PANEL_ORDER,
               per_decade: int = PANELS_PER_DECADE) -> Spectra:
    """PSDs ``G_y = G (|H_L|^2 + |H_R|^2 + 2 gamma Re(H_L conj(H_R)))`` of every spectral output on the nodes."""
    f, w, f_lo, f_hi = frequency_grid(np.linalg.eigvals(active_state_space(system)[0]), tracks.corner,
                                      order=order, per_decade=per_decade)
    return Spectra(frequency=f, weights=w, f_lo=f_lo, f_hi=f_hi, psd=psd_at(system, tracks, f))


def psd_at(system: HalfCarSystem, tracks: TwoTrackRoad, f: np.ndarray) -> dict[str, np.ndarray]:
    """One-sided PSD (units^2/Hz) of every spectral output at frequencies `f` (Hz, > 0)."""
    rows = response_rows(system, np.asarray(f, dtype=float))
    auto, cross = _auto_and_cross(rows)
    psd = tracks.psd(f)[:, None] * (auto + tracks.gamma(f)[:, None] * cross)
    return dict(zip(rows, psd.T))


def variances_over_speeds(system: HalfCarSystem, road_class: str, speeds: np.ndarray, *,
                          coherence: str | float = "isotropic", track_width: float | None = None
                          ) -> dict[str, np.ndarray]:
    """Variance of every spectral output at each speed (n_speed,), from one frequency response of `system`.

    The rule of :func:`frequency_grid` for the slowest speed (lowest road corner) serves every speed (its grid
    reaches below each faster road's corner); only ``G`` and ``gamma`` change with the speed.
    """
    speeds = np.asarray(speeds, dtype=float)
    road_of = [TwoTrackRoad(road_class, float(u), coherence=coherence, track_width=track_width) for u in speeds]
    f, w, f_lo, f_hi = frequency_grid(np.linalg.eigvals(active_state_space(system)[0]),
                                      min(r.corner for r in road_of))
    rows = response_rows(system, f)
    auto, cross = _auto_and_cross(rows)
    g = np.stack([r.psd(f) for r in road_of])  # (n_speed, F)
    gamma = np.stack([r.gamma(f) for r in road_of])
    weights = rule_weights(f, w, f_lo, f_hi)
    var = (g * weights) @ auto + (g * gamma * weights) @ cross  # (n_speed, p)
    return dict(zip(rows, var.T))


def gaussian_exceedance(level: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """``P(y < -level) = Phi(-level / sigma)`` of a zero-mean Gaussian y: the fraction of time below ``-level``."""
    return ndtr(-np.asarray(level, dtype=float) / np.asarray(sigma, dtype=float))


def rice_rate(level: np.ndarray, sigma: np.ndarray, sigma_rate: np.ndarray) -> np.ndarray:
    """Rice's expected rate of down-crossings of ``-level``, 1/s: ``(sigma' / (2 pi sigma)) exp(-level^2 / 2 sigma^2)``.

    ``sigma'`` is the r.m.s. of the derivative; by symmetry it is also the rate of up-crossings of ``+level``.
    """
    return sigma_rate / (2 * np.pi * sigma) * np.exp(-0.5 * (np.asarray(level) / sigma) ** 2)


def davenport_peak_factor(crossings: np.ndarray) -> np.ndarray:
    """Expected largest ``|y| / sigma`` for ``N`` expected zero up-crossings of ``|y|``'s two sides (Davenport 1964).

    ``sqrt(2 ln N) + gamma_E / sqrt(2 ln N)``, from Poisson up-crossings of the levels ``+-x``; for a record of T s
    of a process with zero up-crossing rate ``nu0 = sigma' / (2 pi sigma)``, ``N = 2 nu0 T`` (both signs).
    Valid for N well above 1 (``N <= e`` is an error).
    """
    n = np.asarray(crossings, dtype=float)
    if np.any(n <= np.e):
        raise ValueError(f"Davenport's peak factor needs more than e expected crossings; got {n.min()!r}")
    root = np.sqrt(2 * np.log(n))
    return root + EULER_GAMMA / root


#: Expected r.m.s. indicators: name -> (output, or its stem for "worse side" left/right, units, long name).
RMS_INDICATORS = {
    "body_acceleration_rms": ("body_acceleration", "m/s^2", "r.m.s. body vertical acceleration"),
    "body_acceleration_wk_rms": ("body_acceleration_wk", "m/s^2",
                                 "ISO 2631-1 Wk-weighted r.m.s. body vertical acceleration"),
    "roll_acceleration_we_rms": ("roll_acceleration_we", "rad/s^2", "ISO 2631-1 We-weighted r.m.s. roll acceleration"),
    "roll_angle_rms": ("roll_angle", "rad", "r.m.s. roll angle"),
    "roll_rate_rms": ("roll_rate", "rad/s", "r.m.s. roll rate"),
    "suspension_deflection_rms": ("suspension_deflection", "m", "r.m.s. suspension deflection (worse side)"),
    "tyre_load_dynamic_rms": ("tyre_load_dynamic", "N", "r.m.s. dynamic tyre load (worse side)"),
    "load_transfer_ratio_rms": ("load_transfer_ratio", "1",
                                "r.m.s. load transfer ratio, linearised about the static loads"),
    "slosh_displacement_rms": ("slosh_displacement", "m", "r.m.s. slosh displacement"),
}


def rms_indicators(variances: Mapping[str, np.ndarray], static_tyre_load: float | np.ndarray
                   ) -> dict[str, tuple[np.ndarray, str, str]]:
    """:data:`RMS_INDICATORS` and ``relative_dynamic_tyre_load`` from output variances (worse side: the larger).

    `static_tyre_load` is each tyre's static load (the laterally centred body loads both alike).
    """
    sig = {name: np.sqrt(np.asarray(v, dtype=float)) for name, v in variances.items()}
    out = {}
    for name, (base, unit, long_name) in RMS_INDICATORS.items():
        value = np.maximum(sig[f"{base}_left"], sig[f"{base}_right"]) if base + "_left" in sig else sig[base]
        out[name] = (value, unit, long_name)
    out["relative_dynamic_tyre_load"] = (out["tyre_load_dynamic_rms"][0] / static_tyre_load, "1",
                                         "r.m.s. dynamic tyre load / static tyre load (about 1/3 is the usual limit)")
    return out


def expected_indicators(system: HalfCarSystem, tracks: TwoTrackRoad, *, duration: float,
                        rate_spatial_cutoff: float = ISO8608_N_MAX) -> dict[str, tuple[float, str, str]]:
    """Expected r.m.s. indicators (names of :func:`sloshride.stages.ride.indicators`) and linear lift-off estimates.

    Worse side = the larger of left and right. ``relative_dynamic_tyre_load`` is the worse r.m.s. over the static
    load. Linear-theory estimates of the nonlinear indicators, Gaussian response with the linear tyre:

    - ``tyre_lift_off_left/right``: ``P(F_dyn < -F_s)`` (:func:`gaussian_exceedance`), the expected fraction of
      time the tyre would pull;
    - ``lift_off_rate``: Rice's rate (:func:`rice_rate`) of lift-offs summed over both tyres, the tyre-load rate
      with the road cut at `rate_spatial_cutoff` cycles/m;
    - ``lift_off``: ``1 - exp(-rate T)``, the Poisson probability of a lift-off in a record of `duration` s;
    - ``roll_angle_peak``: Davenport's expected largest |roll| in `duration` s.
    """
    sp = output_psd(system, tracks)
    variances = {name: sp.variance(name) for name in sp.psd}
    sig = {name: np.sqrt(v) for name, v in variances.items()}
    static = system.static_tyre_load
    out = {name: (float(v), unit, long_name)
           for name, (v, unit, long_name) in rms_indicators(variances, static[0]).items()}
    tyre = np.array([sig["tyre_load_dynamic_left"], sig["tyre_load_dynamic_right"]])
    cut = rate_spatial_cutoff * tracks.speed
    rates = []
    for i, side in enumerate(("left", "right")):
        out[f"tyre_lift_off_{side}"] = (float(gaussian_exceedance(static[i], tyre[i])), "1",
                                        f"expected fraction of the time the {side} tyre load would be negative "
                                        "(Gaussian linear response, P(F_dyn < -F_static))")
        rate_sigma = np.sqrt(sp.variance(f"tyre_load_dynamic_{side}", derivative=1, max_frequency=cut))
        rates.append(float(rice_rate(static[i], tyre[i], rate_sigma)))
    out["lift_off_rate"] = (sum(rates), "1/s",
                            f"Rice's expected rate of lift-offs, both tyres (road cut at {rate_spatial_cutoff:g} "
                            "cycles/m for the load rate)")
    out["lift_off"] = (float(-np.expm1(-sum(rates) * duration)), "1",
                       f"probability of a lift-off within {duration:g} s (Poisson lift-offs at the Rice rate)")
    nu0 = sig["roll_rate"] / (2 * np.pi * sig["roll_angle"])
    out["roll_angle_peak"] = (float(sig["roll_angle"] * davenport_peak_factor(2 * nu0 * duration)), "rad",
                              f"expected largest |roll angle| in {duration:g} s (Davenport peak factor)")
    return out
