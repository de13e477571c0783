"""Spring-mass-damper equivalent model of lateral sloshing (paper Section 2.2, Fig. 5).

Conventions (``docs/model.md``): y lateral, heights above the tank bottom
O. A fixed mass m0 at height h0 moves with the tank; a sloshing mass m1 at
height h1 moves by y1 relative to it, on a spring k1 and damper c1. For a
tank lateral acceleration a(t):

``m1 (y1'' + a) + c1 y1' + k1 y1 = 0``                                  (Eq. 1 forced)

``M = -m0 h0 a + h1 (k1 y1 + c1 y1') + m1 g y1``                        (Eq. 4 corrected)

M is the moment of the liquid on the tank about O, positive when it tips
the tank towards +y. The paper's Eq. 4 (``m1 h1 y1'' + m1 g y1``) uses the
force *on* the mass instead of its reaction on the tank; its sign on the
h1 term is the opposite of the reaction's.

Two identification methods:

``paper``
    Eq. 10 with the correct algebra: omega and xi from B and C of the Eq. 9
    fit, Y0 and phi0 from the initial conditions the step leaves at its end
    (Eqs. 6-7 corrected), then m1 and h1 from A and D. Nothing bounds the
    result; it is reported with flags where it is unphysical.
``constrained``
    The equivalent model's whole simulated moment response (excitation
    phase included, where the data have it) is fitted to the data with
    0 <= m1 <= m_liquid, m0 = m_liquid - m1, 0 <= h0, h1 <= 2R, 0 <= xi < 1.
"""

from __future__ import annotations

from collections.abc import Mapping

import lmfit
import numpy as np
import xarray as xr
from scipy.interpolate import PchipInterpolator

from .. import GRAVITY, lti
from . import excitation
from .fitting import rotate_phase

#: Variable names and units of the equivalent-model parameters (results/parameters/<dataset>.nc).
PARAMETERS = {
    "natural_frequency": ("rad/s", "natural angular frequency of the sloshing mass, omega1 = sqrt(k1/m1)"),
    "damping_ratio": ("1", "damping ratio of the sloshing mass, xi1 = c1 / (2 m1 omega1)"),
    "sloshing_mass": ("kg", "sloshing mass m1"),
    "sloshing_height": ("m", "height of the sloshing mass above the tank bottom, h1"),
    "stiffness": ("N/m", "spring stiffness k1"),
    "damping": ("N s/m", "damper coefficient c1"),
    "fixed_mass": ("kg", "fixed (rigid) liquid mass m0"),
    "fixed_height": ("m", "height of the fixed mass above the tank bottom, h0"),
}


def sdof_response(time: np.ndarray, accel: np.ndarray, *, omega: float, xi: float,
                  hold: str = "foh") -> tuple[np.ndarray, np.ndarray]:
    """Relative displacement and velocity of ``y'' + 2 xi omega y' + omega^2 y = -a(t)`` from rest.

    Exact for the chosen input hold on the uniform grid `time` (see :mod:`sloshride.lti`).
    """
    a = np.array([[0.0, 1.0], [-omega**2, -2 * xi * omega]])
    b = np.array([[0.0], [-1.0]])
    ad, b0, b1 = lti.discretise(a, b, float(time[1] - time[0]), hold=hold)
    x = lti.simulate(ad, b0, b1, np.asarray(accel, dtype=float)[:, None])
    return x[:, 0], x[:, 1]


def moment_response(time: np.ndarray, accel: np.ndarray, *, omega: float, xi: float, m1: float, h1: float,
                    m0: float, h0: float, g: float = GRAVITY, hold: str = "foh") -> np.ndarray:
    """Moment of the equivalent model on the tank about O (N m), Eq. 4 corrected (module docstring)."""
    y, v = sdof_response(time, accel, omega=omega, xi=xi, hold=hold)
    return -m0 * h0 * np.asarray(accel) + m1 * h1 * (omega**2 * y + 2 * xi * omega * v) + m1 * g * y


