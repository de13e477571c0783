"""The whole pipeline on the small test config, in a temporary directory."""

import json
import shutil

import numpy as np
import pytest
import xarray as xr
from conftest import ROOT, run_snakemake


def test_extraction_outputs_are_self_describing(workdir):
    fit = xr.open_dataset(workdir / "results/fit/paper.nc")
    assert list(fit.fill.values) == [0.1, 0.5]
    assert fit.attrs["data_provenance"] == "synthetic"
    assert (fit.r2 > 0.95).all()
    params = xr.open_dataset(workdir / "results/parameters/paper.nc")
    assert set(params.identification.values) == {"paper", "constrained"}
    for var in ("natural_frequency", "sloshing_mass", "stiffness", "fixed_height"):
        assert params[var].attrs["units"]
    # the fitted frequency is Table 3's: sqrt(B^2 + C^2) = 5.750 rad/s at 10 %
    w = params.natural_frequency.sel({"identification": "paper", "fill": 0.1})
    assert float(w) == pytest.approx(5.750, rel=0.01)
    assert "SYNTHETIC" in (workdir / "results/synthetic/paper/step/fill_0.100.out").read_text().splitlines()[0]
    assert (workdir / "results/parameters/paper_parameters.png").stat().st_size > 10_000


def test_parameter_files_select_by_identification(workdir):
    # the dimension is not called `method`: ds.sel(method=...) is Dataset.sel's own keyword and selected nothing
    params = xr.open_dataset(workdir / "results/parameters/paper.nc")
    assert "method" not in params.dims
    constrained = params.sel(identification="constrained")
    assert "identification" not in constrained.dims
    assert constrained.natural_frequency.dims == ("fill",)
    for name in ("theory", "paper_table4"):
        assert "identification" in xr.open_dataset(workdir / f"results/parameters/{name}.nc").dims


def test_every_dict_or_list_attribute_of_every_result_is_json(workdir):
    files = sorted((workdir / "results").rglob("*.nc"))
    assert len(files) >= 10
    checked = 0
    for path in files:
        with xr.open_dataset(path) as ds:
            for owner, attrs in [("", ds.attrs), *((f"{v}.", ds[v].attrs) for v in ds.variables)]:
                for key, value in attrs.items():
                    if isinstance(value, str) and value.lstrip()[:1] in ("{", "["):
                        try:
                            json.loads(value)
                        except json.JSONDecodeError as err:
                            raise AssertionError(f"{path.relative_to(workdir)}: {owner}{key} is not JSON: "
                                                 f"{value[:80]!r}") from err
                        checked += 1
        assert "settings" in xr.open_dataset(path).attrs or path.parent.name == "synthetic", path
    assert checked >= len(files)


def test_bad_config_stops_before_any_job(tmp_path):
    shutil.copytree(ROOT / "data", tmp_path / "data")
    text = (ROOT / "tests/config/test.yaml").read_text().replace("fills: [0.1, 0.5]", "fills: [0.1, 1.2]")
    (tmp_path / "config.yaml").write_text(text)
    proc = run_snakemake(tmp_path, "-n")
    assert proc.returncode != 0
    assert "fills[1] = 1.2" in proc.stderr + proc.stdout
    assert not (tmp_path / "results").exists()


def test_missing_raw_file_names_the_expected_file(tmp_path):
    shutil.copytree(ROOT / "data", tmp_path / "data")
    text = (ROOT / "tests/config/test.yaml").read_text()
    text = text.replace("    synthetic: {table: data/paper/table3_coefficients.csv, dt: 0.01, end_time: 3.0, "
                        "noise_fraction: 0.02, seed: 1}\n", "")
    text = text.replace("results/synthetic/paper/{excitation}/fill_{fill}.out",
                        "data/raw/mine/{excitation}/fill_{fill}.out")
    (tmp_path / "config.yaml").write_text(text)
    proc = run_snakemake(tmp_path, "-n")
    assert proc.returncode != 0
    assert "data/raw/mine/step/fill_0.100.out" in proc.stderr + proc.stdout


def test_validation_compares_with_the_collected_moments(workdir):
    # one reader, one grid: the data the equivalent model is validated on are results/moments/<dataset>.nc
    eq = xr.open_dataset(workdir / "results/validation/equivalent_paper.nc")
    moments = xr.open_dataset(workdir / "results/moments/paper.nc")
    for fill in moments.fill.values:
        seen = eq.data_moment.sel(excitation="step", fill=fill)
        inside = np.isfinite(seen.values)
        assert inside.sum() > 100
        expected = np.interp(eq.time.values[inside], moments.time.values, moments.moment.sel(fill=fill).values)
        np.testing.assert_allclose(seen.values[inside], expected, rtol=0, atol=1e-12 * float(abs(expected).max()))
