"""The documented numbers are the generated findings: blocks quoted verbatim, the sync command, the tables."""

import numpy as np
import pytest
import xarray as xr
from conftest import ROOT

from sloshride.stages import findings

#: Blocks each hand-written page quotes (a block dropped from a page or from the generator fails here).
QUOTED_BLOCKS = {
    "README.md": {"roads", "halfcar-openfoam", "halfcar-agreement", "coupled-verdict", "coupled-resolution",
                  "rollover-static", "rollover-dynamic", "rollover-equivalent", "rollover-cfd", "random-road",
                  "random-road-lift-off",
                  "random-road-conclusion",
                  "shapes"},
    "docs/results.md": {"roads", "halfcar-openfoam", "halfcar-agreement", "halfcar-paper_table4", "drain",
                        "random-road", "random-road-lift-off", "random-road-conclusion",
                        "identification", "paper-method", "validation", "frequencies", "paper-tables",
                        "coupled-verdict", "shapes-cfd", "validation-openfoam_elliptical"},
    "docs/model/coupled.md": {"coupled-agreement", "coupled-one-way", "coupled-resolution"},
}
SYNC = ("python -m sloshride.stages.findings --sync README.md docs/results.md docs/model/coupled.md "
        "docs/findings.md results/summary/findings.md")