def amplitude_phase(y0: float, v0: float, *, omega: float, xi: float) -> tuple[float, float]:
    """Eqs. 6-7 corrected: Y0 and phi0 of ``y = Y0 e^{-xi omega t} sin(omega_d t + phi0)``.

    ``Y0 sin phi0 = y0``, ``Y0 cos phi0 = (v0 + xi omega y0) / omega_d``.
    """
    wd = omega * np.sqrt(1 - xi**2)
    s, c = y0, (v0 + xi * omega * y0) / wd
    return float(np.hypot(s, c)), float(np.arctan2(s, c))


def free_decay_coefficients(*, omega: float, xi: float, m1: float, h1: float, Y0: float,
                            g: float = GRAVITY) -> dict[str, float]:
    """Eq. 10 corrected: Eq. 9 coefficients of the free decay of the equivalent model.

    Substituting ``y1 = Y0 e^{-xi w t} sin(w_d t + phi0)`` in the corrected Eq. 4
    with a = 0 (``M = -m1 h1 y1'' + m1 g y1``):
    ``A = m1 Y0 (g + h1 w^2 (1 - 2 xi^2))``, ``B = -xi w``, ``C = w sqrt(1 - xi^2)``,
    ``D = 2 m1 h1 Y0 xi w^2 sqrt(1 - xi^2)``.
    """
    root = np.sqrt(1 - xi**2)
    return {"A": m1 * Y0 * (g + h1 * omega**2 * (1 - 2 * xi**2)), "B": -xi * omega,
            "C": omega * root, "D": 2 * m1 * h1 * Y0 * xi * omega**2 * root}


def step_end_state(spec: Mapping, *, omega: float, xi: float, dt: float = 1e-4) -> tuple[float, float]:
    """State (y1, y1') of the unit sloshing oscillator at the end of a step excitation, from rest."""
    t_end = excitation.end_time(spec)
    n = max(int(round(t_end / dt)), 1)
    t = np.linspace(0.0, t_end, n + 1)
    a = excitation.acceleration(spec, t + 0.5 * (t[1] - t[0]))  # ZOH: value at mid-interval
    y, v = sdof_response(t, a, omega=omega, xi=xi, hold="zoh")
    return float(y[-1]), float(v[-1])


#: Flag of a ``paper`` inversion that divides by a damping ratio the fit does not resolve from zero.
SINGULAR = "singular"


def paper_method(coefficients: Mapping[str, float], *, phi0_fit: float, spec: Mapping, liquid_mass: float,
                 centroid_height: float, b_stderr: float = np.nan, g: float = GRAVITY
                 ) -> tuple[dict[str, float], list[str]]:
    """Invert Eq. 10 (corrected) for omega, xi, m1, h1 from the Eq. 9 coefficients.

    `coefficients` were fitted with phase `phi0_fit` and origin at the end of
    the step; they are rotated to the phase phi0 that the step's end state
    implies before inverting. m0 = m_liquid - m1; h0 is not in the free decay
    and comes from the static-moment condition ``m0 h0 + m1 h1 = m h_g``.

    ``m1 h1 = D / (2 Y0 xi omega^2 sqrt(1 - xi^2))`` divides by ``xi = -B / omega``: when ``|B|`` is not above
    its standard error `b_stderr` (the fit's), xi is zero within it, m1 and h1 are singular (any magnitude, either
    sign; at ``B`` on its bound 0 the digits are round-off) and the result is flagged :data:`SINGULAR`.
    """
    B, C = coefficients["B"], coefficients["C"]
    omega = float(np.hypot(B, C))
    xi = float(-B / omega)
    flags: list[str] = []
    if not 0 < xi < 1:
        return _params(omega, xi, np.nan, np.nan, liquid_mass, centroid_height), [f"xi = {xi:.3f} not in (0, 1)"]
    if abs(B) <= b_stderr:  # False for a NaN standard error (none known)
        flags.append(f"{SINGULAR}: B = 0 within its standard error {b_stderr:.2g} 1/s, and Eq. 10 divides by "
                     "xi = -B/omega: m1 and h1 undetermined")
    y0, v0 = step_end_state(spec, omega=omega, xi=xi)
    Y0, phi0 = amplitude_phase(y0, v0, omega=omega, xi=xi)
    A, D = rotate_phase(coefficients["A"], coefficients["D"], phi0_fit, phi0)
    m1h1 = D / (2 * Y0 * xi * omega**2 * np.sqrt(1 - xi**2))
    m1 = (A / Y0 - m1h1 * omega**2 * (1 - 2 * xi**2)) / g
    out = _params(omega, xi, m1, m1h1 / m1, liquid_mass, centroid_height)
    flags += _physical_flags(out, liquid_mass)
    return out, flags


