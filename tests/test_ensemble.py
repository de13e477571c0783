"""Monte-Carlo ensemble statistics (sloshride.stages.ensemble): two-level estimator, intervals, gathering."""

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
    ratio, lo, hi = ensemble.ratio_interval(ensemble.two_level(a, a), ensemble.two_level(b, b))
    assert np.median(ratio) == pytest.approx(2.0, rel=0.01)
    assert 0.93 <= np.mean((lo <= 2.0) & (hi >= 2.0)) <= 0.97


def test_two_level_mean_is_unbiased_and_its_interval_covers():
    """x_stage = x_lin + a positive jump in 20 % of the records; the stage tyre on 20 of 120 records: the two-level
    mean covers E[x_stage] = 1 + 0.2 in 95 % of 2000 ensembles (the jump's share of the variance, 0.16 / 20 against
    1 / 120, must be counted at its weight N / n), with a narrower interval than 20 stage records alone."""
    rng = np.random.default_rng(7)
    lin = 1.0 + rng.standard_normal((120, 2000))
    stage = lin + 1.0 * (rng.random((120, 2000)) < 0.2)
    subset = np.isin(np.arange(1, 121), ensemble.unilateral_seeds(120, 20))
    m, lo, hi = ensemble.interval(*ensemble.two_level(lin, np.where(subset[:, None], stage, np.nan)))
    assert 0.93 <= np.mean((lo <= 1.2) & (hi >= 1.2)) <= 0.97
    _, lo_alone, hi_alone = ensemble.interval(*ensemble.two_level(stage[subset], stage[subset]))
    # expected width ratio sqrt(1 / 120 + 0.16 / 20) / sqrt(1.16 / 20) = 0.53
    assert np.median(hi - lo) < 0.6 * np.median(hi_alone - lo_alone)
    # all records nonlinear: the plain mean; proportional pairs: a point
    m, lo, hi = ensemble.interval(*ensemble.two_level(lin, stage))
    np.testing.assert_allclose(m, stage.mean(axis=0), rtol=1e-13)
    b = np.array([1.0, 2.0, 3.0, 5.0])
    ratio, lo, hi = ensemble.ratio_interval(ensemble.two_level(3 * b, 3 * b), ensemble.two_level(b, b))
    assert ratio == pytest.approx(3.0, rel=1e-15) and hi - lo == pytest.approx(0.0, abs=1e-7)


def test_unilateral_seeds_spread_over_the_batches():
    assert ensemble.unilateral_seeds(10, 4) == [1, 4, 7, 10]
    assert ensemble.unilateral_seeds(3, 20) == [1, 2, 3]


def records():
    n = 5
    rng = np.random.default_rng(1)
    rms = rng.lognormal(-2, 0.2, (2, 1, n, 2, 2))
    rms[1] = rms[0]
    rms[1, :, 1:4] *= 1.5  # seeds 2-4 differ with the stage tyre
    rms[1, :, [0, 4]] = np.nan  # seeds 1 and 5 linear only
    rms[..., 1] = 1.1 * rms[..., 0]  # slosh on: 10 % more in every record
    ds = xr.Dataset({"roll_angle_rms": (("tyre", "road", "seed", "fill", "slosh"), rms,
                                        {"units": "rad", "long_name": "r"}),
                     "roll_angle_rms_slosh_change": (("tyre", "road", "seed", "fill"), rms[..., 1] / rms[..., 0] - 1,
                                                     {"units": "1", "long_name": "c"}),
                     "lift_off": (("tyre", "road", "seed", "fill", "slosh"), np.ones((2, 1, n, 2, 2)),
                                  {"units": "1", "long_name": "l"})},
                    coords={"tyre": list(ensemble.TYRES), "road": ["iso_E"], "seed": np.arange(1, n + 1),
                            "fill": [0.1, 0.5], "slosh": [0, 1]})
    ds["lift_off"][0] = 0.0  # the linear tyre "pulls" only in seeds 1 and 5; the stage's always lifts
    ds["lift_off"][0, :, [0, 4]] = 1.0
    ds["lift_off"][1, :, [0, 4]] = np.nan
    return ds


def test_statistics_pool_records_and_form_slosh_changes_from_the_pools():
    rec = records()
    st = ensemble.statistics(rec, attrs={})
    assert list(st.statistic.values) == ["mean", "ci_low", "ci_high"]
    lin, stage = rec.roll_angle_rms.sel(tyre="linear"), rec.roll_angle_rms.sel(tyre="stage")
    pooled = np.sqrt((lin**2).mean("seed") + (stage**2 - lin**2).mean("seed"))
    np.testing.assert_allclose(st.roll_angle_rms.sel(statistic="mean"), pooled.transpose("fill", "road", "slosh"))
    np.testing.assert_allclose(st.roll_angle_rms_slosh_change.sel(statistic="mean"), 0.1, rtol=1e-12)
    np.testing.assert_allclose(st.linear_roll_angle_rms_slosh_change.sel(statistic="mean"), 0.1, rtol=1e-12)
    np.testing.assert_array_equal(st.lift_off.sel(statistic="mean"), 1.0)  # from the stage-tyre records only
    assert st.attrs["n_records"] == 5 and st.attrs["n_records_stage_tyre"] == 3


def test_gather_needs_every_seed_once():
    rec = records()
    gathered = ensemble.gather([rec.isel(seed=[2, 3, 4]), rec.isel(seed=[0, 1])], seeds=5)
    assert list(gathered.seed.values) == [1, 2, 3, 4, 5]
    with pytest.raises(ValueError, match="expected 1 .. 5 once each"):
        ensemble.gather([rec.isel(seed=[0, 1])], seeds=5)


def test_diverged_records_are_counted_and_left_out():
    rec = records()
    rec["roll_angle_rms"][1, 0, 1, 0, 1] = np.inf  # seed 2 rolls over with the stage tyre, fill 0.1, slosh on
    st = ensemble.statistics(rec, attrs={})
    assert int(st.diverged_records.sel(fill=0.1, road="iso_E", slosh=1)) == 1
    assert int(st.diverged_records.sum()) == 1
    assert np.isfinite(st.roll_angle_rms).all() and np.isfinite(st.roll_angle_rms_slosh_change).all()
