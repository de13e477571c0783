"""Sloshing of any section (sloshride.theory.section_fem) against known answers.

Tolerances: the issue's 1e-5 on lambda_1 for the circle (the conformal reference is good to 2.3e-7). For the
rectangle (right-angle corners, a smooth solution) the error falls like h^4 (factor 16-20 from resolution 48
to 96); at the default resolution 48 it is at most 3.5e-8 / 3.9e-6 in kappa_1 / kappa_3, 4.4e-8 / 7.0e-6 in
m_1 / m_3, 2.2e-6 / 2.0e-5 in h_1 / h_3 and 6.8e-7 in the first symmetric kappa (docs/model/sections.md),
asserted with a factor of about 10; other quantities of the circle likewise (measured error times 10).
"""

import numpy as np
import pytest

from sloshride import config, section
from sloshride.tank import Tank
from sloshride.theory import modes, section_fem

G = modes.GRAVITY
THEORY_FILLS = [round(0.05 * k, 6) for k in range(1, 20)]


def _rectangle(width, height, walls=()):
    return section.polygon([[-width / 2, 0], [width / 2, 0], [width / 2, height], [-width / 2, height]], walls)


@pytest.mark.parametrize("fill", THEORY_FILLS)
def test_circle_against_the_conformal_fem(fill):
    (chamber, count), = section_fem.section_modes(section.circular(1.0), fill, n_modes=1)
    reference = modes.sloshing_modes(fill, 1.0, n_modes=1)
    assert count == 1
    assert chamber.kappa[0] == pytest.approx(reference.frequency_parameter[0], rel=1e-5)
    # measured at most 5.6e-6 (fill 0.95) and 3.3e-8: asserted times 10
    assert chamber.sloshing_mass[0] / chamber.area == pytest.approx(reference.sloshing_mass_ratio[0], rel=6e-5)
    # the wall pressure passes through the centre: arm = R, so h1 = R - g / omega^2
    assert chamber.wall_moment[0] / chamber.wall_force[0] == pytest.approx(1.0, rel=4e-7)


def test_circle_half_fill_lambda():
    (chamber, _), = section_fem.section_modes(section.circular(1.0), 0.5, n_modes=1)
    assert round(float(chamber.kappa[0]), 4) == 1.3557


@pytest.mark.parametrize("fill", [0.25, 0.5, 0.75])
def test_circle_heights_and_damping(fill):
    p = section_fem.first_mode(section.circular(0.3), fill, gravity=G, viscosity=1e-6)
    reference = modes.sloshing_modes(fill, 0.3, n_modes=1)
    # measured at most 3.0e-8, 6.9e-8 and 2.5e-6 (h0, h1, damping at 0.25-0.75): asserted times 10
    assert p["fixed_height"] == pytest.approx(0.3, rel=3e-7)
    assert p["metacentre_height"] == pytest.approx(0.3, rel=1e-13)
    assert p["sloshing_height"] == pytest.approx(0.3 - G / p["natural_frequency"] ** 2, rel=7e-7)
    assert p["damping_ratio"] == pytest.approx(modes.stokes_damping_ratio(reference)[0], rel=3e-5)