def _params(omega: float, xi: float, m1: float, h1: float, liquid_mass: float, centroid_height: float,
            h0: float | None = None) -> dict[str, float]:
    m0 = liquid_mass - m1
    if h0 is None:
        h0 = (liquid_mass * centroid_height - m1 * h1) / m0 if m0 > 0 else np.nan
    return {"natural_frequency": omega, "damping_ratio": xi, "sloshing_mass": m1, "sloshing_height": h1,
            "stiffness": m1 * omega**2, "damping": 2 * xi * omega * m1, "fixed_mass": m0, "fixed_height": h0}


def _physical_flags(p: Mapping[str, float], liquid_mass: float, height_max: float | None = None) -> list[str]:
    flags = []
    if not 0 <= p["sloshing_mass"] <= liquid_mass:
        flags.append(f"m1 = {p['sloshing_mass']:.3g} kg outside [0, liquid mass {liquid_mass:.3g} kg]")
    for key, name in (("sloshing_height", "h1"), ("fixed_height", "h0")):
        value = p[key]
        if not np.isfinite(value) or value < 0 or (height_max is not None and value > height_max):
            flags.append(f"{name} = {value:.3g} m outside the tank")
    return flags


HEIGHTS = ("circular", "free")


def constrained_method(time: np.ndarray, moment: np.ndarray, *, spec: Mapping, liquid_mass: float,
                       centroid_height: float, radius: float, guess: Mapping[str, float],
                       options: Mapping | None = None, min_r2: float, g: float = GRAVITY, max_dt: float,
                       heights: str, wall: tuple[float, float] | None = None
                       ) -> tuple[dict[str, float], dict[str, float], list[str], float]:
    """Fit the equivalent model's simulated moment (from rest at t = 0) to the data.

    The model is simulated exactly (ZOH for the step, FOH for a harmonic) on a
    grid of at most `max_dt` that contains the data times, and compared at
    the data times only. h0 is fitted only when the data cover the
    excitation (a != 0 at some data time); otherwise it follows the static
    moment condition and a flag says so. `guess` holds
    ``natural_frequency`` and ``damping_ratio`` starting values.

    ``heights="circular"`` imposes what the circular wall implies (wall
    pressure acts through the circle's centre, so the inviscid moment about O
    is R times the lateral force): ``h0 = R`` and ``h1 = R - g / omega^2``;
    only omega, xi and m1 are fitted. For another section `wall` = (a1, z_M) gives the theory's wall-pressure
    arm ``a1 = h1 + g/omega^2`` and metacentre height ``z_M`` (:func:`sloshride.theory.section_fem.first_mode`),
    and the ties become ``h1 = a1 - g/omega^2``, ``h0 = (m z_M - m1 a1) / (m - m1)`` (a1 = z_M = R for the
    circle). Without it (``"free"``) a nearly undamped
    free decay fixes only ``m1 (g + h1 omega^2)`` and the excitation phase only
    ``m0 h0``: the heights trade off against m1 and end on their bounds.

    Returns (parameters, stderr, flags, r2).
    """
    opts = {"method": "least_squares", "loss": "linear", "ftol": 1e-8, "xtol": 1e-8, "max_nfev": 2000}
    opts.update(options or {})
    dt_data = float(np.median(np.diff(time)))
    n_sub = max(int(np.ceil(dt_data / max_dt - 1e-9)), 1)
    grid = np.arange(0.0, time[-1] + 0.5 * dt_data / n_sub, dt_data / n_sub)
    idx = np.clip(np.round(time / (dt_data / n_sub)).astype(int), 0, grid.size - 1)
    if heights not in HEIGHTS:
        raise ValueError(f"heights={heights!r} is not known; allowed: {', '.join(HEIGHTS)}")
    hold = excitation.hold(spec)
    # ZOH holds the mid-interval value, exact for a step whose edges lie on the grid
    accel = excitation.acceleration(spec, grid + (0.5 * dt_data / n_sub if hold == "zoh" else 0.0))
    h0_free = bool(np.any(excitation.acceleration(spec, time) != 0)) and heights == "free"

    def model(p: lmfit.Parameters) -> np.ndarray:
        v = p.valuesdict()
        full = moment_response(grid, accel, omega=v["omega"], xi=v["xi"], m1=v["m1"], h1=v["h1"],
                               m0=liquid_mass - v["m1"], h0=v["h0"], g=g, hold=hold)
        return full[idx]

    best = None
    starts = (0.1 * radius, radius, 1.8 * radius) if heights == "free" else (None,)
    for h1_start in starts:  # multi-start: the phase makes a free h1 multimodal
        params = _constrained_start(guess, liquid_mass, radius, h1_start, h0_free, g=g, wall=wall)
        result = lmfit.minimize(lambda p: model(p) - moment, params, method=opts["method"],
                                max_nfev=opts["max_nfev"], loss=opts["loss"], ftol=opts["ftol"],
                                xtol=opts["xtol"])
        if best is None or result.chisqr < best.chisqr:
            best = result
    result = best
    v = result.params.valuesdict()
    resid = model(result.params) - moment
    r2 = float(1 - np.sum(resid**2) / np.sum((moment - moment.mean()) ** 2))
    out = _params(v["omega"], v["xi"], v["m1"], v["h1"], liquid_mass, centroid_height,
                  h0=v["h0"] if h0_free or heights == "circular" else None)
    stderr = _constrained_stderr(result.params)
    flags = [] if result.success else ["not converged"]
    if not r2 >= min_r2:
        flags.append(f"poor fit: R^2 = {r2:.3f} < {min_r2}")
    if heights == "free" and not h0_free:
        flags.append("h0 not identifiable (data hold no excitation phase): static-moment condition used")
    flags += _bound_flags(result.params) + _physical_flags(out, liquid_mass, 2 * radius)
    return out, stderr, flags, r2


