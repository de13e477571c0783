"""Ride-comfort and roll-stability indicators for simulated time histories.

ISO 2631-1:1997 frequency weightings (Annex A; parameters as in ISO 8041),
weighted r.m.s. and vibration dose value, the Annex C comfort scale, the load
transfer ratio, a settling time and a cross-correlation lag.

Time-series functions work along the last axis (time) and broadcast over the
leading axes, so an array shaped ``(scenario, time)`` gives one value per
scenario. Derivations and accuracy figures: ``docs/model/road-metrics.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike
from scipy.fft import irfft, next_fast_len, rfft
from scipy.signal import bilinear, sosfilt

#: Quality factor of the band-limiting Butterworth high- and low-pass, Q1 = Q2.
BAND_LIMIT_Q = 1.0 / np.sqrt(2.0)


@dataclass(frozen=True)
class WeightingParameters:
    """Corner frequencies (Hz) and quality factors of an ISO 2631-1 weighting.

    ``f5 = f6 = None`` means no upward step (Wd, We).
    """

    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float | None = None
    q5: float | None = None
    f6: float | None = None
    q6: float | None = None


#: ISO 2631-1:1997 Table A.2 (= ISO 8041 Table 3.1 of the Larson Davis HVM200 manual).
ISO2631_WEIGHTINGS = MappingProxyType({
    "Wk": WeightingParameters(f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63,
                              f5=2.37, q5=0.91, f6=3.35, q6=0.91),  # vertical
    "Wd": WeightingParameters(f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63),  # horizontal
    "We": WeightingParameters(f1=0.4, f2=100.0, f3=1.0, f4=1.0, q4=0.63),  # rotational
})

#: ISO 2631-1:1997 Annex C comfort reactions: (lower, upper, label), m/s^2.
#: The ranges overlap on purpose; the first is open below, the last above.
COMFORT_SCALE = (
    (0.0, 0.315, "not uncomfortable"),
    (0.315, 0.63, "a little uncomfortable"),
    (0.5, 1.0, "fairly uncomfortable"),
    (0.8, 1.6, "uncomfortable"),
    (1.25, 2.5, "very uncomfortable"),
    (2.0, np.inf, "extremely uncomfortable"),
)


def weighting_parameters(weighting: str) -> WeightingParameters:
    """Parameters of ``"Wk"``, ``"Wd"`` or ``"We"``; ``ValueError`` otherwise."""
    try:
        return ISO2631_WEIGHTINGS[weighting]
    except (KeyError, TypeError):
        raise ValueError(f"weighting={weighting!r} is not implemented; "
                         f"allowed: {', '.join(ISO2631_WEIGHTINGS)}") from None


def iso2631_weighting(frequency_hz: ArrayLike, weighting: str) -> np.ndarray:
    """Magnitude ``|H(j 2 pi f)|`` of an ISO 2631-1 frequency weighting.

    ``H = Hh Hl Ht Hs`` (ISO 2631-1:1997 Eqs. A.1-A.4), ``w_i = 2 pi f_i``::

        Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)                    high-pass
        Hl = w2^2 / (s^2 + w2 s / Q2 + w2^2)                   low-pass
        Ht = (1 + s / w3) / (1 + s / (Q4 w4) + s^2 / w4^2)     a-v transition
        Hs = (w5 / w6)^2 (1 + s / (Q5 w5) + s^2 / w5^2)
                         / (1 + s / (Q6 w6) + s^2 / w6^2)      upward step (Wk)

    with ``Q1 = Q2 = 1/sqrt(2)``.

    >>> round(float(iso2631_weighting(6.3, "Wk")), 3)  # ISO 2631-1 Table 3: 1.054
    1.054
    """
    s = 2j * np.pi * np.asarray(frequency_hz, dtype=float)
    h = np.ones_like(s)
    for num, den, _ in _analog_sections(weighting_parameters(weighting)):
        h *= np.polyval(num, s) / np.polyval(den, s)
    return np.abs(h)


def weighting_sos(weighting: str, dt: float) -> np.ndarray:
    """Digital ISO 2631-1 weighting as second-order sections (``scipy.signal`` format).

    Each analog section of :func:`iso2631_weighting` is mapped by the bilinear
    transform pre-warped at its own corner (w1, w2, w4 and sqrt(w5 w6)), so
    the digital response is exact at those frequencies. Magnitude error
    against the analog definition for ``dt = 1 ms``: at most 0.13 % up to
    20 Hz, 0.4 % up to 40 Hz, 1.4 % (0.12 dB) at 80 Hz; it scales as ``dt^2``.

    Parameters
    ----------
    weighting : str
        ``"Wk"``, ``"Wd"`` or ``"We"``.
    dt : float
        Sampling interval, s; the Nyquist frequency must exceed f2 = 100 Hz,
        i.e. ``dt < 5 ms``.
    """
    return _weighting_sos(weighting, float(dt)).copy()


@lru_cache(maxsize=32)
def _weighting_sos(weighting: str, dt: float) -> np.ndarray:
    """:func:`weighting_sos`, designed once per (weighting, dt); callers get a copy."""
    params = weighting_parameters(weighting)
    fs = 1.0 / _positive(dt, "dt")
    if fs / 2.0 <= params.f2:
        raise ValueError(f"dt={dt!r} s puts the Nyquist frequency at or below the "
                         f"{params.f2} Hz band limit; allowed: dt < {1 / (2 * params.f2)} s")
    rows = []
    for num, den, w0 in _analog_sections(params):
        # pre-warp: H(s k) with k = w0 / (2 fs tan(w0 / (2 fs))) maps w0 exactly
        powers = (w0 / (2.0 * fs * np.tan(w0 / (2.0 * fs)))) ** np.array([2, 1, 0])
        b, a = bilinear(np.asarray(num) * powers, np.asarray(den) * powers, fs=fs)
        b, a = np.pad(b, (3 - b.size, 0)), np.pad(a, (3 - a.size, 0))
        rows.append(np.concatenate([b, a]) / a[0])
    return np.array(rows)


def weighted_signal(signal: ArrayLike, dt: float, weighting: str, *, axis: int = -1) -> np.ndarray:
    """Frequency-weighted signal, filtered causally from rest by :func:`weighting_sos`.

    The filter starts from zero state: the 0.4 Hz high-pass decays as
    ``exp(-1.78 t)``, so a signal that does not start near zero carries a
    transient of a few seconds.
    """
    return sosfilt(weighting_sos(weighting, dt), np.asarray(signal, dtype=float), axis=axis)


def rms(signal: ArrayLike, *, axis: int = -1) -> np.ndarray:
    """Root mean square ``sqrt(mean(x^2))`` along ``axis``."""
    x = np.moveaxis(np.asarray(signal, dtype=float), axis, -1)
    return np.sqrt(_sum_of_squares(x) / x.shape[-1])


def peak(signal: ArrayLike, *, axis: int = -1) -> np.ndarray:
    """Peak magnitude ``max |x|`` along ``axis``."""
    x = np.asarray(signal, dtype=float)
    return np.maximum(np.max(x, axis=axis), -np.min(x, axis=axis))  # = max |x|, without an |x| copy


def weighted_rms(signal: ArrayLike, dt: float, weighting: str, *, axis: int = -1) -> np.ndarray:
    """Weighted r.m.s. acceleration ``a_w`` (ISO 2631-1 Eq. 1), m/s^2."""
    return rms(weighted_signal(signal, dt, weighting, axis=axis), axis=axis)


def vdv(signal: ArrayLike, dt: float, weighting: str | None, *, axis: int = -1) -> np.ndarray:
    """Vibration dose value ``(integral a_w(t)^4 dt)^(1/4)`` (ISO 2631-1 Eq. 9), m/s^1.75.

    The integral is the rectangle rule ``dt sum a_w^4``. ``weighting=None``
    takes ``signal`` as already weighted.
    """
    aw = np.asarray(signal, dtype=float) if weighting is None else \
        weighted_signal(signal, dt, weighting, axis=axis)
    aw2 = np.moveaxis(aw, axis, -1) ** 2  # a_w^4 = (a_w^2)^2: squares, never the slow float power
    return (_positive(dt, "dt") * _sum_of_squares(aw2)) ** 0.25


def comfort_label(aw: ArrayLike) -> str | np.ndarray:
    """ISO 2631-1 Annex C comfort reaction to a weighted r.m.s. acceleration.

    The standard's ranges overlap; a value in an overlap gets both labels,
    e.g. ``"a little uncomfortable to fairly uncomfortable"`` for 0.55 m/s^2.
    Below 0.315 m/s^2 is ``"not uncomfortable"``, above 2 m/s^2 includes
    ``"extremely uncomfortable"``.

    Returns a ``str`` for a scalar, else an object array of the input's shape.

    >>> comfort_label(0.2), comfort_label(0.9)
    ('not uncomfortable', 'fairly uncomfortable to uncomfortable')
    """
    a = np.asarray(aw, dtype=float)
    bad = ~np.isfinite(a) | (a < 0)
    if np.any(bad):
        raise ValueError(f"aw={a[bad].ravel()[0].item()!r} must be a finite acceleration >= 0 m/s^2")
    labels = np.empty(a.shape, dtype=object)
    for index, value in np.ndenumerate(a):
        labels[index] = " to ".join(_comfort_names(value))
    return labels.item() if labels.ndim == 0 else labels


def load_transfer_ratio(fz_left: ArrayLike, fz_right: ArrayLike) -> np.ndarray:
    """Lateral load transfer ratio ``(FzR - FzL) / (FzR + FzL)``.

    ``Fz`` are total vertical tyre loads (static plus dynamic, compression
    positive). 0 is an even split, +1 (-1) the left (right) wheel unloaded; a
    linear tyre model can go past +-1, which means that wheel has lifted off.
    """
    fl = np.asarray(fz_left, dtype=float)
    fr = np.asarray(fz_right, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (fr - fl) / (fr + fl)


def settling_time(time: ArrayLike, x: ArrayLike, *, after: float, band: float,
                  hold: float = 0.0) -> np.ndarray:
    """Time after ``after`` at which ``|x|`` enters, and stays in, ``band * peak``.

    ``peak = max |x(t)|`` over ``t >= after``; ``x`` is a deviation from its
    final equilibrium (subtract the equilibrium first). The instant is the
    last exit from the band, linearly interpolated between samples. Returns
    ``t_settle - after`` in s: 0 if ``x`` is identically zero, ``nan`` if the
    record ends less than ``hold`` s after that instant (in particular if the
    last sample is still outside the band). A record cannot show that a
    signal stays settled after it ends: ``hold`` of a period or more guards
    against an oscillation that happens to end inside the band.

    Parameters
    ----------
    time : array_like
        Increasing sample times, s, shape ``(n,)``.
    x : array_like
        Signal, shape ``(..., n)``.
    after : float
        Start of the evaluation, s (e.g. the end of the excitation).
    band : float
        Band half-width as a fraction of the peak, in (0, 1).
    hold : float
        Minimum time in the band before the end of the record, s (>= 0).
    """
    t = np.asarray(time, dtype=float)
    if not 0.0 < band < 1.0:
        raise ValueError(f"band={band!r} is outside the allowed range (0, 1) (fraction of the peak)")
    if not hold >= 0.0:
        raise ValueError(f"hold={hold!r} must be >= 0 s")
    keep = t >= after
    if keep.sum() < 2:
        raise ValueError(f"after={after!r} s leaves fewer than 2 samples of time in "
                         f"[{t[0]}, {t[-1]}] s")
    t = t[keep]
    mag = np.abs(np.asarray(x, dtype=float)[..., keep])
    threshold = band * mag.max(axis=-1, keepdims=True)
    outside = mag > threshold
    last = t.size - 1 - np.argmax(outside[..., ::-1], axis=-1)  # last sample outside the band
    nxt = np.minimum(last + 1, t.size - 1)
    m0 = np.take_along_axis(mag, last[..., None], axis=-1)[..., 0]
    m1 = np.take_along_axis(mag, nxt[..., None], axis=-1)[..., 0]
    with np.errstate(invalid="ignore", divide="ignore"):  # 0/0 only where x == 0
        frac = (m0 - threshold[..., 0]) / (m0 - m1)
        t_settle = t[last] + frac * (t[nxt] - t[last])
    unsettled = (last == t.size - 1) | (t[-1] - t_settle < hold)
    result = np.where(unsettled, np.nan, t_settle - after)
    return np.where(outside.any(axis=-1), result, 0.0)


def response_lag(time: ArrayLike, reference: ArrayLike, signal: ArrayLike, *,
                 max_lag: float) -> np.ndarray:
    """Lag of ``signal`` behind ``reference``, s (positive: ``signal`` lags).

    Maximises the cross-correlation ``c_k = sum_m r_m s_{m+k}`` over
    ``|k dt| <= max_lag`` and refines the maximum by a parabola through
    ``c_{k-1}, c_k, c_{k+1}``. The sum runs over the overlap without
    normalisation or de-meaning (pass deviations from equilibrium): exact for
    transients that lie inside the record; for a stationary sinusoid of
    angular frequency w the record ends bias it by at most about
    ``1 / (T w^2)`` s for a record of T s. The parabola's own error is below
    ``0.02 (w dt)^2 dt``. Returns ``nan`` where the maximum sits on the edge
    of the search window.

    Parameters
    ----------
    time : array_like
        Uniformly spaced sample times, s, shape ``(n,)``.
    reference, signal : array_like
        Broadcastable arrays with time on the last axis, length n.
    max_lag : float
        Largest lag searched, s; at least one step and less than the record.
    """
    t = np.asarray(time, dtype=float)
    dt = _uniform_step(t)
    ref, sig = np.broadcast_arrays(np.asarray(reference, dtype=float),
                                   np.asarray(signal, dtype=float))
    n = t.size
    if ref.shape[-1] != n:
        raise ValueError(f"reference and signal have {ref.shape[-1]} samples on the "
                         f"last axis; time has {n}")
    k_max = int(np.floor(max_lag / dt + 1e-9))
    if not 1 <= k_max <= n - 2:
        raise ValueError(f"max_lag={max_lag!r} s must lie in [{dt}, {(n - 2) * dt}] s "
                         "(one step to the record length)")
    nfft = next_fast_len(n + k_max + 1, real=True)  # circular lags up to +-k_max do not wrap onto each other
    full = irfft(np.conj(rfft(ref, nfft, axis=-1)) * rfft(sig, nfft, axis=-1), nfft, axis=-1)
    c = np.concatenate([full[..., nfft - k_max:], full[..., :k_max + 1]], axis=-1)  # k = -K..K
    i = np.argmax(c, axis=-1)
    inner = np.clip(i, 1, 2 * k_max - 1)
    cm, c0, cp = (np.take_along_axis(c, (inner + d)[..., None], axis=-1)[..., 0] for d in (-1, 0, 1))
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = 0.5 * (cm - cp) / (cm - 2.0 * c0 + cp)
    lag = (inner - k_max + delta) * dt
    return np.where((i == 0) | (i == 2 * k_max), np.nan, lag)


def _analog_sections(p: WeightingParameters) -> list[tuple[list[float], list[float], float]]:
    """Analog sections ``(numerator, denominator, pre-warp w)``, polynomials in s, descending."""
    w1, w2, w3, w4 = (2.0 * np.pi * f for f in (p.f1, p.f2, p.f3, p.f4))
    q = BAND_LIMIT_Q
    sections = [
        ([1.0, 0.0, 0.0], [1.0, w1 / q, w1**2], w1),
        ([0.0, 0.0, w2**2], [1.0, w2 / q, w2**2], w2),
        ([0.0, 1.0 / w3, 1.0], [1.0 / w4**2, 1.0 / (p.q4 * w4), 1.0], w4),
    ]
    if p.f5 is not None:
        w5, w6 = 2.0 * np.pi * p.f5, 2.0 * np.pi * p.f6
        g = (w5 / w6) ** 2
        sections.append(([g / w5**2, g / (p.q5 * w5), g],
                         [1.0 / w6**2, 1.0 / (p.q6 * w6), 1.0], np.sqrt(w5 * w6)))
    return sections


def _comfort_names(value: float) -> list[str]:
    """Labels of the Annex C ranges containing ``value`` (open first and last range)."""
    last = len(COMFORT_SCALE) - 1
    names = []
    for i, (low, high, name) in enumerate(COMFORT_SCALE):
        if i == 0:
            inside = value < high
        elif i == last:
            inside = value > low
        else:
            inside = low <= value <= high
        if inside:
            names.append(name)
    return names


def _sum_of_squares(x: np.ndarray) -> np.ndarray:
    """``sum x^2`` along the last axis in one pass (no squared copy)."""
    return np.einsum("...i,...i->...", x, x)


def _uniform_step(t: np.ndarray) -> float:
    if t.ndim != 1 or t.size < 3:
        raise ValueError(f"time must be 1-D with at least 3 samples; got shape {t.shape}")
    steps = np.diff(t)
    dt = float(np.mean(steps))
    if dt <= 0 or np.max(np.abs(steps - dt)) > 1e-6 * dt:
        raise ValueError("time must be increasing and uniformly spaced "
                         f"(steps range {steps.min()} to {steps.max()} s)")
    return dt


def _positive(value: float, name: str) -> float:
    if not np.isfinite(value) or value <= 0:
        raise ValueError(f"{name}={value!r} must be finite and > 0")
    return float(value)
