"""Monte-Carlo ensemble statistics (sloshride.stages.ensemble): estimators, intervals, gathering."""

import numpy as np
import pytest
import xarray as xr

from sloshride.stages import ensemble


def test_ratio_interval_covers_the_true_ratio():
    """2000 ensembles of 60 correlated pairs (a = b (2 + noise), b lognormal): the delta-method 95 % interval of
    mean(a) / mean(b) holds the true ratio 2 in 95 % of them (binomial SD 0.5 %; allowed +-2 %)."""
    rng = np.random.default_rng(5)
    b = rng.lognormal(0.0, 0.5, (60, 2000))
    a = b * (2.0 + 0.3 * rng.standard_normal((60, 2000)))
    ratio, lo, hi = ensemble.ratio_interval(a, b)
    assert np.median(ratio) == pytest.approx(2.0, rel=0.01)
    assert 0.93 <= np.mean((lo <= 2.0) & (hi >= 2.0)) <= 0.97


def test_ratio_interval_of_exactly_proportional_pairs_is_a_point():
    b = np.array([1.0, 2.0, 3.0, 5.0])
    ratio, lo, hi = ensemble.ratio_interval(3 * b, b)
    assert ratio == pytest.approx(3.0, rel=1e-15) and hi - lo == pytest.approx(0.0, abs=1e-7)


def test_mean_and_rms_intervals():
    v = np.array([1.0, 2.0, 3.0, 4.0, np.nan])
    m, lo, hi = ensemble.mean_interval(v)
    assert m - lo == pytest.approx(hi - m, rel=1e-14)
    # t(0.975, 3) = 3.182446305284263; sd of 1..4 = sqrt(5/3)
    assert m == 2.5 and hi - m == pytest.approx(3.182446305284263 * np.sqrt(5 / 3) / 2, rel=1e-12)
    r, rlo, rhi = ensemble.rms_interval(np.full(6, 0.3))
    assert (r, rlo, rhi) == pytest.approx((0.3, 0.3, 0.3), rel=1e-14)  # the pooled r.m.s. of equal records


def records(n=5):
    rng = np.random.default_rng(1)
    rms = rng.lognormal(-2, 0.2, (1, n, 2, 2))
    rms[..., 1] = 1.1 * rms[..., 0]  # slosh on: 10 % more in every record
    ds = xr.Dataset({"roll_angle_rms": (("road", "seed", "fill", "slosh"), rms, {"units": "rad", "long_name": "r"}),
                     "roll_angle_rms_slosh_change": (("road", "seed", "fill"), rms[..., 1] / rms[..., 0] - 1,
                                                     {"units": "1", "long_name": "c"}),
                     "lift_off": (("road", "seed", "fill", "slosh"), np.zeros((1, n, 2, 2)),
                                  {"units": "1", "long_name": "l"})},
                    coords={"road": ["iso_E"], "seed": np.arange(1, n + 1), "fill": [0.1, 0.5], "slosh": [0, 1]})
    return ds


def test_statistics_pool_records_and_form_slosh_changes_from_the_pools():
    rec = records()
    st = ensemble.statistics(rec, attrs={})
    assert list(st.statistic.values) == ["mean", "ci_low", "ci_high"]
    pooled = np.sqrt((rec.roll_angle_rms**2).mean("seed"))
    np.testing.assert_allclose(st.roll_angle_rms.sel(statistic="mean"), pooled.transpose("fill", "road", "slosh"))
    np.testing.assert_allclose(st.roll_angle_rms_slosh_change.sel(statistic="mean"), 0.1, rtol=1e-12)
    assert st.lift_off.sel(statistic="mean").max() == 0.0
    assert st.attrs["n_records"] == 5


def test_gather_needs_every_seed_once():
    rec = records(4)
    assert list(ensemble.gather([rec.isel(seed=[2, 3]), rec.isel(seed=[0, 1])], seeds=4).seed.values) == [1, 2, 3, 4]
    with pytest.raises(ValueError, match="expected 1 .. 4 once each"):
        ensemble.gather([rec.isel(seed=[0, 1])], seeds=4)
