"""Tests of the linear sloshing theory: published values, limits, an independent solver, invariants."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest
import scipy.linalg

from sloshride import GRAVITY
from sloshride.plotting.theory import plot_frequency_vs_fill, plot_mass_ratio_vs_fill, plot_surface_shapes
from sloshride.tank import Tank
from sloshride.theory.modes import (
    first_mode_parameters,
    fixed_mass_ratio,
    pressure_spring_height,
    sloshing_modes,
    spring_mass_parameters,
    stokes_damping_ratio,
    theory_dataset,
)
from sloshride.theory.response import forced_response

matplotlib.use("Agg")

TANK = Tank(radius=0.3, length=1.0, density=1000.0)


def ritz_system(fill: float, *, degree: int, symmetric: bool = False):
    """Independent solver: Rayleigh-Ritz with harmonic polynomials in the physical segment (R = 1).

    Basis Re/Im of ((y + i (z - H)) / b)^k of the right parity (plus the constant for
    symmetric modes). Being harmonic, K_ij = closed-boundary integral of phi_i d(phi_j)/dn,
    evaluated by Gauss quadrature on the chord and the arc. Returns the stiffness K
    (= int grad phi_i . grad phi_j dA), the free-surface mass M, the basis function and the
    arc's quadrature (y, z, weight, n_y, n_z, angle t from the bottom).
    """
    beta = np.arccos(1 - 2 * fill)
    b, depth = np.sin(beta), 2 * fill
    x, w = np.polynomial.legendre.leggauss(400)
    chord = (b * x, np.zeros_like(x), b * w, np.zeros_like(x), np.ones_like(x))  # y, Z, weight, n_y, n_z
    t = beta * x
    arc = (np.sin(t), 1 - np.cos(t) - depth, beta * w, np.sin(t), -np.cos(t))

    def basis(y, z):
        s = (y + 1j * z) / b
        funcs = [(np.ones_like(y), np.zeros_like(y), np.zeros_like(y))] if symmetric else []
        for k in range(1, degree + 1):
            p, dp = s**k, k * s ** (k - 1) / b  # d/dy; d/dz = i d/dy
            for part, parity in ((np.real, (-1) ** k), (np.imag, -((-1) ** k))):
                if (parity == 1) == symmetric:
                    funcs.append((part(p), part(dp), part(1j * dp)))
        return [np.array(c) for c in zip(*funcs)]

    K = 0.0
    M = None
    for y, z, weight, ny, nz in (chord, arc):
        f, fy, fz = basis(y, z)
        K = K + (f * weight) @ (fy * ny + fz * nz).T
        if M is None:
            M = (f * weight) @ f.T  # free-surface mass (chord only)
    K = 0.5 * (K + K.T)
    return K, M, basis, (*arc, t)


def ritz_frequency_parameters(fill: float, *, degree: int, symmetric: bool = False) -> np.ndarray:
    """Frequency parameters lambda of :func:`ritz_system` (upper bounds), increasing."""
    K, M, _, _ = ritz_system(fill, degree=degree, symmetric=symmetric)
    nu = scipy.linalg.eigh(M, K + M, eigvals_only=True)  # nu = 1 / (lambda + 1), robust to singular M
    lam = np.sort(1 / nu[nu > 1e-12] - 1)
    return lam[1:] if symmetric else lam


def test_half_full_first_mode_matches_published_value():
    # McIver (1989) / Faltinsen & Timokha: lambda_1 = 1.3557 for the half-full circle, given to
    # four decimals, so the tolerance is half a unit of the last digit.
    lam = sloshing_modes(0.5, 1.0, n_modes=1).frequency_parameter[0]
    assert abs(lam - 1.3557) <= 5e-5


@pytest.mark.parametrize("fill", [0.25, 0.5])
def test_agrees_with_independent_ritz_solver(fill):
    # For fill <= 0.5 the Ritz values have converged to < 1e-7 by degree 20 (change from degree 16).
    # At the default resolution the finite elements are accurate to < 3e-7 (antisymmetric mode 1)
    # and < 7e-6 (antisymmetric mode 2, symmetric mode 1): convergence table in docs/model/theory.md.
    fem = sloshing_modes(fill, 1.0, n_modes=2).frequency_parameter
    fem_sym = sloshing_modes(fill, 1.0, n_modes=1, symmetry="symmetric").frequency_parameter
    ritz = ritz_frequency_parameters(fill, degree=20)[:2]
    ritz_sym = ritz_frequency_parameters(fill, degree=20, symmetric=True)[:1]
    np.testing.assert_allclose(fem[0], ritz[0], rtol=1e-6)
    np.testing.assert_allclose(fem[1], ritz[1], rtol=1e-5)
    np.testing.assert_allclose(fem_sym, ritz_sym, rtol=1e-5)


def test_ritz_upper_bound_at_high_fill():
    # Above half fill the polynomial basis converges slowly (corner singularities); Ritz values are
    # upper bounds, and degree 16 -> 20 still moves lambda_1 by 2.7e-5, so the gap must be below that.
    fem = sloshing_modes(0.75, 1.0, n_modes=1).frequency_parameter[0]
    ritz = ritz_frequency_parameters(0.75, degree=20)[0]
    assert fem <= ritz * (1 + 1e-7)
    assert ritz - fem <= 3e-5 * fem


def test_shallow_fill_limit():
    # Shallow-water theory over the circular bottom (parabolic near O) gives
    # lambda = n (n + 1) / 2: 1 and 6 (antisymmetric), 3 (symmetric), approached linearly in F.
    limits = {"antisymmetric": np.array([1.0, 6.0]), "symmetric": np.array([3.0])}
    for symmetry, limit in limits.items():
        deviation = []
        for fill in (2e-3, 1e-3):
            lam = sloshing_modes(fill, 1.0, n_modes=limit.size, symmetry=symmetry).frequency_parameter
            deviation.append(np.abs(lam / limit - 1))
            assert np.all(deviation[-1] <= 2 * fill)  # first correction is O(H/R) = O(F)
        # linear approach: halving F halves the deviation (to 5 %)
        np.testing.assert_allclose(deviation[0] / deviation[1], 2.0, rtol=0.05)


def test_shallow_fill_mass_and_wall_velocity_limits():
    # Shallow limit: the first mode is the rigid tilt f = y (uniform horizontal velocity), so
    # m1/m -> 1 and R int (dphi/ds)^2 ds -> 3 R^2 / b^2 (from (1/R) int f^2 dy = 1); both O(F).
    fill = 1e-3
    modes = sloshing_modes(fill, 1.0, n_modes=1)
    assert abs(modes.sloshing_mass_ratio[0] - 1) <= 2 * fill
    assert abs(modes.wall_dissipation[0] * modes.half_width**2 / 3 - 1) <= 2 * fill


def test_convergence_with_resolution():
    # Q2 elements on a smooth strip solution: eigenvalue errors fall like h^4 (factor 16 per
    # halving); require at least 10 and a default-resolution error below the documented 3e-7.
    lam = [sloshing_modes(0.7, 1.0, n_modes=1, resolution=r).frequency_parameter[0] for r in (2, 4, 8, 16)]
    diffs = np.abs(np.diff(lam))
    assert np.all(diffs[:-1] / diffs[1:] >= 10)
    assert diffs[-1] / lam[-1] <= 3e-7
    assert np.all(np.diff(lam) < 0)  # conforming Ritz method: monotone from above


def test_modal_masses_plus_fixed_mass_equal_liquid_mass():
    # Shallow fill: the modal masses decay fast, so 16 modes leave < 1e-7; FEM error ~1e-8.
    modes = sloshing_modes(0.1, 0.3, n_modes=16)
    assert abs(modes.sloshing_mass_ratio.sum() + fixed_mass_ratio(0.1) - 1) <= 1e-6
    # Deeper fill: m_n decays algebraically like n^-p with p >= 2 (checked), so the mass of the
    # modes beyond N is positive and below N m_N / (p - 1) <= N m_N.
    ratios = sloshing_modes(0.6, 0.3, n_modes=16).sloshing_mass_ratio
    p = np.log(ratios[7] / ratios[15]) / np.log(16 / 8)
    assert p >= 2
    residual = 1 - fixed_mass_ratio(0.6) - np.cumsum(ratios)
    assert 0 < residual[15] < residual[7]
    assert residual[15] <= 16 * ratios[15]


@pytest.mark.parametrize("fill", [0.2, 0.8])
def test_spring_height_from_pressure_and_angular_momentum(fill):
    # Two computations independent of the closed form h_n = R - g / omega_n^2: the wall pressure
    # moment (normal from the conformal map) and the modal angular momentum (volume integral);
    # measured FEM error ~1e-6 relative on the higher modes' integrals.
    modes = sloshing_modes(fill, 0.3, n_modes=4)
    expected = 0.3 - GRAVITY / modes.natural_frequency**2
    np.testing.assert_allclose(pressure_spring_height(modes), expected, atol=1e-6 * 0.3)
    arm = 0.3 * modes.angular_momentum / (modes.frequency_parameter * modes.lateral_moment)
    np.testing.assert_allclose(arm, expected, atol=1e-5 * 0.3)
    # Green's identity: int_wall phi n_y ds = lambda P (kinematic condition)
    np.testing.assert_allclose(modes.wall_force, modes.frequency_parameter * modes.lateral_moment, rtol=1e-5)


@pytest.mark.parametrize("symmetry", ["antisymmetric", "symmetric"])
def test_surface_shapes_are_orthonormal(symmetry):
    # (1/R) int f_m f_n dy = delta_mn by composite Gauss quadrature in the conformal coordinate;
    # 2e-6 covers the quadrature of traces whose element edges the panels do not follow (measured 4e-7).
    modes = sloshing_modes(0.8, 0.3, n_modes=4, symmetry=symmetry)
    edges = np.linspace(0.0, 24.0, 2401)
    x, w = np.polynomial.legendre.leggauss(4)
    h = np.diff(edges)[:, None]
    u = (edges[:-1, None] + (x + 1) / 2 * h).ravel()
    dy = (w / 2 * h).ravel() * modes.half_width / 2 / np.cosh(u / 2) ** 2
    y = modes.half_width * np.tanh(u / 2)
    f = modes.surface_shape(y)
    gram = 2 * (f * dy) @ f.T / 0.3  # both halves: f_m f_n is even
    np.testing.assert_allclose(gram, np.eye(4), atol=2e-6)
    if symmetry == "symmetric":  # volume conservation: no net rise
        np.testing.assert_allclose(2 * f @ dy, 0.0, atol=1e-8)
    else:
        np.testing.assert_allclose(modes.surface_shape(-y), -f)


@pytest.mark.parametrize("bad", [0.0, 1.0, np.nan, -0.1, 1.2])
def test_bad_fill_rejected(bad):
    with pytest.raises(ValueError, match="fill"):
        sloshing_modes(bad, 0.3)
    with pytest.raises(ValueError, match="fill"):
        fixed_mass_ratio(bad)
    with pytest.raises(ValueError, match="fills"):
        theory_dataset([0.5, bad], TANK)


def test_step_response_is_exact():
    # Piecewise-linear input is integrated exactly: a step a = A gives
    # y = -(A/w^2) [1 - e^{-z w t} (cos wd t + z/sqrt(1-z^2) sin wd t)] even with a coarse step.
    modes = sloshing_modes(0.4, 0.3, n_modes=2)
    amplitude, dt = 5.0, 0.1
    t = dt * np.arange(60)
    for zeta in (0.0, 0.05):
        response = forced_response(modes, TANK, np.full(t.size, amplitude), dt, damping_ratio=zeta)
        w = modes.natural_frequency[:, None]
        wd = w * np.sqrt(1 - zeta**2)
        exact = -(amplitude / w**2) * (1 - np.exp(-zeta * w * t)
                                       * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t)))
        np.testing.assert_allclose(response["modal_displacement"], exact, atol=1e-12)
    # At t = 0+ only the impulsive (fixed) part of the computed modes' complement pushes back.
    expected = -(1 - modes.sloshing_mass_ratio.sum()) * float(TANK.liquid_mass(0.4)) * amplitude
    assert response["force"].values[0] == pytest.approx(expected, rel=1e-12)


def test_snapshot_between_samples_is_exact():
    # The elevation at a time between samples equals the one on a grid refined by linear
    # interpolation (the same piecewise-linear input) where that time is a sample.
    modes = sloshing_modes(0.6, 0.3, n_modes=3)
    dt = 0.05
    t = dt * np.arange(41)
    a = 2.0 * np.sin(2 * np.pi * 1.1 * t)
    fine_t = np.arange(0, t[-1] + 1e-12, dt / 4)
    coarse = forced_response(modes, TANK, a, dt, damping_ratio=0.02, snapshot_times=[1.0125])
    fine = forced_response(modes, TANK, np.interp(fine_t, t, a), dt / 4, damping_ratio=0.02,
                           snapshot_times=[1.0125])
    np.testing.assert_allclose(coarse["elevation"], fine["elevation"], atol=1e-12)
    np.testing.assert_allclose(coarse["force"], fine["force"].values[::4], rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("fill", [0.3, 0.8])
def test_inviscid_moment_equals_radius_times_force(fill):
    # Wall pressure acts through the centre: M = R F exactly. The code forms M from the modal
    # angular momentum and the centroid height, so this checks those against F; the FEM error of
    # the arms (1e-6 R) bounds the mismatch.
    modes = sloshing_modes(fill, 0.3, n_modes=4)
    dt = 0.01
    t = dt * np.arange(400)
    a = 3.0 * np.sin(2 * np.pi * 1.3 * t) + 2.0 * (t > 1.0)
    response = forced_response(modes, TANK, a, dt, damping_ratio=0.0)
    moment, force = response["moment"].values, response["force"].values
    assert np.max(np.abs(moment - 0.3 * force)) <= 1e-5 * np.max(np.abs(moment))


def test_quasi_static_acceleration_tilts_surface_by_a_over_g():
    # A slow cosine ramp to a0 followed by a hold: the surface tilts to eta = -(a0/g) y, and the
    # liquid acts as a rigid body: F = -m a0, M = -m a0 R. Damping 0.1 over 40 s leaves transients
    # below e^-25 of the ramp's already small residual oscillation.
    fill, a0, dt = 0.35, 2.0, 0.05
    modes = sloshing_modes(fill, 0.3, n_modes=4)
    t = dt * np.arange(1201)
    a = a0 * np.where(t < 20, 0.5 * (1 - np.cos(np.pi * t / 20)), 1.0)
    response = forced_response(modes, TANK, a, dt, damping_ratio=0.1, snapshot_times=[t[-1]])
    y = response["lateral_position"].values
    scale = a0 / GRAVITY * modes.half_width
    np.testing.assert_allclose(response["elevation"].values[0], -a0 / GRAVITY * y, atol=1e-9 * scale)
    mass = float(TANK.liquid_mass(fill))
    assert response["force"].values[-1] == pytest.approx(-mass * a0, rel=1e-9)
    assert response["moment"].values[-1] == pytest.approx(-mass * a0 * 0.3, rel=1e-9)


def test_forced_response_rejects_bad_input():
    modes = sloshing_modes(0.5, 0.3, n_modes=1)
    with pytest.raises(ValueError, match="radius"):
        forced_response(modes, Tank(0.5, 1.0, 1000.0), np.zeros(5), 0.01)
    with pytest.raises(ValueError, match="dt"):
        forced_response(modes, TANK, np.zeros(5), 0.0)
    with pytest.raises(ValueError, match="damping_ratio"):
        forced_response(modes, TANK, np.zeros(5), 0.01, damping_ratio=-0.1)
    with pytest.raises(ValueError, match="snapshot_times"):
        forced_response(modes, TANK, np.zeros(5), 0.01, snapshot_times=[1.0])
    with pytest.raises(ValueError, match="symmetry"):
        forced_response(sloshing_modes(0.5, 0.3, n_modes=1, symmetry="symmetric"), TANK, np.zeros(5), 0.01)


def test_stokes_damping_scaling():
    # zeta = sqrt(nu / (2 omega)) W / (2 R lambda) with omega ~ R^-1/2 at fixed fill:
    # zeta ~ nu^(1/2) R^(-3/4).
    small, large = sloshing_modes(0.5, 0.3, n_modes=1), sloshing_modes(0.5, 1.2, n_modes=1)
    z = stokes_damping_ratio(small)[0]
    assert stokes_damping_ratio(small, viscosity=4e-6)[0] == pytest.approx(2 * z, rel=1e-12)
    assert stokes_damping_ratio(large)[0] == pytest.approx(z * 4 ** -0.75, rel=1e-6)
    with pytest.raises(ValueError, match="viscosity"):
        stokes_damping_ratio(small, viscosity=0.0)


@pytest.mark.parametrize("fill, rtol", [(0.25, 1e-5), (0.5, 5e-4)])
def test_stokes_damping_against_boundary_layer_dissipation(fill, rtol):
    # Independent of the FEM and of the code's formula: the first mode from the Ritz solver, its energy
    # E = (rho / 2) int |grad phi|^2 dA and the time-averaged Stokes-layer dissipation
    # D = (rho / 2) sqrt(nu omega / 2) int (d phi / ds)^2 ds over the wetted wall (Landau & Lifshitz,
    # Fluid Mechanics, section 24: a wall slip velocity U cos(omega t) dissipates (rho / 2) sqrt(nu omega / 2)
    # U^2 per unit area on average), both by Gauss quadrature; the energy decays as exp(-2 zeta omega t),
    # so zeta = D / (2 omega E). Physical radius R: grad ~ 1/R and ds ~ R give zeta = sqrt(nu omega / 2)
    # (W / R) / (2 omega K) with W, K the unit-radius integrals. Measured agreement at degree 20: 6e-7 at
    # F = 0.25, 7e-5 at F = 0.5 (the Ritz wall velocity converges slowly there); a 5 % error is far outside.
    radius, nu = 0.3, 1.0e-6
    K, M, basis, (y, z, weight, _, _, t) = ritz_system(fill, degree=20)
    inv, vectors = scipy.linalg.eigh(M, K + M)
    v = vectors[:, np.argmax(inv)]  # largest 1 / (lambda + 1): the first mode
    _, fy, fz = basis(y, z)
    dphi_ds = (fy * np.cos(t) + fz * np.sin(t)).T @ v  # tangent of the arc (sin t, 1 - cos t - H): (cos t, sin t)
    wall, energy = np.sum(weight * dphi_ds**2), v @ K @ v
    modes = sloshing_modes(fill, radius, n_modes=1)
    omega = modes.natural_frequency[0]
    expected = np.sqrt(nu * omega / 2) * (wall / radius) / (2 * omega * energy)
    assert stokes_damping_ratio(modes, viscosity=nu)[0] == pytest.approx(expected, rel=rtol)


def test_datasets_are_consistent_and_annotated():
    fills = [0.3, 0.6]
    ds = theory_dataset(fills, TANK, n_modes=2, resolution=4, n_surface=11)
    for name in list(ds.data_vars) + list(ds.coords):
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    assert ds["fill"].attrs["long_name"] == "fill level (liquid depth / tank height)"
    assert list(ds["mode"].values) == [1, 2]
    assert {"method", "resolution", "accuracy"} <= set(ds.attrs)
    mass = TANK.liquid_mass(np.array(fills))
    np.testing.assert_allclose(ds["liquid_mass"], mass)
    np.testing.assert_allclose(ds["sloshing_mass"], ds["sloshing_mass_ratio"] * mass[:, None])
    np.testing.assert_allclose(ds["stiffness"], ds["sloshing_mass"] * ds["natural_frequency"] ** 2)
    np.testing.assert_allclose(ds["surface_position"].isel(surface=-1), TANK.free_surface_width(np.array(fills)) / 2)
    # normalised to max |shape| = 1 over the trace (the maximum may fall between samples, a
    # "high spot" inside the surface above half fill), positive at the +y wall
    assert float(np.abs(ds["surface_shape"]).max()) <= 1 + 1e-12
    assert np.all(ds["surface_shape"].isel(surface=-1) > 0)
    assert np.all(ds["symmetric_frequency_parameter"].isel(mode=0) > ds["frequency_parameter"].isel(mode=0))

    first = first_mode_parameters(fills, TANK, resolution=4)
    assert set(first.data_vars) == {"natural_frequency", "damping_ratio", "sloshing_mass", "sloshing_height",
                                    "stiffness", "damping", "fixed_mass", "fixed_height"}
    np.testing.assert_allclose(first["sloshing_mass"] + first["fixed_mass"], mass)
    np.testing.assert_allclose(first["stiffness"], first["sloshing_mass"] * first["natural_frequency"] ** 2)
    np.testing.assert_allclose(first["damping"],
                               2 * first["damping_ratio"] * first["sloshing_mass"] * first["natural_frequency"])
    np.testing.assert_allclose(first["natural_frequency"], ds["natural_frequency"].sel(mode=1))
    params = spring_mass_parameters(sloshing_modes(0.3, 0.3, n_modes=1, resolution=4), TANK)
    np.testing.assert_allclose(params["spring_height"], first["sloshing_height"].isel(fill=0))


def test_plots_take_overlays_and_label_axes():
    ds = theory_dataset([0.2, 0.5, 0.8], TANK, n_modes=2, resolution=2, n_surface=9)
    overlays = {"paper Table 3": ([0.1, 0.5, 0.9], [5.75, 6.11, 6.62])}
    fig = plot_frequency_vs_fill(ds, modes=(1, 2), overlays=overlays)
    ax = fig.axes[0]
    assert "rad/s" in ax.get_ylabel() and "fill" in ax.get_xlabel()
    assert "paper Table 3" in [t.get_text() for t in ax.get_legend().get_texts()]
    fig = plot_mass_ratio_vs_fill(ds, overlays={"fit": ([0.5], [0.6])})
    assert len(fig.axes[0].collections) == 1
    plot_surface_shapes(ds, fill=0.5)
    with pytest.raises(ValueError, match="modes"):
        plot_frequency_vs_fill(ds, modes=(3,))
    with pytest.raises(ValueError, match="overlay"):
        plot_frequency_vs_fill(ds, overlays={"bad": ([0.1, 0.2], [1.0])})
