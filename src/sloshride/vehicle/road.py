"""Road excitation: ISO 8608 random profiles and discrete bumps, per wheel track.

Random roads follow ISO 8608: the one-sided spatial displacement PSD of a road
of class A..H is ``Gd(n) = Gd(n0) (n / n0)^-w`` with ``n0 = 0.1`` cycles/m and
waviness ``w = 2``. In the time domain (vehicle speed ``u``) it is generated as
first-order filtered white noise, the paper's Eq. 25 corrected (see
``docs/model/road-metrics.md``)::

    q'(t) = -2 pi n00 u q(t) + 2 pi n0 sqrt(Gd(n0) u) w(t),

with ``w`` white noise of unit *one-sided* PSD. The process is sampled exactly
(an AR(1) recursion) and starts from its stationary distribution.

Two wheel tracks (:func:`two_track_profiles`) are by default the tracks,
``track_width`` apart, of an isotropic road surface whose tracks have that
PSD: coherence ``x K1(x)``, ``x = 2 pi B sqrt(n^2 + n00^2)``, generated
exactly by conditional simulation (docs/model/road-metrics.md, section 3,
Eqs. R1-R6); ``"independent"`` and constant correlations remain options.

Every profile is a road displacement in m on the grid ``t_k = k dt``,
``k = 0 .. round(duration / dt)``; the simulator differentiates or holds it as
it needs.
"""

from __future__ import annotations

from numbers import Real
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike
from scipy import fft
from scipy.signal import lfilter
from scipy.special import kv

#: ISO 8608 reference spatial frequency n0, cycles/m.
ISO8608_N0 = 0.1
#: ISO 8608 waviness w (exponent of the displacement PSD).
ISO8608_WAVINESS = 2.0
#: ISO 8608 class geometric means Gd(n0), m^3 (bounds at half and double).
ISO8608_GD0 = MappingProxyType({
    "A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6,
    "E": 4096e-6, "F": 16384e-6, "G": 65536e-6, "H": 262144e-6,
})
#: Spatial cut-off n00 of the filtered white noise, cycles/m (ISO 8608's lowest n).
DEFAULT_N00 = 0.011
#: Named left/right track models of :func:`two_track_profiles` (besides a number in [0, 1]).
COHERENCE_MODELS = ("isotropic", "independent")
#: Shortest circulant embedding of the isotropic generator, in correlation lengths 1 / (2 pi n00).
EMBEDDING_CORRELATION_LENGTHS = 10.0
#: Relative tolerance on the embedding's eigenvalues: above it, round-off (clipped to 0); below, enlarge.
EMBEDDING_TOLERANCE = 1e-10
#: Bump shapes accepted by :func:`bump_profile`.
BUMP_SHAPES = ("cosine", "trapezoid", "rectangle")


def iso8608_gd0(road_class: str) -> float:
    """Geometric-mean displacement PSD Gd(n0) of an ISO 8608 class, m^3.

    >>> iso8608_gd0("E")
    0.004096
    """
    try:
        return ISO8608_GD0[road_class]
    except (KeyError, TypeError):
        raise ValueError(f"road_class={road_class!r} is not an ISO 8608 class; "
                         f"allowed: {', '.join(ISO8608_GD0)}") from None


def iso8608_psd(n: ArrayLike, road_class: str) -> np.ndarray:
    """One-sided spatial displacement PSD of ISO 8608, m^3.

    ``Gd(n) = Gd(n0) (n / n0)^-2`` with ``n0 = 0.1`` cycles/m.

    Parameters
    ----------
    n : array_like
        Spatial frequency, cycles/m, strictly positive.
    road_class : str
        ISO 8608 class, one of ``"A"`` .. ``"H"``.
    """
    n = np.asarray(n, dtype=float)
    _check_positive(n, "n")
    return iso8608_gd0(road_class) * (n / ISO8608_N0) ** -ISO8608_WAVINESS