def _ellipse_kappa_ritz(a: float, b: float, fill: float, degree: int, points: int = 80) -> float:
    """kappa_1 = omega_1^2 / g of the ellipse (semi-axes a lateral, b vertical) filled to ``fill <= 1/2`` by an
    independent method: Rayleigh-Ritz over the harmonic polynomials Re s^n (n odd) and Im s^n (n even),
    s = (y + i z) / L with the origin at the free surface's centre - the ones odd in y (antisymmetric modes).
    kappa_1 is the least value of int |grad phi|^2 over the liquid / int phi^2 over the free surface (the wall
    condition natural), an upper bound that decreases with the degree (the segment is convex, the harmonic
    polynomials complete). Quadrature: unit-circle coordinates y = a u, z = b (v - v0) with u = w sin(theta)
    (w the surface half-width) and v Gauss-Legendre from the wall to the level v0 = 2 fill - 1.
    """
    v0 = 2 * fill - 1
    w = np.sqrt(1 - v0**2)
    x, wx = np.polynomial.legendre.leggauss(points)
    u, du = w * np.sin(0.5 * np.pi * x), w * np.cos(0.5 * np.pi * x) * 0.5 * np.pi * wx
    bottom = -np.sqrt(1 - u**2)[:, None]
    v = bottom + (v0 - bottom) * 0.5 * (x[None, :] + 1)
    weight = du[:, None] * (v0 - bottom) * 0.5 * wx[None, :] * a * b
    scale = max(a * w, b)
    s = (a * u[:, None] + 1j * b * (v - v0)) / scale
    y, wy = a * w * x, a * w * wx  # the free surface |y| < a w
    gradients, traces = [], []
    for n in range(1, degree + 1):
        ds = n * s ** (n - 1) / scale  # d/dy of s^n (analytic: d/dz = i d/dy)
        if n % 2:  # Re s^n: grad = (Re, -Im) of the derivative
            gradients.append((ds.real, -ds.imag))
            traces.append((y / scale) ** n)
        else:  # Im s^n: grad = (Im, Re); it vanishes on the free surface
            gradients.append((ds.imag, ds.real))
            traces.append(np.zeros_like(y))
    k = np.array([[np.sum(weight * (gi[0] * gj[0] + gi[1] * gj[1])) for gj in gradients] for gi in gradients])
    m = np.array([[np.sum(wy * ti * tj) for tj in traces] for ti in traces])
    c = np.linalg.cholesky(k)
    return float(1 / np.linalg.eigvalsh(np.linalg.solve(c, np.linalg.solve(c, m).T)).max())


@pytest.mark.parametrize("fill", [0.1, 0.3, 0.5])
def test_ellipse_against_harmonic_polynomial_ritz(fill):
    a, b = 0.8, 0.5  # width / height 1.6, as the shape comparison's ellipse
    ritz = [_ellipse_kappa_ritz(a, b, fill, degree) for degree in (12, 16, 20)]
    # an upper bound that does not increase with the degree, to round-off (where the sequence has converged,
    # fill 0.1, consecutive degrees differ by 5e-15 relative); its last step bounds its own error (measured at
    # most 2e-7 relative, at half fill)
    assert ritz[0] * (1 + 1e-12) >= ritz[1] and ritz[1] * (1 + 1e-12) >= ritz[2]
    step = abs(ritz[1] - ritz[2]) / ritz[2]
    assert step < 1e-6
    (chamber, count), = section_fem.section_modes(section.elliptical(2 * a, 2 * b), fill, n_modes=1)
    assert count == 1
    # FEM at resolution 48 against Ritz (measured at most 6e-8): 10 x the Ritz step, at least 1e-7
    assert chamber.kappa[0] == pytest.approx(ritz[2], rel=max(10 * step, 1e-7))


@pytest.mark.parametrize("depth", [0.1, 0.3, 0.6])
def test_rectangle_closed_forms(depth):
    width, height = 1.0, 0.8
    (chamber, _), = section_fem.section_modes(_rectangle(width, height), depth / height, n_modes=2)
    n = np.array([1, 3])  # laterally excited: odd n
    k = n * np.pi / width
    assert np.all(np.abs(chamber.kappa / (k * np.tanh(k * depth)) - 1) < [5e-7, 5e-5])
    mass = 8 * width * np.tanh(k * depth) / (depth * n**3 * np.pi**3)
    assert np.all(np.abs(chamber.sloshing_mass / chamber.area / mass - 1) < [5e-7, 1e-4])
    # h_n = M/F - g/omega^2 from side-wall and bottom pressure: h - (2/k) tanh(k h / 2)
    h = depth - 2 / k * np.tanh(k * depth / 2)
    assert np.all(np.abs(chamber.spring_height / h - 1) < [3e-5, 3e-4])
    # symmetric (even n) modes are not excited laterally and lie in between
    assert chamber.symmetric_kappa[0] == pytest.approx(2 * np.pi / width * np.tanh(2 * np.pi / width * depth),
                                                       rel=1e-5)


def test_compartmented_rectangle_is_rectangles_of_the_chamber_widths():
    width, height, depth = 1.0, 0.8, 0.3
    walls = (-0.1, 0.2)
    chambers = section_fem.section_modes(_rectangle(width, height, walls), depth / height, n_modes=1)
    widths = np.diff([-width / 2, *walls, width / 2])
    assert [count for _, count in chambers] == [1, 1, 1]
    for (chamber, _), w in zip(chambers, widths):
        # the mesh size is fixed by the section height: relative to a chamber of width w the error grows like
        # (width / w)^4 (measured 9e-7 for w = 0.3)
        k = np.pi / w
        assert chamber.kappa[0] == pytest.approx(k * np.tanh(k * depth), rel=1e-5)
        assert chamber.sloshing_mass[0] == pytest.approx(8 * np.tanh(k * depth) / (w * k**3), rel=1e-5)
    p = section_fem.first_mode(_rectangle(width, height, walls), depth / height, gravity=G, viscosity=1e-6)
    k = np.pi / widths.max()
    assert p["natural_frequency"] == pytest.approx(np.sqrt(G * k * np.tanh(k * depth)), rel=1e-5)