@pytest.fixture(scope="module")
def generated(default_workdir):
    return (default_workdir / "results/summary/findings.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("page", sorted(QUOTED_BLOCKS))
def test_pages_quote_the_generated_blocks(generated, page):
    """Each quoted block equals the fresh one up to one unit in the last printed place of a decimal number
    (:func:`findings.first_difference`): another CPU's BLAS kernel may round a last digit the other way; any
    other change (a word, an integer, a number by two units) fails."""
    quoted, made = findings.blocks((ROOT / page).read_text()), findings.blocks(generated)
    assert set(quoted) == QUOTED_BLOCKS[page]
    assert set(made) >= QUOTED_BLOCKS[page]
    for name in sorted(quoted):
        assert findings.first_difference(quoted[name], made[name]) is None, (
            f"{page} block {name!r} differs from results/summary/findings.md of the default run "
            f"({findings.first_difference(quoted[name], made[name])}); rerun `{SYNC}`")


@pytest.mark.slow
def test_docs_findings_is_the_generated_file(generated):
    """The whole file, compared as the blocks are (one unit in the last printed place)."""
    assert findings.first_difference((ROOT / "docs/findings.md").read_text(), generated) is None
    assert generated.startswith(findings.HEADER)


@pytest.mark.parametrize(("quoted", "made", "agree"), [
    ("m1 from -2.76e+12 kg", "m1 from -2.77e+12 kg", True),  # one unit of the last place (1e10 here)
    ("| 0.50 -> 0.62 | +10.0 % |", "| 0.51 -> 0.61 | +9.9 % |", True),
    ("0.995 is 1.00", "0.995 is 0.99", True), ("+0.0 %", "-0.0 %", True), ("9.99", "10.0", True),
    ("| 0.50 |", "| 0.52 |", False),  # two units: a real change
    ("-2.76e+12", "-2.78e+12", False), ("+0.1 %", "-0.1 %", False), ("2.00e+09", "2.00e+10", False),
    ("2/9 fills", "3/9 fills", False), ("73 ms", "74 ms", False),  # integers (counts, sample lags) are text
    ("fill_0.100", "fill_0.101", False), ("omega1 6.39", "omega2 6.39", False),  # names, not numbers
    ("good enough at bump 0.9", "good enough at bump 0.9, iso_E 0.5", False), ("0.5 kg", "0.5 kg.", False),
])
def test_first_difference_allows_only_the_last_printed_digit(quoted, made, agree):
    assert (findings.first_difference(quoted, made) is None) == agree
    assert (findings.first_difference(made, quoted) is None) == agree  # symmetric


def test_findings_of_the_test_run_are_complete(workdir):
    text = (workdir / "results/summary/findings.md").read_text()
    made = findings.blocks(text)
    assert {"roads", "halfcar-paper_table4", "halfcar-theory", "identification", "validation", "drain",
            "frequencies", "paper-tables", "paper-method", "rollover-static", "rollover-dynamic",
            "rollover-equivalent", "random-road", "random-road-lift-off", "random-road-conclusion"} <= set(made)
    assert "iso_E |" not in made["halfcar-paper_table4"]  # one record's slosh change is not shown as the effect
    assert "n/a" not in made["identification"]
    assert "(SYNTHETIC data, not CFD output or measurements)" in text.splitlines()[2]  # the test dataset says so


def test_sync_rewrites_quoted_blocks_and_copies_generated_files(tmp_path):
    source = tmp_path / "findings.md"
    source.write_text(findings.HEADER + "\n\n" + findings.block("a", "new A") + "\n" + findings.block("b", "B") + "\n")
    readme = tmp_path / "README.md"
    readme.write_text("intro\n" + findings.block("a", "old A") + "\ntext 1.5 %\n")
    copy = tmp_path / "docs.md"
    copy.write_text(findings.HEADER + "\nstale\n")
    assert findings.sync([readme, copy], source) == [str(readme), str(copy)]
    assert readme.read_text() == "intro\n" + findings.block("a", "new A") + "\ntext 1.5 %\n"
    assert copy.read_text() == source.read_text()
    assert findings.sync([readme, copy], source) == []  # idempotent
    readme.write_text(findings.block("gone", "x"))
    fresh = tmp_path / "fresh.md"
    fresh.write_text(findings.block("a", "old A"))
    with pytest.raises(ValueError, match=r"blocks \['gone'\] are not in"):
        findings.sync([fresh, readme], source)
    assert fresh.read_text() == findings.block("a", "old A")  # nothing written when a later target is bad


def test_halfcar_table_reads_the_indicators_it_names():
    # one road, one fill: hand-made indicators -> the row the table must print
    coords = {"fill": [0.5], "road": ["bump"], "slosh": [0, 1]}
    m = xr.Dataset(coords=coords)

    def put(name, off, on=None):
        m[name] = (("fill", "road", "slosh"), np.array([[[off, off if on is None else on]]]))

    put("load_transfer_ratio_peak", 0.5, 0.625)
    put("body_acceleration_wk_rms", 0.333)
    put("slosh_linearity_ratio", 0.0, 0.25)
    for name, change in (("roll_angle_rms", -0.023), ("suspension_deflection_rms", 0.1),
                         ("tyre_load_dynamic_rms", -0.05)):
        m[f"{name}_slosh_change"] = (("fill", "road"), [[change]])
    m["roll_angle_lag"] = (("fill", "road"), [[0.0734]])
    row = findings.halfcar_table(m).splitlines()[2]
    assert row == "| bump | 0.5 | -2.3 % | 0.50 -> 0.62 | +10.0 % | -5.0 % | 73 ms | 0.33 | 0.25 |"


def test_drain_table_is_the_largest_window_difference():
    from sloshride.stages.drain import WINDOW_METRICS
    ds = xr.Dataset({"fill": ("time", [0.9, 0.5, 0.1])}, attrs={"flow_rate_l_per_min": 25.0, "duration_s": 607.9,
                                                                  "dataset": "theory"})
    for i, k in enumerate(WINDOW_METRICS):  # window / frozen - 1 = +1 %, -(2 + i) %: the largest |.| is 2 + i
        ds[f"window_{k}"] = ("window", [1.01, 1.0 - 0.01 * (2 + i)])
        ds[f"frozen_{k}"] = ("window", [1.0, 1.0])
    row = findings.drain_table({"pass": ds}).splitlines()[2]
    assert row == "| pass | `theory` | 25 | 608 | 0.90 -> 0.10 | 2.0 % | 3.0 % | 4.0 % | 5.0 % | 6.0 % |"


def test_frequency_table_of_a_pure_oscillation():
    # a cosine at exactly the theory frequency after 1 s, preceded by a slower transient (the step's forced
    # part) that the zero crossings must ignore: the data column equals theory, difference 0
    t = np.arange(0, 5, 0.001)
    theory = xr.Dataset({"natural_frequency": (("identification", "fill"), [[6.5]])},
                        coords={"identification": ["theory"], "fill": [0.5]})
    y = np.where(t < 1.0, np.sin(2.0 * t), np.cos(6.5 * t + 0.3))
    moments = xr.Dataset({"moment": (("fill", "time"), [y])}, coords={"fill": [0.5], "time": t})
    row = findings.frequency_table(moments, theory).splitlines()[2]
    assert row in ("| 0.5 | 6.50 | 6.50 | +0.00 % |", "| 0.5 | 6.50 | 6.50 | -0.00 % |")


def test_road_table_reads_the_record_the_model_and_the_indicators():
    # a 1 s record whose left track is 0.03 sin(2 pi t) over the right: r.m.s. cross-level 0.03 / sqrt(2) =
    # 21.2 mm, atan(0.02121 / 0.75) = 1.62 deg; the class-E isotropic model over 0.75 m:
    # sqrt(2 sigma^2 (1 - exp(-2 pi n00 B))), sigma^2 = pi n0^2 Gd(n0) / (2 n00) = 5.849e-3 m^2 -> 24.3 mm, 1.86 deg
    t = np.arange(1000) * 1e-3
    h = xr.Dataset(coords={"road": ["rough"], "time": t})
    h["road_left"] = (("road", "time"), [0.03 * np.sin(2 * np.pi * t)])
    h["road_right"] = (("road", "time"), [np.zeros_like(t)])
    m = xr.Dataset(coords={"fill": [0.5], "road": ["rough"], "slosh": [0, 1]})
    for name, (off, on) in {"roll_angle_rms": (np.radians(2.0), np.radians(2.5)),
                            "load_transfer_ratio_peak": (0.5, 1.0), "tyre_lift_off_left": (0.0, 0.01),
                            "tyre_lift_off_right": (0.002, 0.0)}.items():
        m[name] = (("fill", "road", "slosh"), [[[off, on]]])
    roads = {"rough": {"type": "iso8608", "class": "E", "seed": 1, "coherence": "isotropic"}}
    row = findings.road_table(h, m, roads, track_width=0.75).splitlines()[2]
    assert row == ("| rough | class E, isotropic; one record (seed 1) | 21.2 mm, 1.62 deg (model 24.3 mm, 1.86 deg) "
                   "| 0.5 | 2.00 -> 2.50 | 0.50 -> 1.00 | 0.20 -> 1.00 |")


def test_coupled_blocks_judge_each_model_by_the_named_thresholds():
    # two roads x two fills; one case without a coupled reference (one-way only): hand-made errors -> the verdict
    coords = {"model": ["frozen", "theory", "theory_proportional", "one_way_cfd", "coupled_cfd"],
              "fill": [0.1, 0.9], "road": ["bump", "iso_E"], "reference": ["coupled_cfd", "one_way_cfd"]}
    m = xr.Dataset(coords=coords, attrs={"fixed_liquid_inertia": "point_mass", "cfd_reference_note": "CFD: test"})
    shape = (5, 2, 2, 2)
    roll, ltr = np.zeros(shape), np.zeros(shape)
    roll[1, 0, 0, 0], ltr[1, 0, 0, 0] = 0.117, 0.007  # theory, bump 0.1: roll outside 5 %
    roll[1, 1, 0, 0], ltr[1, 1, 0, 0] = -0.05, 0.10  # theory, bump 0.9: both exactly on the thresholds -> inside
    roll[0, :, :, 0], ltr[0, 1, 1, 0] = 0.01, -0.101  # frozen: iso_E 0.9 LTR just outside
    roll[2, 1, 1, 0] = 0.051  # theory_proportional, iso_E 0.9: roll just outside
    roll[:, 0, 1, 0] = ltr[:, 0, 1, 0] = np.nan  # iso_E 0.1 has no coupled reference
    m["roll_rms_error"] = (("model", "fill", "road", "reference"), roll)
    m["peak_ltr_error"] = (("model", "fill", "road", "reference"), ltr)
    m["roll_nrmse"] = (("model", "fill", "road", "reference"), np.full(shape, 0.0123))
    m["cfd_status"] = (("fill", "road"), [["converged", "one_way"], ["converged", "converged"]])
    m["lift_off_time_unilateral"] = (("fill", "road"), [[0.037, 0.0], [0.0, 0.0]])
    verdict = findings.coupled_verdict(m, models=["theory", "theory_proportional", "frozen"], roll_rms=0.05,
                                       peak_ltr=0.10).splitlines()
    assert "|r.m.s. roll error| <= 5 %" in verdict[0] and "<= 10 %" in verdict[0] and "`point_mass`" in verdict[0]
    assert verdict[2:] == [
        "- `theory`: good enough at bump 0.9, iso_E 0.9; not at bump 0.1 (roll +11.7 %, LTR +0.7 %).",
        "- `theory_proportional`: good enough at bump 0.1, bump 0.9; not at iso_E 0.9 (roll +5.1 %, LTR +0.0 %).",
        "- `frozen`: good enough at bump 0.1, bump 0.9; not at iso_E 0.9 (roll +1.0 %, LTR -10.1 %).",
        "- No coupled reference (errors n/a): iso_E 0.1 (one-way only).",
    ]
    table = findings.coupled_agreement(m, roll_rms=0.05, peak_ltr=0.10)
    rows = [ln for ln in table.splitlines() if ln.startswith("| bump | 0.1") or ln.startswith("| iso_E | 0.1")]
    assert rows == ["| bump | 0.1 | converged | 0.037 | +1.0 % / +0.0 % / 0.012 | +11.7 % / +0.7 % / 0.012 | "
                    "+0.0 % / +0.0 % / 0.012 |",
                    "| iso_E | 0.1 | one-way only | 0.000 | n/a | n/a | n/a |"]
    assert "CFD: test" in table
    # converged to a 1 % roll residual: whole percent, NRMSE to 0.01 (finer digits are the reference's own error)
    coarse = findings.coupled_agreement(m, roll_rms=0.05, peak_ltr=0.10, tolerance=0.01)
    assert ("| bump | 0.1 | converged | 0.037 | +1 % / +0 % / 0.01 | +12 % / +1 % / 0.01 | +0 % / +0 % / 0.01 |"
            in coarse)
    assert "- `theory`: good enough at bump 0.9, iso_E 0.9; not at bump 0.1 (roll +12 %, LTR +1 %)." in coarse
    assert "roll residual <= 1 % (`coupled.tolerance`)" in coarse


@pytest.mark.parametrize(("tolerance", "digits"), [(0.01, 0), (0.05, 0), (0.005, 1), (0.001, 1), (1e-4, 2),
                                                   (None, 1)])
def test_coupled_errors_keep_the_digits_the_reference_convergence_supports(tolerance, digits):
    assert findings.coupled_digits(tolerance) == digits


def test_coupled_resolution_block_reports_the_largest_change_per_variant():
    rows = [{"case": "bump/fill_0.100", "variant": "fine", "cell_size": 0.0066, "scale": 20.0,
             "roll_moment_nrmse": 0.01, "roll_rms_change": -0.02, "peak_ltr_change": 0.001},
            {"case": "iso_E/fill_0.900", "variant": "fine", "cell_size": 0.0066, "scale": 20.0,
             "roll_moment_nrmse": 0.03, "roll_rms_change": 0.005, "peak_ltr_change": -0.004},
            {"case": "bump/fill_0.500", "variant": "probe", "cell_size": 0.01, "scale": 20.0, "motion_scale": 1.0001,
             "roll_moment_nrmse": 0.0025, "roll_rms_change": 0.0, "peak_ltr_change": 0.0}]
    text = findings.coupled_resolution(rows)
    # the largest |change| keeps its sign: -2 % in roll (not +0.5 %), -0.4 % in LTR (not +0.1 %)
    assert ("- `fine` (cell 6.6 mm, scale 20, motion x 1; bump/fill_0.100, iso_E/fill_0.900): sloshing moment "
            "NRMSE <= 3.00 %, r.m.s. roll -2.00 %, peak abs(LTR) -0.40 %.") in text
    assert "- `probe` (cell 10 mm, scale 20, motion x 1.0001; bump/fill_0.500): sloshing moment NRMSE <= 0.25 %" in text


def test_paper_method_names_singular_fills_instead_of_printing_their_mass():
    from sloshride.slosh.equivalent import SINGULAR
    p = xr.Dataset(coords={"identification": ["paper"], "fill": [0.1, 0.5, 0.9]})
    p["sloshing_mass"] = (("identification", "fill"), [[19.5, -2.77e12, 980.0]])
    p["flags"] = (("identification", "fill"), np.array([["m1 outside", f"{SINGULAR}: B = 0 within", ""]], object))
    p["liquid_mass"] = ("fill", [14.7, 141.4, 268.0])
    assert findings.paper_method_sentence(p) == (
        "The paper's Eq. 10 recipe (method `paper`) on the same data gives m1 from 19.5 to 980 kg (liquid mass "
        "14.7-268.0 kg); it is singular at fill 0.5: the fitted decay rate B is zero within its standard error and "
        "Eq. 10 divides by xi = -B/omega, so m1 is undetermined there.")


def _rollover_dataset():
    """A hand-made rollover result: two fills, the liquid costs 10 % at 0.5 and 5 % at 0.3."""
    models = ["rigid", "exact", "equivalent", "pendulum"]
    srt = np.array([[0.40, 0.38, 0.39, 0.38], [0.30, 0.27, 0.27 * 1.03, 0.27]])
    ds = xr.Dataset({"static_rollover_threshold": (("fill", "liquid_model"), srt),
                     "static_rollover_threshold_large_angle": (("fill", "liquid_model"), srt * 0.99),
                     "tilt_table_angle": (("fill", "liquid_model"), np.degrees(np.arctan(srt))),
                     "roll_angle_at_threshold": (("fill", "liquid_model"), np.full((2, 4), 7.0)),
                     "dynamic_rollover_threshold": (("manoeuvre", "fill", "slosh"),
                                                    np.array([[[0.40, 0.38], [0.30, 0.27]],
                                                              [[0.25, 0.20], [0.0, 0.0]]])),
                     "dynamic_threshold_speed": (("manoeuvre", "fill", "slosh"),
                                                 np.array([[[5.0, 4.0], [3.0, 2.5]], [[np.nan] * 2] * 2]))},
                    coords={"fill": [0.3, 0.5], "liquid_model": models, "manoeuvre": ["steady_ramp", "path_change"],
                            "slosh": [0, 1]}, attrs={"bisection_tolerance_g": 0.001})
    return ds


def test_rollover_tables_read_the_thresholds_they_name():
    ds = _rollover_dataset()
    static = findings.rollover_static_table(ds, [0.3, 0.5])
    assert "| 0.3 | 0.400 | 0.380 | -5.0 % | 0.390 | +2.6 % | 21.8 -> 20.8 | 7.0 | -1.0 % |" in static
    assert "| 0.5 | 0.300 | 0.270 | -10.0 % | 0.278 | +3.0 % |" in static
    assert "costs most at fill 0.5" in static and "from 0.300 g to 0.270 g (-10.0 %)" in static
    dynamic = findings.rollover_dynamic_table(ds)
    assert "| path_change | 0.3 | 0.250 | 0.200 | -20.0 % | -47.4 % |  |" in dynamic
    assert "| steady_ramp | 0.5 | 0.300 | 0.270 | -10.0 % | +0.0 % | 3.00 -> 2.50 |" in dynamic
    assert "| path_change | 0.5 | 0.000 | 0.000 | n/a | -100.0 % |  |" in dynamic  # the road alone lifts a wheel
    assert "tolerance 0.001 g" in dynamic
    equivalent = findings.rollover_equivalent({"src": ds}, tolerance=0.028)
    assert "| src | 0.3-0.5 | +3.0 % at 0.5 | 0.5 | 0.0e+00 |" in equivalent


def test_shapes_block_names_the_least_sloshing_section():
    ds = xr.Dataset(
        {"natural_frequency": (("shape", "fill"), [[6.0, 7.0], [5.0, 8.0]]),
         "sloshing_mass_fraction": (("shape", "fill"), [[0.5, 0.2], [0.6, 0.1]]),
         "roll_angle_rms_slosh_change": (("shape", "fill"), [[0.05, -0.04], [-0.04, 0.03]],
                                         {"conditions": "road r (ISO 8608 class E, isotropic tracks) at 1.4 m/s"}),
         "static_rollover_threshold": (("shape", "fill"), [[0.30, 0.35], [0.32, 0.31]]),
         "section_width": ("shape", [0.6, 0.7]), "section_height": ("shape", [0.6, 0.5])},
        coords={"shape": ["a", "b"], "fill": [0.25, 0.5]})
    text = findings.shapes_table(ds)
    assert ("Least sloshing mass: a at 25 %, b at 50 %; lowest first frequency: b at 25 %, a at 50 %; least slosh "
            "change of the r.m.s. roll: b at 25 %, b at 50 %; rolls over last (highest quasi-static threshold): "
            "b at 25 %, a at 50 %.") in text  # the smallest |change|, either sign
    assert "| a | 0.600 x 0.600 | 25 % | 6.000 | 0.500 | +5.0 % | 0.300 |" in text
    assert "| b | 0.700 x 0.500 | 50 % | 8.000 | 0.100 | +3.0 % | 0.310 |" in text
    assert "on road r (ISO 8608 class E, isotropic tracks) at 1.4 m/s" in text


def test_shapes_cfd_block_sets_cfd_against_theory():
    nan = np.nan
    ds = xr.Dataset(
        {"natural_frequency": (("shape", "fill"), [[6.0, 7.0], [5.0, 8.0]]),
         "sloshing_mass_fraction": (("shape", "fill"), [[0.5, 0.2], [0.6, 0.1]]),
         "cfd_natural_frequency": (("shape", "fill"), [[6.3, 6.93], [nan, nan]]),
         "cfd_sloshing_mass_fraction": (("shape", "fill"), [[0.45, 0.22], [nan, nan]])},
        coords={"shape": ["a", "b"], "fill": [0.25, 0.5]},
        attrs={"cfd_datasets": '{"a": {"dataset": "cfd_a", "provenance": "cfd", "method": "constrained"}}'})
    text = findings.shapes_cfd_table(ds)
    # CFD over theory - 1, per row; a section without CFD has no row
    assert "| a | 25 % | 6.000 | 6.300 | +5.0 % | 0.500 | 0.450 | -10.0 % |" in text
    assert "| a | 50 % | 7.000 | 6.930 | -1.0 % | 0.200 | 0.220 | +10.0 % |" in text
    assert "| b |" not in text
    assert "a: `cfd_a` (cfd)" in text and "a -1.0 % to +5.0 % (2 fills)" in text
    assert findings.shapes_cfd_table(ds.drop_sel(shape="a")).startswith("No compared section has a CFD dataset")


def _rollover_cfd_dataset() -> xr.Dataset:
    """A hand-made cfd_check.nc: fill 0.3 converged two-way, fill 0.5 one-way only."""
    models = ["frozen", "openfoam", "one_way_cfd", "coupled_cfd", "one_way_cfd_linear_reference"]
    peak = np.array([[1.001, 1.000], [1.25, 1.30], [1.31, 1.60], [1.33, np.nan], [1.40, 1.90]])
    amplitude = np.array([0.30, 0.26])
    ds = xr.Dataset({"peak_ltr": (("model", "fill"), peak), "amplitude": ("fill", amplitude),
                     "cfd_status": ("fill", ["converged", "one_way"])},
                    coords={"model": models, "fill": [0.3, 0.5]},
                    attrs={"parameter_source": "openfoam", "manoeuvre": "path_change"})
    ds["implied_threshold"] = ds.amplitude / ds.peak_ltr
    return ds


def test_rollover_cfd_block_compares_the_equivalent_with_the_best_cfd_reference():
    text = findings.rollover_cfd_table(_rollover_cfd_dataset(), tolerance=0.1)
    # fill 0.3: against the coupled CFD (0.30 / 1.33 = 0.2256), the equivalent 0.30 / 1.25 = 0.240: +6.4 %
    assert "| 0.3 | 0.300 | 1.250 | 1.310 | 1.330 | 1.400 | 0.240 | 0.226 | +6.4 % |" in text
    # fill 0.5: one-way only (coupled printed as its status), 0.26 / 1.30 vs 0.26 / 1.60: +23.1 %
    assert "| 0.5 | 0.260 | 1.300 | 1.600 | one-way | 1.900 | 0.200 | 0.163 | +23.1 % |" in text
    assert "within 23.1 % of the CFD's (largest at fill 0.5, against one_way_cfd)" in text
    assert "beyond 10 % (rollover.equivalent_tolerance): 0.5." in text and "at 2 of 2 fills" in text
    ds = _rollover_cfd_dataset()
    ds["peak_ltr"].loc[{"model": "one_way_cfd", "fill": 0.5}] = 1.2  # now the equivalent is the lower one there
    ds["implied_threshold"] = ds.amplitude / ds.peak_ltr
    text = findings.rollover_cfd_table(ds, tolerance=0.1)
    assert "within 7.7 % of the CFD's (largest at fill 0.5" in text and "10 % (rollover.equivalent_tolerance): none" \
        in text and "at 1 of 2 fills" in text
    ds["peak_ltr"].loc[{"model": "one_way_cfd", "fill": 0.5}] = 1.0  # the equivalent 23 % below the CFD
    ds["implied_threshold"] = ds.amplitude / ds.peak_ltr
    assert "10 % (rollover.equivalent_tolerance): 0.5." in findings.rollover_cfd_table(ds, tolerance=0.1)