def iso8608_temporal_psd(frequency: ArrayLike, road_class: str, speed: float, *,
                         n00: float = DEFAULT_N00, n0: float = ISO8608_N0) -> np.ndarray:
    """Target one-sided temporal PSD of the filtered-white-noise road, m^2/Hz.

    ``G(f) = Gd(n0) n0^2 u / (f^2 + (n00 u)^2)``: the exact PSD of the corrected
    Eq. 25. For ``f >> n00 u`` it equals the ISO 8608 law mapped to time,
    ``Gd(f / u) / u``.

    Parameters
    ----------
    frequency : array_like
        Temporal frequency f, Hz (zero allowed).
    road_class : str
        ISO 8608 class ``"A"`` .. ``"H"``.
    speed : float
        Vehicle speed u, m/s, > 0.
    n00, n0 : float
        Spatial cut-off and reference frequencies, cycles/m.
    """
    f = np.asarray(frequency, dtype=float)
    _check_positive(speed, "speed")
    _check_positive(n00, "n00")
    return iso8608_gd0(road_class) * n0**2 * speed / (f**2 + (n00 * speed) ** 2)


def iso8608_variance(road_class: str, *, n00: float = DEFAULT_N00,
                     n0: float = ISO8608_N0) -> float:
    """Stationary variance of the filtered-white-noise road, m^2.

    ``sigma^2 = integral_0^inf G(f) df = pi n0^2 Gd(n0) / (2 n00)``,
    independent of the speed.

    >>> round(iso8608_variance("E"), 6)
    0.005849
    """
    _check_positive(n00, "n00")
    return np.pi * n0**2 * iso8608_gd0(road_class) / (2.0 * n00)


def iso8608_profile(road_class: str, speed: float, duration: float, dt: float,
                    seed: int | np.random.Generator, *, n00: float = DEFAULT_N00,
                    n0: float = ISO8608_N0) -> np.ndarray:
    """Random ISO 8608 road displacement under one wheel, m (corrected Eq. 25).

    Exact AR(1) sampling of ``q' = -a q + b w(t)``, ``a = 2 pi n00 u``,
    ``b = 2 pi n0 sqrt(Gd(n0) u)``, ``w`` of unit one-sided PSD::

        q_0 ~ N(0, sigma^2),   q_{k+1} = phi q_k + sigma sqrt(1 - phi^2) z_k,
        phi = exp(-a dt),      sigma^2 = b^2 / (4 a) = pi n0^2 Gd(n0) / (2 n00),

    ``z_k`` independent standard normal. The samples have exactly the
    covariance of the continuous process, ``sigma^2 phi^|k|``, at any ``dt``.

    Parameters
    ----------
    road_class : str
        ISO 8608 class ``"A"`` .. ``"H"`` (the paper uses ``"E"``).
    speed : float
        Vehicle speed u, m/s, > 0.
    duration, dt : float
        Length of the record and time step, s. The grid is
        ``np.arange(round(duration / dt) + 1) * dt``.
    seed : int or numpy.random.Generator
        Seed (or generator) of ``numpy.random.default_rng``; same seed, same road.
    n00, n0 : float
        Spatial cut-off and reference frequencies, cycles/m.

    Returns
    -------
    numpy.ndarray
        Displacement, shape ``(n,)``.
    """
    n = time_grid(duration, dt).size
    return _ar1_road(np.random.default_rng(seed), road_class, speed, n, dt, n00=n00, n0=n0)


def isotropic_coherence(n: ArrayLike, track_width: float, *, n00: float = DEFAULT_N00) -> np.ndarray:
    """Left/right coherence of an isotropic road surface, ``gamma(n) = x K1(x)``.

    ``x = 2 pi B sqrt(n^2 + n00^2)``, ``K1`` the modified Bessel function of
    the second kind, ``B`` the track width. It is the ratio of the (real)
    cross-spectrum of two parallel tracks ``B`` apart to the track PSD
    ``Gd(n0) n0^2 / (n^2 + n00^2)`` of the corrected Eq. 25, for the
    isotropic surface whose tracks have exactly that PSD
    (``docs/model/road-metrics.md`` section 3, Eq. R3). Dimensionless, from
    ``x0 K1(x0)`` (x0 = 2 pi B n00) at n = 0 down to 0.

    Parameters
    ----------
    n : array_like
        Spatial frequency, cycles/m, >= 0.
    track_width : float
        Distance B between the wheel tracks, m, > 0.
    n00 : float
        Spatial cut-off frequency of the track PSD, cycles/m.
    """
    n = np.asarray(n, dtype=float)
    _check_positive(track_width, "track_width")
    _check_positive(n00, "n00")
    x = 2.0 * np.pi * track_width * np.hypot(n, n00)
    return x * kv(1, x)