def test_mirror_chambers_are_solved_once_and_counted_twice():
    whole = section_fem.first_mode(section.circular(0.3, [0.0]), 0.5, gravity=G, viscosity=1e-6)
    (half, count), = section_fem.section_modes(section.circular(0.3, [0.0]), 0.5, n_modes=1)
    assert count == 2
    assert whole["sloshing_area"] == 2 * half.sloshing_mass[0]
    assert whole["liquid_area"] == pytest.approx(np.pi * 0.09 / 2, rel=1e-14)


def test_theory_source_for_a_non_circular_tank():
    tank = Tank(0.3, 1.0, 1000.0, shape="elliptical", width=0.76, height=0.47)
    p = modes.first_mode_parameters([0.5], tank)
    mass = float(tank.liquid_mass(0.5))
    assert float(p.fixed_mass[0] + p.sloshing_mass[0]) == pytest.approx(mass, rel=1e-14)
    assert p.attrs["section_shape"] == "elliptical"
    # the circle through the same path gives the circular-wall heights
    circle = modes.first_mode_parameters([0.5], Tank(0.3, 1.0, 1000.0, shape="circular", compartments=[0.0]))
    assert float(circle.fixed_height[0]) != pytest.approx(0.3, rel=1e-3)  # walls: no longer through the axis


def test_default_circular_tank_is_unchanged():
    plain = modes.first_mode_parameters([0.3, 0.5], Tank(0.3, 1.0, 1000.0))
    configured = modes.first_mode_parameters([0.3, 0.5], Tank(0.3, 1.0, 1000.0, shape="circular", compartments=[]))
    assert plain.identical(configured)


def test_constrained_identification_uses_the_section_heights():
    """Synthetic moment of the equivalent model with the elliptical section's theory heights (step 5 m/s^2,
    0.1 s): the fit tied to the section's wall (a1, z_M) recovers the model; the circular ties cannot."""
    from sloshride.slosh import equivalent, excitation

    tank = Tank(0.3, 1.0, 1000.0, shape="elliptical", width=0.76, height=0.47)
    fill = 0.5
    p = section_fem.first_mode(tank.section, fill, gravity=G, viscosity=1e-6)
    mass = float(tank.liquid_mass(fill))
    m1 = tank.density * tank.length * p["sloshing_area"]
    spec = {"type": "step", "acceleration": 5.0, "duration": 0.1}
    time = np.arange(0.0, 4.0, 1e-3)
    accel = excitation.acceleration(spec, time + 0.5e-3)
    moment = equivalent.moment_response(time, accel, omega=p["natural_frequency"], xi=0.02, m1=m1,
                                        h1=p["sloshing_height"], m0=mass - m1, h0=p["fixed_height"], g=G,
                                        hold="zoh")
    guess = {"natural_frequency": 1.1 * p["natural_frequency"], "damping_ratio": 0.05}
    kwargs = {"spec": spec, "liquid_mass": mass, "centroid_height": float(tank.centroid_height(fill)),
              "radius": 0.3, "guess": guess, "g": G, "min_r2": config.defaults("fit")["min_r2"],
              "max_dt": config.defaults("equivalent")["max_dt"], "heights": "circular"}
    fit, _, _, r2 = equivalent.constrained_method(time, moment, wall=(p["wall_arm"], p["metacentre_height"]),
                                                  **kwargs)
    assert fit["sloshing_mass"] == pytest.approx(m1, rel=1e-6)
    assert fit["natural_frequency"] == pytest.approx(p["natural_frequency"], rel=1e-8)
    assert fit["fixed_height"] == pytest.approx(p["fixed_height"], rel=1e-6)
    assert fit["sloshing_height"] == pytest.approx(p["sloshing_height"], rel=1e-6)
    circular, _, _, r2_circular = equivalent.constrained_method(time, moment, **kwargs)
    assert r2_circular < r2 and circular["fixed_height"] == 0.3
