"""Tests of sloshride.vehicle.road: ISO 8608 random profiles and bumps.

Statistical tolerances are 4 standard errors derived from the sample size
and the AR(1) correlation, so a correct generator fails about once in 10^4
runs per check (and never here: seeds are fixed).
"""

import itertools

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import csd, welch
from scipy.special import j0, kv

from sloshride.vehicle import road

SPEED = 1.4  # m/s, the paper's Table 7
N00 = road.DEFAULT_N00


def ar1_phi(dt):
    return np.exp(-2 * np.pi * N00 * SPEED * dt)


def ar1_sampled_psd(f, dt, road_class="E", speed=SPEED):
    """Exact one-sided PSD of the sampled AR(1) road (the alias sum of G(f)), m^2/Hz."""
    phi = np.exp(-2 * np.pi * N00 * speed * dt)
    var = np.pi * 0.1**2 * road.iso8608_gd0(road_class) / (2 * N00)
    return 2 * dt * var * (1 - phi**2) / (1 - 2 * phi * np.cos(2 * np.pi * f * dt) + phi**2)


def gamma_closed_form(n, b):
    """x K1(x), x = 2 pi B sqrt(n^2 + n00^2): the doc's Eq. R3, written out independently."""
    x = 2 * np.pi * b * np.hypot(n, N00)
    return x * kv(1, x)


def test_class_constants_are_the_iso_values_and_step_by_four():
    # ISO 8608 geometric means, 1e-6 m^3: A 16 ... H 262144 (field-references.md)
    expected = dict(zip("ABCDEFGH", [16, 64, 256, 1024, 4096, 16384, 65536, 262144]))
    for cls, value in expected.items():
        assert road.iso8608_gd0(cls) == pytest.approx(value * 1e-6, rel=1e-12)
    ratios = [road.iso8608_psd(0.3, b) / road.iso8608_psd(0.3, a) for a, b in zip("ABCDEFG", "BCDEFGH")]
    np.testing.assert_allclose(ratios, 4.0, rtol=1e-12)


def test_spatial_psd_law():
    n = np.array([0.05, 0.1, 0.2, 1.0])
    np.testing.assert_allclose(road.iso8608_psd(n, "C"), 256e-6 * (n / 0.1) ** -2, rtol=1e-12)


def test_temporal_psd_integrates_to_the_closed_form_variance():
    integral, _ = quad(lambda f: road.iso8608_temporal_psd(f, "E", SPEED), 0, np.inf)
    assert integral == pytest.approx(np.pi * 0.1**2 * 4096e-6 / (2 * N00), rel=1e-8)
    assert road.iso8608_variance("E") == pytest.approx(integral, rel=1e-8)


def test_temporal_psd_is_the_iso_law_above_the_cutoff():
    f = np.array([1.0, 4.0])  # Hz, >> n00 u = 0.0154 Hz
    iso = road.iso8608_psd(f / SPEED, "E") / SPEED  # G(f) = Gd(f / u) / u
    # relative departure is (n00 u / f)^2 <= 2.4e-4
    np.testing.assert_allclose(road.iso8608_temporal_psd(f, "E", SPEED), iso, rtol=3e-4)


def test_generated_variance_matches_closed_form():
    # Exact AR(1) sampling holds at any dt: use dt = 1 s and 1e6 s of road.
    dt = 1.0
    q = road.iso8608_profile("E", SPEED, 1e6, dt, seed=11)
    phi = ar1_phi(dt)
    # Long-record variance of the (known zero-mean) sample variance of an AR(1):
    # Var(s^2) = 2 sigma^4 (1 + phi^2) / (N (1 - phi^2))  -> relative SE 0.46 %.
    rel_se = np.sqrt(2 * (1 + phi**2) / (q.size * (1 - phi**2)))
    target = np.pi * 0.1**2 * 4096e-6 / (2 * N00)
    assert np.mean(q**2) == pytest.approx(target, rel=4 * rel_se)


