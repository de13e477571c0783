"""A free-decay dataset (excitations: [free_decay]): Eq. 9 fit from the first time, m1 and h1 from linear theory."""

import numpy as np
import xarray as xr

from sloshride.slosh import fitting
from sloshride.stages import extraction
from sloshride.tank import Tank
from sloshride.theory import modes as theory

TANK = Tank(radius=0.3, length=1.0, density=1000.0)


def _moments(omega, xi, fills=(0.3, 0.6)):
    t = 0.5 + 0.01 * np.arange(400)  # the file starts at 0.5 s: the fit origin is the first time
    tt = t - t[0]
    m = np.stack([fitting.damped_sinusoid(tt, A=40.0 * f, B=-xi * omega, C=omega * np.sqrt(1 - xi**2), D=5.0,
                                          phi0=0.0) for f in fills])
    return xr.Dataset({"moment": (("fill", "time"), m)}, coords={"fill": list(fills), "time": t},
                      attrs={"excitation": "free_decay"})


def test_free_decay_gets_the_fit_and_the_theory_mass_method(caplog):
    omega, xi = 5.0, 0.03
    moments = _moments(omega, xi)
    assert extraction.is_free_decay(moments) and extraction.fit_origin(moments, {"type": "step"}) == 0.5
    fits = extraction.fit_dataset(moments, t0=0.5, options={}, min_r2=0.95)
    params = extraction.parameters_dataset(moments, fits, tank=TANK, spec=None, methods=["paper", "constrained"],
                                           options={}, min_r2=0.95, max_dt=1e-3, heights="circular")
    assert list(params.identification.values) == ["paper", "constrained", "decay_theory_mass"]
    p = params.sel({"identification": "decay_theory_mass"})
    np.testing.assert_allclose(p.natural_frequency, omega, rtol=1e-6)
    np.testing.assert_allclose(p.damping_ratio, xi, rtol=1e-5)
    linear = theory.first_mode_parameters([0.3, 0.6], TANK)
    np.testing.assert_array_equal(p.sloshing_mass, linear.sloshing_mass)
    np.testing.assert_array_equal(p.sloshing_height, linear.sloshing_height)
    np.testing.assert_allclose(p.stiffness, linear.sloshing_mass * omega**2, rtol=1e-5)
    assert all("from linear theory" in f for f in p.flags.values) and p.usable.values.tolist() == [1, 1]
    for method in ("paper", "constrained"):
        skipped = params.sel({"identification": method})
        assert np.isnan(skipped.sloshing_mass).all() and skipped.usable.values.tolist() == [0, 0]
        assert all(f.startswith(f"skipped: the {method} method needs the excitation") for f in skipped.flags.values)
