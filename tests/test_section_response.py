"""Forced free-surface response of any single-chamber section (sloshride.theory.section_response).

Known answers: a slow ramp of the acceleration leaves the free surface at the level normal to the effective
gravity, eta = -(a/g)(y - y_S) with y_S the still surface's centre (quasi-static: the dynamic part of each mode is
of order 1 / (omega_1 T) = 1e-3 for the 200 s ramp, asserted 3e-3 of the elevation); the circle solved through
the section path against the conformal forced response of sloshride.theory.response (independent modes; measured
at most 2.6e-3 of the peak elevation at fills 0.3 / 0.5 / 0.8 under the paper's 4 Hz harmonic, asserted 5e-3).
"""

import numpy as np
import pytest

from sloshride import GRAVITY
from sloshride.slosh import excitation
from sloshride.tank import Tank
from sloshride.theory import modes, response, section_response


def _ramp(a0: float, duration: float, dt: float) -> np.ndarray:
    return a0 * np.linspace(0.0, 1.0, int(round(duration / dt)) + 1)


@pytest.mark.parametrize("tank", [
    Tank(0.3, 1.0, 1000.0, shape="elliptical", width=0.76, height=0.47),
    # lopsided: the still surface's centre is off the axis (y_S = 0.1 at half fill), so the centre term counts
    Tank(0.3, 1.0, 1000.0, shape="polygon", vertices=[[-0.3, 0.0], [0.3, 0.0], [0.5, 0.6], [-0.3, 0.6]]),
], ids=["ellipse", "lopsided polygon"])
def test_a_slow_ramp_levels_the_surface_normal_to_the_effective_gravity(tank):
    a0, duration, dt, fill = 1.0, 200.0, 0.05, 0.5
    r = section_response.surface_elevation(tank, fill, _ramp(a0, duration, dt), dt, snapshot_times=[duration],
                                           n_modes=4)
    y = r.lateral_position.values
    centre = 0.5 * (y[0] + y[-1])
    expected = -(a0 / GRAVITY) * (y - centre)
    assert np.max(np.abs(r.elevation.values[0] - expected)) < 3e-3 * np.max(np.abs(expected))
    assert float(tank.free_surface_width(fill)) == pytest.approx(y[-1] - y[0], rel=1e-12)


@pytest.mark.parametrize("fill", [0.3, 0.5, 0.8])
def test_the_circle_through_the_section_path_is_the_conformal_response(fill):
    dt = 1e-3
    accel = excitation.acceleration({"type": "harmonic", "amplitude": 0.02, "frequency": 4.0}, dt * np.arange(1801))
    snaps = [0.3, 0.6, 0.9, 1.2, 1.5, 1.8]
    circle = Tank(0.3, 1.0, 1000.0)
    ref = response.forced_response(modes.sloshing_modes(fill, 0.3, n_modes=4), circle, accel, dt,
                                   snapshot_times=snaps, n_surface=41)
    ours = section_response.surface_elevation(Tank(0.3, 1.0, 1000.0, shape="elliptical", width=0.6, height=0.6),
                                              fill, accel, dt, snapshot_times=snaps, n_modes=4)
    np.testing.assert_allclose(ours.lateral_position.values, ref.lateral_position.values, rtol=0, atol=1e-12)
    peak = np.max(np.abs(ref.elevation.values))
    assert np.max(np.abs(ours.elevation.values - ref.elevation.values)) < 5e-3 * peak
    # modes 1-4: measured at most 2.5e-4 (mode 4, fill 0.3), the two discretisations of the higher modes
    np.testing.assert_allclose(ours.natural_frequency.values, ref.natural_frequency.values, rtol=1e-3)


def test_modal_states_are_the_forced_response_s():
    dt, fill = 1e-3, 0.5
    accel = excitation.acceleration({"type": "step", "acceleration": 5.0, "duration": 0.1}, dt * np.arange(2001))
    m = modes.sloshing_modes(fill, 0.3, n_modes=2)
    ref = response.forced_response(m, Tank(0.3, 1.0, 1000.0), accel, dt)
    y, a = response.modal_states(ref.natural_frequency.values, ref.damping_ratio.values, accel, dt, [0.5, 1.2345])
    np.testing.assert_allclose(y[0], ref.modal_displacement.sel(time=0.5, method="nearest").values, rtol=1e-9)
    assert a[1] == pytest.approx(0.0) and a[0] == pytest.approx(0.0)
    with pytest.raises(ValueError, match="times must lie in"):
        response.modal_states([1.0], [0.0], accel, dt, [3.0])


def test_compartments_are_refused():
    with pytest.raises(ValueError, match="one chamber"):
        section_response.surface_elevation(Tank(0.3, 1.0, 1000.0, compartments=[0.0]), 0.5, np.zeros(3), 0.1,
                                           snapshot_times=[0.1], n_modes=1)