def test_stationary_start_has_no_transient():
    # Across 4000 independent short records the first sample already has the
    # stationary variance: relative SE of a variance from N normal draws is sqrt(2/N).
    first = np.array([road.iso8608_profile("D", SPEED, 0.0, 0.01, seed=s)[0] for s in range(4000)])
    assert np.mean(first**2) == pytest.approx(road.iso8608_variance("D"), rel=4 * np.sqrt(2 / first.size))


def test_welch_psd_matches_target_over_resolved_band():
    dt, nperseg, segments = 0.1, 2048, 400
    q = road.iso8608_profile("E", SPEED, nperseg * segments * dt - dt, dt, seed=5)
    f, p = welch(q, fs=1 / dt, nperseg=nperseg, noverlap=0)  # Hann, independent segments
    ratio = p / road.iso8608_temporal_psd(f, "E", SPEED)
    # Band 0.03-0.5 Hz: >= 6 bins above the 0.0154 Hz corner (Hann resolution
    # bias negligible) and <= fs/20, where aliasing adds sum_k G(f + k fs) / G(f)
    # <= 0.83 % (the sampled AR(1) has the aliased PSD).
    edges = np.geomspace(0.03, 0.5, 5)
    for lo, hi in itertools.pairwise(edges):
        band = (f >= lo) & (f < hi)
        m = band.sum()
        # Each Hann periodogram bin is chi^2_2 / 2 (relative variance 1), averaged over
        # K segments; adjacent Hann bins correlate (rho^2 = 4/9, 1/36), so the mean of
        # m bins has variance 1.94 / (K m). Tolerance: 4 SE plus the aliasing bound.
        tol = 4 * np.sqrt(1.94 / (segments * m)) + 0.0083
        assert np.mean(ratio[band]) == pytest.approx(1.0, abs=tol), (lo, hi, m)


def test_time_grid_and_shape():
    t = road.time_grid(2.0, 0.01)
    assert t.size == 201 and t[-1] == pytest.approx(2.0)
    assert road.iso8608_profile("E", SPEED, 2.0, 0.01, seed=0).shape == (201,)
    assert road.two_track_profiles("E", SPEED, 2.0, 0.01, seed=0, track_width=0.75).shape == (2, 201)


def test_reproducible_by_seed_and_scales_with_class():
    a = road.iso8608_profile("E", SPEED, 50.0, 0.01, seed=3)
    np.testing.assert_array_equal(a, road.iso8608_profile("E", SPEED, 50.0, 0.01, seed=3))
    assert not np.allclose(a, road.iso8608_profile("E", SPEED, 50.0, 0.01, seed=4))
    # same random stream, one class lower: amplitude exactly 1/2 (PSD 1/4)
    np.testing.assert_allclose(road.iso8608_profile("D", SPEED, 50.0, 0.01, seed=3), a / 2, rtol=1e-12)


def test_two_tracks_independent_identical_and_correlated():
    dt = 1.0
    n_s = 1e6
    phi = ar1_phi(dt)
    # SE of the sample correlation of two AR(1) series with common phi and true
    # correlation rho: (1 - rho^2) sqrt((1 + phi^2) / (N (1 - phi^2)))  (Bartlett).
    base_se = np.sqrt((1 + phi**2) / ((n_s + 1) * (1 - phi**2)))
    indep = road.two_track_profiles("E", SPEED, n_s, dt, seed=21, coherence=0.0)
    np.testing.assert_array_equal(indep[0], road.iso8608_profile("E", SPEED, n_s, dt, seed=21))
    assert abs(np.corrcoef(indep)[0, 1]) < 4 * base_se
    same = road.two_track_profiles("E", SPEED, 100.0, 0.01, seed=21, coherence=1.0)
    np.testing.assert_array_equal(same[0], same[1])
    rho = 0.6
    mixed = road.two_track_profiles("E", SPEED, n_s, dt, seed=21, coherence=rho)
    assert np.corrcoef(mixed)[0, 1] == pytest.approx(rho, abs=4 * (1 - rho**2) * base_se)
    # the mixed right track keeps the ISO variance (relative SE as in the variance test)
    rel_se = np.sqrt(2 * (1 + phi**2) / ((n_s + 1) * (1 - phi**2)))
    assert np.mean(mixed[1] ** 2) == pytest.approx(road.iso8608_variance("E"), rel=4 * rel_se)


