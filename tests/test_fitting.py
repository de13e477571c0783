"""Eq. 9 fitting recovers known coefficients; the phase handling is exact."""

import numpy as np
import pytest

from sloshride import config
from sloshride.slosh import fitting

TRUE = {"A": 4.0, "B": -0.9, "C": 5.7, "D": -9.0}
#: The fit acceptance threshold of the default run (config `fit.min_r2`, the schema's default).
MIN_R2 = config.defaults("fit")["min_r2"]


def synthetic(noise, seed=0):
    t = np.arange(0.1, 5.0 + 1e-9, 0.01)
    m = fitting.damped_sinusoid(t - 0.1, **TRUE)
    rng = np.random.default_rng(seed)
    return t, m + noise * np.abs(m).max() * rng.standard_normal(t.size)


def test_recovers_known_coefficients_from_noisy_data():
    t, m = synthetic(noise=0.02)
    res = fitting.fit_moment(t, m, t0=0.1, min_r2=MIN_R2)
    assert res.ok, res.flags
    # 2 % white noise on 491 samples: the stderr of B, C is ~1e-2; require 3 % (B) and 0.5 % (C)
    assert res.values["B"] == pytest.approx(TRUE["B"], rel=0.03)
    assert res.values["C"] == pytest.approx(TRUE["C"], rel=0.005)
    assert res.values["A"] == pytest.approx(TRUE["A"], rel=0.05)
    assert res.values["D"] == pytest.approx(TRUE["D"], rel=0.03)
    # the true values lie within 4 standard errors
    for k in fitting.COEFFICIENTS:
        assert abs(res.values[k] - TRUE[k]) < 4 * res.stderr[k]
    assert res.r2 > 0.99


def test_noise_free_fit_is_exact():
    t, m = synthetic(noise=0.0)
    res = fitting.fit_moment(t, m, t0=0.1, options={"loss": "linear", "ftol": 1e-12, "xtol": 1e-12}, min_r2=MIN_R2)
    for k in fitting.COEFFICIENTS:
        assert res.values[k] == pytest.approx(TRUE[k], rel=1e-6)


def test_rotate_phase_is_the_same_curve():
    x = np.linspace(0, 10, 200)
    a2, d2 = fitting.rotate_phase(3.0, -2.0, 0.4, -1.1)
    np.testing.assert_allclose(3 * np.sin(x + 0.4) - 2 * np.cos(x + 0.4),
                               a2 * np.sin(x - 1.1) + d2 * np.cos(x - 1.1), atol=1e-12)


def test_pure_noise_is_flagged():
    t = np.arange(0, 5, 0.01)
    m = np.random.default_rng(3).standard_normal(t.size)
    res = fitting.fit_moment(t, m, t0=0.0, min_r2=MIN_R2)
    assert not res.ok
    assert any("poor fit" in f for f in res.flags)


def test_too_few_samples():
    with pytest.raises(ValueError, match="needs the free decay"):
        fitting.fit_moment(np.arange(5) * 0.01, np.zeros(5), t0=0.1, min_r2=MIN_R2)