def _constrained_start(guess: Mapping[str, float], liquid_mass: float, radius: float, h1: float | None,
                       h0_free: bool, *, g: float, wall: tuple[float, float] | None = None) -> lmfit.Parameters:
    """Starting parameters; `h1` None ties h1 = R - g/omega^2 and h0 = R (circular wall), or the ties of
    the section's `wall` = (a1, z_M) (see :func:`constrained_method`)."""
    params = lmfit.Parameters()
    w0 = float(guess["natural_frequency"])
    params.add("omega", value=w0, min=0.2 * w0, max=5 * w0)
    params.add("xi", value=float(np.clip(guess["damping_ratio"], 0.01, 0.9)), min=0.0, max=0.99)
    params.add("m1", value=0.5 * liquid_mass, min=0.0, max=liquid_mass)
    if h1 is None:
        params.add("h1", expr=f"{radius!r} - {g!r} / omega**2")
    else:
        params.add("h1", value=h1, min=0.0, max=2 * radius)
    params.add("h0", value=radius, min=0.0, max=2 * radius, vary=h0_free)
    if h1 is None and wall is not None:
        arm, z_m = (float(v) for v in wall)
        params["h1"].set(expr=f"{arm!r} - {g!r} / omega**2")
        params["h0"].set(expr=f"({liquid_mass * z_m!r} - m1 * {arm!r}) / ({liquid_mass!r} - m1)")
    return params