def isotropic_surface_psd(kappa, road_class="E"):
    """2-D PSD of the isotropic surface, m^4 (doc Eq. R2): Gd(n0) n0^2 / 4 (kappa^2 + n00^2)^(-3/2)."""
    return road.iso8608_gd0(road_class) * 0.1**2 / 4 * (kappa**2 + N00**2) ** -1.5


@pytest.mark.parametrize("n", [0.0, 0.01, 0.05, 0.2, 1.0, 3.0])
def test_isotropic_surface_has_the_track_psd_and_the_bessel_coherence(n):
    # Track PSD: G(n) = 2 integral_-inf^inf S(sqrt(n^2 + m^2)) dm must be the corrected Eq. 25's
    # spatial PSD, u G_t(u n) = Gd(n0) n0^2 / (n^2 + n00^2).
    track = 4 * quad(lambda m: isotropic_surface_psd(np.hypot(n, m)), 0, np.inf, epsabs=0, epsrel=1e-11)[0]
    assert track == pytest.approx(SPEED * road.iso8608_temporal_psd(SPEED * n, "E", SPEED), rel=1e-9)
    for b in (0.3, 0.75, 2.0):
        # cross-spectrum of tracks B apart: 4 integral_0^inf S cos(2 pi B m) dm (QAWF Fourier quadrature)
        cross = 4 * quad(lambda m: isotropic_surface_psd(np.hypot(n, m)), 0, np.inf, weight="cos",
                         wvar=2 * np.pi * b, epsabs=1e-12 * track)[0]
        assert road.isotropic_coherence(n, b) == pytest.approx(cross / track, rel=1e-8, abs=1e-11)
        assert road.isotropic_coherence(n, b) == pytest.approx(gamma_closed_form(n, b), rel=1e-14)


@pytest.mark.parametrize("r", [0.0, 0.75, 5.0, 40.0])
def test_isotropic_covariance_is_the_hankel_transform_of_the_surface_psd(r):
    # R(r) = 2 pi integral_0^inf S(kappa) J0(2 pi kappa r) kappa dkappa (doc Eq. R4)
    def f(k):
        return 2 * np.pi * isotropic_surface_psd(k) * j0(2 * np.pi * k * r) * k

    breaks = [0.0] + ([] if r == 0 else list(np.arange(1, int(200 * r) + 1) / (2 * r)))  # J0 half-periods
    pieces = [quad(f, a, b, epsabs=0, epsrel=1e-10)[0] for a, b in zip(breaks, breaks[1:] or [np.inf])]
    tail = quad(f, breaks[-1], np.inf, limit=500)[0] if r else 0.0
    assert sum(pieces) + tail == pytest.approx(road.isotropic_covariance(r, "E"), rel=1e-5)


@pytest.mark.parametrize("b", [0.3, 0.75, 2.0])
def test_cross_level_variance_closed_form_matches_quadrature(b):
    # Var(z_L - z_R) = 2 integral_0^inf G(n) (1 - gamma(n)) dn, G the spatial track PSD
    def g(n):
        return road.iso8608_gd0("E") * 0.1**2 / (n**2 + N00**2)

    iso = 2 * quad(lambda n: g(n) * (1 - gamma_closed_form(n, b)), 0, np.inf, epsabs=0, epsrel=1e-10, limit=200)[0]
    assert road.cross_level_variance("E", b) == pytest.approx(iso, rel=1e-8)
    independent = 2 * quad(g, 0, np.inf)[0]
    assert road.cross_level_variance("E", b, coherence="independent") == pytest.approx(independent, rel=1e-8)
    assert road.cross_level_variance("E", b, coherence=0.6) == pytest.approx(0.4 * independent, rel=1e-8)