def isotropic_covariance(distance: ArrayLike, road_class: str, *, n00: float = DEFAULT_N00,
                         n0: float = ISO8608_N0) -> np.ndarray:
    """Covariance of the isotropic road surface at horizontal distance r, m^2 (Eq. R4).

    ``R(r) = sigma^2 exp(-2 pi n00 r)``, ``sigma^2`` = :func:`iso8608_variance`:
    along one track it is the covariance of the corrected Eq. 25; between
    points ``dx`` apart along the road on tracks ``B`` apart,
    ``r = sqrt(dx^2 + B^2)``.
    """
    r = np.asarray(distance, dtype=float)
    return iso8608_variance(road_class, n00=n00, n0=n0) * np.exp(-2.0 * np.pi * n00 * r)


def cross_level_variance(road_class: str, track_width: float, *, coherence: str | float = "isotropic",
                         n00: float = DEFAULT_N00, n0: float = ISO8608_N0) -> float:
    """Variance of the cross-level ``z_L - z_R`` of :func:`two_track_profiles`, m^2 (Eq. R5).

    ``2 integral_0^inf G(n) (1 - gamma(n)) dn``, in closed form:

    - ``"isotropic"``: ``2 sigma^2 (1 - exp(-2 pi n00 B))``;
    - ``"independent"``: ``2 sigma^2``;
    - a number rho: ``2 sigma^2 (1 - rho)``.

    The r.m.s. cross-slope is ``atan(sqrt(variance) / B)``.
    """
    kind, rho = _coherence_kind(coherence)
    _check_positive(track_width, "track_width")
    var = iso8608_variance(road_class, n00=n00, n0=n0)
    if kind == "isotropic":
        return float(2.0 * var * -np.expm1(-2.0 * np.pi * n00 * track_width))
    return float(2.0 * var * (1.0 - rho))


def two_track_profiles(road_class: str, speed: float, duration: float, dt: float,
                       seed: int | np.random.Generator, *, coherence: str | float = "isotropic",
                       track_width: float | None = None, n00: float = DEFAULT_N00,
                       n0: float = ISO8608_N0) -> np.ndarray:
    """Left and right wheel-track profiles, m, shape ``(2, n)`` (left, right).

    The left track equals ``iso8608_profile`` with the same seed, and the
    right track has the same ISO PSD. ``coherence`` sets how they relate:

    - ``"isotropic"`` (default): the two tracks, ``track_width`` apart, of an
      isotropic road surface (Dodds and Robson 1973) whose tracks have the PSD
      of the corrected Eq. 25: coherence ``gamma(n) = x K1(x)``
      (:func:`isotropic_coherence`), cross-covariance
      ``sigma^2 exp(-2 pi n00 sqrt(dx^2 + B^2))``. Generated by conditional
      simulation (``docs/model/road-metrics.md`` section 3, Eq. R6): exact
      samples of the continuous bivariate process on the grid, any record length.
    - ``"independent"``: independent tracks (the paper's Fig. 16), identical
      to a number 0.
    - a number rho in [0, 1]: ``z_R = rho z_L + sqrt(1 - rho^2) z_I`` with
      ``z_I`` an independent profile of the same class (correlation rho at
      every wavelength); 1 gives identical tracks.

    Parameters
    ----------
    coherence : str or float
        ``"isotropic"``, ``"independent"`` or a number in [0, 1].
    track_width : float
        Distance B between the wheel tracks, m, > 0 (the vehicle's ``halfcar.vehicle.track_width``); needed by
        ``"isotropic"`` only, unused otherwise.
    Other parameters as in :func:`iso8608_profile`.
    """
    kind, rho = _coherence_kind(coherence)
    if kind == "isotropic" and track_width is None:
        raise ValueError("coherence='isotropic' needs track_width (m, the vehicle's halfcar.vehicle.track_width)")
    if track_width is not None:
        _check_positive(track_width, "track_width")
    n = time_grid(duration, dt).size
    rng = np.random.default_rng(seed)
    left = _ar1_road(rng, road_class, speed, n, dt, n00=n00, n0=n0)
    if kind == "isotropic":
        right = _isotropic_right(rng, left, road_class, speed, dt, track_width, n00=n00, n0=n0)
    else:
        independent = _ar1_road(rng, road_class, speed, n, dt, n00=n00, n0=n0)
        right = rho * left + np.sqrt(1.0 - rho**2) * independent
    return np.stack([left, right])