def _constrained_stderr(p: lmfit.Parameters) -> dict[str, float]:
    def se(name: str) -> float:
        return float(p[name].stderr) if p[name].stderr is not None else np.nan

    m1, w, xi = p["m1"].value, p["omega"].value, p["xi"].value
    # first-order propagation to k1 = m1 w^2 and c1 = 2 xi w m1 (ignoring correlations)
    k_se = np.hypot(w**2 * se("m1"), 2 * m1 * w * se("omega"))
    c_se = 2 * np.sqrt((w * m1 * se("xi")) ** 2 + (xi * m1 * se("omega")) ** 2 + (xi * w * se("m1")) ** 2)
    return {"natural_frequency": se("omega"), "damping_ratio": se("xi"), "sloshing_mass": se("m1"),
            "sloshing_height": se("h1"), "stiffness": float(k_se), "damping": float(c_se),
            "fixed_mass": se("m1"), "fixed_height": se("h0") if p["h0"].vary else np.nan}


def _bound_flags(p: lmfit.Parameters) -> list[str]:
    flags = []
    for name in ("omega", "xi", "m1", "h1", "h0"):
        par = p[name]
        if par.vary and not par.expr and (np.isclose(par.value, par.min, rtol=1e-4, atol=1e-6)
                         or np.isclose(par.value, par.max, rtol=1e-4, atol=1e-6)):
            flags.append(f"{name} at its bound ({par.value:.4g})")
    return flags


def physical_flags(p: Mapping[str, float], liquid_mass: float, height_max: float) -> list[str]:
    """Reasons the parameter set `p` is not physically admissible in a tank of height `height_max`."""
    flags = _physical_flags(p, liquid_mass, height_max)
    if not 0 <= p["damping_ratio"] < 1:
        flags.append(f"xi = {p['damping_ratio']:.3g}: not an under-damped oscillator")
    return flags


def interpolate(params: xr.Dataset, method: str, fills: np.ndarray, liquid_mass: np.ndarray) -> xr.Dataset:
    """Parameters of `method` at `fills`, monotone (PCHIP) interpolation between identified fills.

    omega, xi, m1/m, h1 and h0 are interpolated; k1 = m1 omega^2, c1 = 2 xi omega m1 and m0 = m - m1
    are recomputed from them so the set stays consistent. ``interpolated`` is 1 where a fill was
    not identified. `liquid_mass` (kg, per fill in `fills`) comes from the tank geometry. A fill
    outside the identified range is an error; so is a method not in the file.
    """
    if method not in params.identification.values:
        raise ValueError(f"method {method!r} is not in the parameters file; "
                         f"available: {[str(m) for m in params.identification.values]}")
    p = params.sel({"identification": method})
    known = p.fill.values
    fills = np.asarray(fills, dtype=float)
    outside = (fills < known.min() - 1e-9) | (fills > known.max() + 1e-9)
    if outside.any():
        raise ValueError(f"fill {fills[outside][0]:.4g} is outside the identified range "
                         f"[{known.min():.4g}, {known.max():.4g}] of method {method!r}; extrapolation is not done")
    mass_ratio = p.sloshing_mass / p.liquid_mass

    def at(values: np.ndarray) -> np.ndarray:
        if known.size == 1:
            return np.full(fills.shape, float(values[0]))
        return PchipInterpolator(known, values)(fills)

    omega, xi, ratio = at(p.natural_frequency.values), at(p.damping_ratio.values), at(mass_ratio.values)
    h1, h0 = at(p.sloshing_height.values), at(p.fixed_height.values)
    mass = np.asarray(liquid_mass, dtype=float)
    out = xr.Dataset(coords={"fill": ("fill", fills, dict(params.fill.attrs))}, attrs=dict(params.attrs))
    m1 = ratio * mass
    for name, value in (("natural_frequency", omega), ("damping_ratio", xi), ("sloshing_mass", m1),
                        ("sloshing_height", h1), ("stiffness", m1 * omega**2), ("damping", 2 * xi * omega * m1),
                        ("fixed_mass", mass - m1), ("fixed_height", h0)):
        out[name] = ("fill", value, {"units": PARAMETERS[name][0], "long_name": PARAMETERS[name][1]})
    is_known = np.array([np.isclose(known, f, atol=1e-9).any() for f in fills])
    out["interpolated"] = ("fill", (~is_known).astype(np.int8),
                           {"units": "1",
                            "long_name": "1 where the parameters are interpolated (PCHIP) between identified fills"})
    out.attrs["parameter_method"] = method
    return out