def test_isotropic_short_record_has_the_exact_covariance():
    # 4000 records of 6 samples 2.8 m apart, tracks 2 m apart: the sample covariance of the 12 values
    # matches sigma^2 exp(-2 pi n00 r) (r = |dx| along a track, sqrt(dx^2 + B^2) across) entry by entry,
    # ends included (no start-up or wrap-around artefact). SE of a sample covariance of normals:
    # sqrt((C_ii C_jj + C_ij^2) / N); 78 distinct entries at 4.5 SE.
    b, dt, n, runs = 2.0, 2.0, 6, 4000
    x = np.array([road.two_track_profiles("E", SPEED, (n - 1) * dt, dt, seed, track_width=b).ravel()
                  for seed in range(runs)])
    dx = np.abs(np.subtract.outer(np.arange(n), np.arange(n))) * SPEED * dt
    var = np.pi * 0.1**2 * 4096e-6 / (2 * N00)
    same, across = var * np.exp(-2 * np.pi * N00 * dx), var * np.exp(-2 * np.pi * N00 * np.hypot(dx, b))
    target = np.block([[same, across], [across, same]])
    se = np.sqrt((np.outer(np.diag(target), np.diag(target)) + target**2) / runs)
    assert np.max(np.abs(x.T @ x / runs - target) / se) < 4.5


def test_isotropic_tracks_keep_the_iso_psd_and_the_model_coherence():
    # 40 seeds x 16 Hann segments of 2048 samples, dt = 0.1 s (0.14 m). Model PSD: the exact PSD of the
    # sampled AR(1); model coherence: gamma aliased like the samples, sum_j gamma G (f + j fs) / sum_j G.
    # Statistics are ratios of seed means, with the SE from the seed-to-seed spread (delta method), and
    # bands >= 14 bins above 0 Hz, where the Hann leakage bias (computed from the exact covariances) is
    # below 0.2 SE; tolerance 4 SE.
    dt, nperseg, segments, seeds, b = 0.1, 2048, 16, 40, 0.75
    fs = 1 / dt
    auto, cross = [], []
    for seed in range(seeds):
        z = road.two_track_profiles("E", SPEED, (nperseg * segments - 1) * dt, dt, 100 + seed, track_width=b)
        f, p_l = welch(z[0], fs=fs, nperseg=nperseg, noverlap=0)
        p_r = welch(z[1], fs=fs, nperseg=nperseg, noverlap=0)[1]
        auto.append([p_l, p_r])
        cross.append(csd(z[0], z[1], fs=fs, nperseg=nperseg, noverlap=0)[1].real)
    auto, cross, model = np.array(auto), np.array(cross), ar1_sampled_psd(f, dt)

    def ratio(num, den, expected):  # mean(num) / mean(den), its SE, over seeds
        return num.mean() / den.mean(), np.std(num - expected * den, ddof=1) / np.sqrt(seeds) / den.mean()

    edges = np.geomspace(0.1, 2.5, 5)  # Hz
    for lo, hi in itertools.pairwise(edges):
        band = (f >= lo) & (f < hi)
        for side in (0, 1):
            est, se = ratio(auto[:, side, band].sum(1), np.full(seeds, model[band].sum()), 1.0)
            assert est == pytest.approx(1.0, abs=4 * se), (side, lo, hi)
    j = np.arange(-400, 401)[:, None]
    for wavelength in (20.0, 5.0, 2.0, 1.0):  # m
        k = round(SPEED / wavelength / f[1])
        band = slice(k - 2, k + 3)
        fa = np.abs(f[band] + j * fs)
        g_track = 1 / (fa**2 + (N00 * SPEED) ** 2)  # G(f) up to a constant
        g_alias = np.sum(gamma_closed_form(fa / SPEED, b) * g_track, 0) / np.sum(g_track, 0)
        expected = np.sum(g_alias * model[band]) / model[band].sum()
        est, se = ratio(cross[:, band].sum(1), auto[:, :, band].sum(2).mean(1), expected)
        assert est == pytest.approx(expected, abs=4 * se), (wavelength, est, expected, se)