def bump_profile(time: ArrayLike, *, height: float, length: float, speed: float,
                 start_time: float, shape: str = "cosine") -> np.ndarray:
    """Displacement of one wheel track crossing a single bump, m.

    The wheel reaches the bump at ``start_time``; its position on the bump is
    ``x = u (t - start_time)``, the bump occupies ``0 <= x <= length``:

    - ``"cosine"``: ``z = (h / 2) (1 - cos(2 pi x / length))``, smooth rise and fall;
    - ``"trapezoid"``: linear ramps over the first and last quarter of the
      base, flat top of height h over the middle half;
    - ``"rectangle"``: ``z = h`` for ``0 <= x < length``, a step up and a step
      down (the paper's Simulink Signal Builder input).

    Parameters
    ----------
    time : array_like
        Time, s.
    height, length : float
        Bump height h (m, may be negative for a pothole) and base length (m, > 0).
    speed : float
        Vehicle speed u, m/s, > 0.
    start_time : float
        Instant the wheel reaches the bump, s.
    shape : str
        One of ``"cosine"``, ``"trapezoid"``, ``"rectangle"``.
    """
    _check_positive(length, "length")
    _check_positive(speed, "speed")
    xi = speed * (np.asarray(time, dtype=float) - start_time) / length  # position / base
    on = (xi >= 0.0) & (xi <= 1.0)
    if shape == "cosine":
        unit = 0.5 * (1.0 - np.cos(2.0 * np.pi * xi))
    elif shape == "trapezoid":
        unit = np.clip(4.0 * np.minimum(xi, 1.0 - xi), 0.0, 1.0)
    elif shape == "rectangle":
        unit = np.ones_like(xi)
        on &= xi < 1.0
    else:
        raise ValueError(f"shape={shape!r} is not a bump shape; allowed: {', '.join(BUMP_SHAPES)}")
    return np.where(on, height * unit, 0.0)


def two_track_bump(time: ArrayLike, *, speed: float, height: float = 0.05,
                   length: float = 0.5, left_start: float = 1.0, right_start: float = 1.5,
                   shape: str = "cosine") -> np.ndarray:
    """Bump under each wheel track, m, shape ``(2, n)`` (left, right).

    Defaults: a 0.05 m high, 0.5 m long cosine bump reached by the left wheel
    at 1.0 s and by the right wheel at 1.5 s, so the body both heaves and
    rolls (justified in ``docs/model/road-metrics.md``; the paper's Fig. 17
    gives no numbers). See :func:`bump_profile` for the shapes.
    """
    common = dict(height=height, length=length, speed=speed, shape=shape)
    return np.stack([bump_profile(time, start_time=left_start, **common),
                     bump_profile(time, start_time=right_start, **common)])


def time_grid(duration: float, dt: float) -> np.ndarray:
    """The time grid of every profile, ``np.arange(round(duration / dt) + 1) * dt``, s."""
    _check_positive(dt, "dt")
    if not np.isfinite(duration) or duration < 0:
        raise ValueError(f"duration={duration!r} must be finite and >= 0 s")
    return np.arange(int(round(duration / dt)) + 1) * dt


def _ar1_road(rng: np.random.Generator, road_class: str, speed: float, n: int, dt: float,
              *, n00: float, n0: float) -> np.ndarray:
    """Exact AR(1) samples of the corrected Eq. 25 (stationary start), m."""
    _check_positive(speed, "speed")
    sigma = np.sqrt(iso8608_variance(road_class, n00=n00, n0=n0))
    phi = np.exp(-2.0 * np.pi * n00 * speed * dt)
    z = rng.standard_normal(n)
    drive = sigma * np.sqrt(-np.expm1(-4.0 * np.pi * n00 * speed * dt)) * z  # 1 - phi^2
    drive[0] = sigma * z[0]
    return lfilter([1.0], [1.0, -phi], drive)


def _coherence_kind(coherence: str | float) -> tuple[str, float]:
    """``("isotropic", nan)`` or ``("correlation", rho)`` for a coherence option; clear error otherwise."""
    allowed = f"allowed: {', '.join(repr(c) for c in COHERENCE_MODELS)} or a number in [0, 1]"
    if isinstance(coherence, str):
        if coherence == "isotropic":
            return "isotropic", float("nan")
        if coherence == "independent":
            return "correlation", 0.0
        raise ValueError(f"coherence={coherence!r} is not a track-coherence model; {allowed}")
    if isinstance(coherence, bool) or not isinstance(coherence, Real):
        raise TypeError(f"coherence={coherence!r} is not allowed; {allowed}")
    rho = float(coherence)
    if not 0.0 <= rho <= 1.0:
        raise ValueError(f"coherence={coherence!r} is outside the allowed range [0, 1]; {allowed}")
    return "correlation", rho


