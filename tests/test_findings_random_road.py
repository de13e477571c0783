"""Random-road findings blocks: they read the expected values and ensemble statistics they name."""

import numpy as np
import xarray as xr

from sloshride.stages import findings


def datasets():
    coords = {"fill": [0.1, 0.5], "road": ["iso_E"], "slosh": [0, 1]}
    e = xr.Dataset(coords=coords, attrs={"record_duration": 20.0})
    q = xr.Dataset(coords={"statistic": ["mean", "ci_low", "ci_high"], **coords}, attrs={"n_records": 8,
                                                                                        "record_duration": 300.0})
    for k, (name, _) in enumerate(findings.RANDOM_ROAD):
        e[name] = (("fill", "road"), [[0.01 * (k + 1)], [0.02 * (k + 1)]])
        # ensemble: (k + 1) / 10 pp below the expected value; the interval +-0.3 pp at fill 0.1, +-3 pp at fill 0.5
        mean = e[name].values - 0.001 * (k + 1)
        q[name] = (("statistic", "fill", "road"), np.stack([mean, mean - [[0.003], [0.03]], mean + [[0.003], [0.03]]]))
    for name, v in {"tyre_lift_off_left": 0.02, "tyre_lift_off_right": 0.01, "lift_off_rate": 0.05, "lift_off": 0.6,
                    "roll_angle_peak": np.radians(10.0)}.items():
        e[name] = (("fill", "road", "slosh"), np.full((2, 1, 2), v))
    for name, v in {"tyre_lift_off_left": 0.01, "tyre_lift_off_right": 0.03, "lift_off": 0.9,
                    "roll_angle_peak": np.radians(9.0)}.items():
        q[name] = (("statistic", "fill", "road", "slosh"), np.stack([np.full((2, 1, 2), v * f) for f in (1, 0.9, 1.1)]))
    return e, q


def test_random_road_table_rows():
    e, q = datasets()
    lines = findings.random_road_table(e, q).splitlines()
    assert "8 records of 300.0 s" in lines[0]
    assert lines[2] == "| iso_E | 0.1 | r.m.s. roll | +1.0 % | +0.9 % [+0.6, +1.2] | yes | +0.1 |"
    half = lines[2 + len(findings.RANDOM_ROAD)]
    assert half == "| iso_E | 0.5 | r.m.s. roll | +2.0 % | +1.9 % [-1.1, +4.9] | no | +0.1 |"


def test_lift_off_table_rows():
    e, q = datasets()
    row = findings.lift_off_table(e, q).splitlines()[2]
    assert row == ("| iso_E | 0.1 | 2.00 | 3.00 [2.70, 3.30] | 0.050 | 0.60 | 0.90 | 10.00 | 9.00 [8.10, 9.90] |")


def test_conclusion_per_indicator():
    e, q = datasets()
    text = findings.random_road_conclusion(e, q, road="iso_E")
    first = text.splitlines()[0]
    assert first.startswith("- r.m.s. roll: expected +1.0 % at 0.1, +2.0 % at 0.5 (fill)")
    assert "distinguishable from zero at fill 0.1." in first and "The size of the expected effect grows" in first
    assert text.splitlines()[-2] == ("- Largest gap between the expected value (linear tyre) and the ensemble mean, "
                                     "per fill: 0.1: 0.5 pp (r.m.s. dyn. tyre load; wheel off the ground 3.00 % of "
                                     "the time); 0.5: 0.5 pp (r.m.s. dyn. tyre load; wheel off the ground 3.00 % of "
                                     "the time).")
    assert text.splitlines()[-1] == ("- Time with a wheel off the ground, slosh on, worse side: 0.1: 2.00 % (linear "
                                     "Gaussian estimate) against 3.00 [2.70, 3.30] % (ensemble); 0.5: 2.00 % (linear "
                                     "Gaussian estimate) against 3.00 [2.70, 3.30] % (ensemble).")


def test_trend_names_zero_and_sign_changes():
    assert findings._trend([1e-12, -1e-11, 0.0], [0.1, 0.5, 0.9]).startswith("The expected effect is zero")
    assert findings._trend([-0.016, -0.029, 0.035], [0.1, 0.5, 0.9]) == (
        "The size of the expected effect grows with the fill (the liquid mass), changing sign between 0.5 and 0.9.")
    assert findings._trend([0.009, 0.076, -0.013], [0.1, 0.5, 0.9]) == (
        "The size of the expected effect does not grow with the fill (the liquid mass), changing sign between 0.5 "
        "and 0.9.")


def test_round_off_is_not_an_effect():
    """The heave of the symmetric car cannot change with the lateral slosh: a change of 1e-15 either side of the
    separately solved systems is round-off, not distinguishable from zero, and prints without a sign."""
    tiny = xr.DataArray([1e-15, 5e-16, 2e-15], dims="statistic", coords={"statistic": ["mean", "ci_low", "ci_high"]})
    assert findings._distinct(tiny) == "no"
    assert findings._ci(-tiny) == "+0.0 % [+0.0, +0.0]"
    assert findings._distinct(tiny * 1e9) == "yes"