def test_isotropic_cross_level_variance_over_long_records():
    # 6 seeds x 2e5 samples 0.7 m apart (840 km of road): exact sampling holds at any dt, so the sample
    # mean square of z_L - z_R estimates 2 sigma^2 (1 - exp(-2 pi n00 B)). Its variance for a Gaussian
    # series is (2 / N^2) sum_ij c_D(i - j)^2, c_D(k) = 2 (c_LL(k) - c_LR(k)) from the model covariances.
    dt, n, seeds, b = 0.5, 200_000, 6, 0.75
    d = np.concatenate([road.two_track_profiles("E", SPEED, (n - 1) * dt, dt, 500 + s, track_width=b)
                        .T @ [1.0, -1.0] for s in range(seeds)])
    lag = np.arange(n) * SPEED * dt
    var = np.pi * 0.1**2 * 4096e-6 / (2 * N00)
    c_d = 2 * var * (np.exp(-2 * np.pi * N00 * lag) - np.exp(-2 * np.pi * N00 * np.hypot(lag, b)))
    se = np.sqrt(2 * (c_d[0] ** 2 + 2 * np.sum((1 - lag[1:] / lag[-1]) * c_d[1:] ** 2)) / n / seeds)
    model = road.cross_level_variance("E", b)
    assert np.mean(d**2) == pytest.approx(model, abs=4 * se)
    assert 4 * se < 0.02 * model  # the check is sharp
    assert model == pytest.approx(2 * var * (1 - np.exp(-2 * np.pi * N00 * b)), rel=1e-12)


def test_isotropic_left_track_is_the_iso8608_profile():
    z = road.two_track_profiles("E", SPEED, 30.0, 0.001, seed=9, coherence="isotropic", track_width=1.2)
    np.testing.assert_array_equal(z[0], road.iso8608_profile("E", SPEED, 30.0, 0.001, seed=9))
    assert not np.allclose(z[0], z[1])
    default = road.two_track_profiles("E", SPEED, 30.0, 0.001, seed=9, track_width=0.75)
    np.testing.assert_array_equal(default, road.two_track_profiles("E", SPEED, 30.0, 0.001, 9, track_width=0.75,
                                                                   coherence="isotropic"))
    with pytest.raises(ValueError, match=r"coherence='isotropic' needs track_width .*halfcar.vehicle.track_width"):
        road.two_track_profiles("E", SPEED, 1.0, 0.01, seed=9)  # no default: the vehicle's width is in the schema
    road.two_track_profiles("E", SPEED, 1.0, 0.01, seed=9, coherence="independent")  # needs no width


@pytest.mark.parametrize("coherence, rho", [("independent", 0.0), (0.0, 0.0), (0, 0.0), (0.6, 0.6), (1.0, 1.0)])
def test_independent_and_constant_coherence_reproduce_the_documented_tracks(coherence, rho):
    # Bit for bit: left and an independent profile drawn in turn from one generator, then
    # z_R = rho z_L + sqrt(1 - rho^2) z_I (the formula before the isotropic model existed).
    rng = np.random.default_rng(42)
    left = road.iso8608_profile("E", SPEED, 20.0, 0.001, rng)
    independent = road.iso8608_profile("E", SPEED, 20.0, 0.001, rng)
    expected = np.stack([left, rho * left + np.sqrt(1.0 - rho**2) * independent])
    got = road.two_track_profiles("E", SPEED, 20.0, 0.001, 42, coherence=coherence, track_width=3.0)
    assert got.tobytes() == expected.tobytes()