def _isotropic_right(rng: np.random.Generator, left: np.ndarray, road_class: str, speed: float, dt: float,
                     track_width: float, *, n00: float, n0: float) -> np.ndarray:
    """Right track given the left one, isotropic surface, by conditional simulation (Eq. R6), m.

    ``z_R = R_c + S_RL S_LL^-1 (z_L - L_c)``: ``(L_c, R_c)`` an independent
    exact sample of the pair (circulant embedding, Dietrich and Newsam
    1997), ``S_LL^-1`` the tridiagonal inverse of the AR(1) covariance,
    ``S_RL`` the Toeplitz cross-covariance applied by FFT.
    """
    n = left.size
    step = speed * dt  # m between samples
    half = max(n - 1, 1, int(np.ceil(EMBEDDING_CORRELATION_LENGTHS / (2.0 * np.pi * n00 * step))))
    half = fft.next_fast_len(half)
    for _ in range(8):  # enlarge the embedding until it is non-negative definite
        distance = np.arange(half + 1) * step
        c_ll = isotropic_covariance(distance, road_class, n00=n00, n0=n0)
        c_lr = isotropic_covariance(np.hypot(distance, track_width), road_class, n00=n00, n0=n0)
        lam_sum = fft.rfft(_mirror(2.0 * (c_ll + c_lr))).real  # spectrum of L + R on the circle
        lam_dif = fft.rfft(_mirror(2.0 * (c_ll - c_lr))).real  # of L - R; independent of L + R
        tol = -EMBEDDING_TOLERANCE * lam_sum.max()
        if min(lam_sum.min(), lam_dif.min()) >= tol:
            break
        half = fft.next_fast_len(2 * half)
    else:
        raise RuntimeError(f"no non-negative circulant embedding up to {2 * half} points "
                           f"(speed={speed}, dt={dt}, track_width={track_width})")
    total = _circulant_sample(rng, np.maximum(lam_sum, 0.0))[:n]
    diff = _circulant_sample(rng, np.maximum(lam_dif, 0.0))[:n]
    left_c, right_c = 0.5 * (total + diff), 0.5 * (total - diff)
    # S_LL^-1 e for S_LL = sigma^2 phi^|i-j|: (T e) / (sigma^2 (1 - phi^2)), T tridiagonal, via innovations
    e = left - left_c
    one_minus_phi2 = -np.expm1(-4.0 * np.pi * n00 * step)
    phi = np.exp(-2.0 * np.pi * n00 * step)
    innov = np.concatenate([[one_minus_phi2 * e[0]], e[1:] - phi * e[:-1]])
    w = innov.copy()
    w[:-1] -= phi * innov[1:]
    w /= c_ll[0] * one_minus_phi2
    m = 2 * half
    gain = fft.irfft(fft.rfft(_mirror(c_lr)) * fft.rfft(w, m), m)[:n]  # S_RL w, exact Toeplitz product
    return right_c + gain


def _mirror(c: np.ndarray) -> np.ndarray:
    """First row ``c_0 .. c_h, c_(h-1) .. c_1`` of the symmetric circulant of length 2 h."""
    return np.concatenate([c, c[-2:0:-1]])


def _circulant_sample(rng: np.random.Generator, eigenvalues: np.ndarray) -> np.ndarray:
    """Real Gaussian sample with the circulant covariance of half-spectrum `eigenvalues` (length h + 1).

    ``Re(FFT(sqrt(lambda / m) (z1 + i z2)))`` over the full circle ``m = 2 h``:
    exactly the covariance ``irfft(lambda)``.
    """
    m = 2 * (eigenvalues.size - 1)
    lam = np.concatenate([eigenvalues, eigenvalues[-2:0:-1]])
    xi = rng.standard_normal(m) + 1j * rng.standard_normal(m)
    return fft.fft(np.sqrt(lam / m) * xi).real


def _check_positive(value: ArrayLike, name: str) -> None:
    v = np.asarray(value, dtype=float)
    bad = ~np.isfinite(v) | (v <= 0)
    if np.any(bad):
        raise ValueError(f"{name}={v[bad].ravel()[0].item()!r} must be finite and > 0")