def test_iso8608_profile_is_the_ar1_recursion():
    # the documented recursion written out (q_0 = sigma z_0, q_k+1 = phi q_k + sigma sqrt(1 - phi^2) z_k+1)
    dt = 0.01
    z = np.random.default_rng(5).standard_normal(500)
    sigma, phi = np.sqrt(road.iso8608_variance("E")), ar1_phi(dt)
    q = [sigma * z[0]]
    for zk in z[1:]:
        q.append(phi * q[-1] + sigma * np.sqrt(1 - phi**2) * zk)
    np.testing.assert_allclose(road.iso8608_profile("E", SPEED, 4.99, dt, 5), q, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("shape, area_fraction", [("cosine", 0.5), ("trapezoid", 0.75), ("rectangle", 1.0)])
def test_bump_shape_height_support_and_area(shape, area_fraction):
    h, length, start = 0.05, 0.5, 1.0
    dt = 1e-5
    t = np.arange(0, 3.0, dt)
    z = road.bump_profile(t, height=h, length=length, speed=SPEED, start_time=start, shape=shape)
    duration = length / SPEED
    assert np.all(z[(t < start) | (t > start + duration)] == 0.0)
    assert z.max() == pytest.approx(h, rel=1e-6)
    centre = np.argmin(np.abs(t - (start + duration / 2)))
    assert z[centre] == pytest.approx(h, rel=1e-6)
    # integral z dt = (area of the shape in x) / u; rectangle rule error <= h dt
    assert np.sum(z) * dt == pytest.approx(area_fraction * h * length / SPEED, abs=2 * h * dt)


def test_two_track_bump_offsets_right_wheel():
    t = np.arange(0, 4.0, 1e-3)
    z = road.two_track_bump(t, speed=SPEED)
    shift = 500  # default right_start - left_start = 0.5 s = 500 steps
    np.testing.assert_allclose(z[1, shift:], z[0, :-shift], atol=1e-12)
    assert z[0].max() == pytest.approx(0.05, rel=1e-4)


@pytest.mark.parametrize("call, match", [
    (lambda: road.iso8608_psd(0.1, "Z"), "A, B, C, D, E, F, G, H"),
    (lambda: road.iso8608_psd(0.0, "A"), "n=0.0"),
    (lambda: road.iso8608_profile("e", SPEED, 1.0, 0.01, 0), "road_class='e'"),
    (lambda: road.iso8608_profile("E", -1.0, 1.0, 0.01, 0), "speed=-1.0"),
    (lambda: road.iso8608_profile("E", SPEED, 1.0, 0.0, 0), "dt=0.0"),
    (lambda: road.two_track_profiles("E", SPEED, 1.0, 0.01, 0, coherence=1.5), r"\[0, 1\]"),
    (lambda: road.two_track_profiles("E", SPEED, 1.0, 0.01, 0, coherence="isotropc"),
     r"coherence='isotropc'.*allowed: 'isotropic', 'independent' or a number in \[0, 1\]"),
    (lambda: road.two_track_profiles("E", SPEED, 1.0, 0.01, 0, track_width=-0.5), "track_width=-0.5"),
    (lambda: road.cross_level_variance("E", 0.75, coherence="iso"), "allowed: 'isotropic'"),
    (lambda: road.isotropic_coherence(0.1, 0.0), "track_width=0.0"),
    (lambda: road.bump_profile([0.0], height=0.05, length=0.5, speed=SPEED, start_time=0, shape="sine"),
     "cosine, trapezoid, rectangle"),
])
def test_bad_inputs_raise(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_coherence_of_the_wrong_type_is_a_type_error():
    with pytest.raises(TypeError, match="coherence=True"):
        road.two_track_profiles("E", SPEED, 1.0, 0.01, 0, coherence=True)
