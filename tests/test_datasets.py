"""Datasets as users have them: per-dataset fills, `fills: auto`, postProcessing directories (dry runs)."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from sloshride import io

ROOT = Path(__file__).resolve().parents[1]

ESI = "# Moment\n# CofR : (0 0 0)\n#\n# Time\ttotal_x\ttotal_y\ttotal_z\tpressure_x\tpressure_y\tpressure_z" \
      "\tviscous_x\tviscous_y\tviscous_z\n"


def test_discover_fills(tmp_path):
    for f in ("0.300", "0.600"):
        (tmp_path / "step" / f"fill_{f}").mkdir(parents=True)
        (tmp_path / "step" / f"fill_{f}" / "moment.dat").write_text(ESI)
    (tmp_path / "step" / "fill_0.9" / "moment.dat").parent.mkdir()
    (tmp_path / "step" / "fill_0.9" / "moment.dat").write_text(ESI)  # not three decimals: not a fill file
    pattern = f"{tmp_path}/{{excitation}}/fill_{{fill}}/moment.dat"
    assert io.discover_fills(pattern, "step") == [0.3, 0.6]
    with pytest.raises(ValueError, match="`fills: auto` found no file named like .*harmonic/fill_"):
        io.discover_fills(pattern, "harmonic")


def _dry_run(tmp_path, dataset, target="results/moments/mine.nc", dry=True):
    shutil.copytree(ROOT / "data", tmp_path / "data", dirs_exist_ok=True)
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["datasets"]["mine"] = dataset
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
           *(["-n"] if dry else []), "-j1", "--printshellcmds", target]
    return subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=300)


@pytest.mark.parametrize("fills", [[0.3, 0.6], "auto"])
def test_dataset_fills_pick_the_files(tmp_path, fills):
    raw = tmp_path / "data" / "raw" / "mine" / "step"
    dataset = {"description": "test", "provenance": "cfd", "fills": fills,
               "moments": "data/raw/mine/{excitation}/fill_{fill}/postProcessing/forces"}
    raw.mkdir(parents=True)
    for f in ("0.300", "0.600"):
        d = raw / f"fill_{f}" / "postProcessing" / "forces" / "0"
        d.mkdir(parents=True)
        (d / "moment.dat").write_text(ESI + "0.01\t1\t0\t0\t1\t0\t0\t0\t0\t0\n")
    proc = _dry_run(tmp_path, dataset)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout + proc.stderr
    assert "fill_0.300/postProcessing/forces" in out and "fill_0.600/postProcessing/forces" in out
    assert "fill_0.500" not in out


def test_free_decay_dataset_runs_to_parameters(tmp_path):
    """A user's restarted OpenFOAM free decays (fills auto, postProcessing dirs, CofR on the axis) to parameters."""
    omega, xi = 6.0, 0.02
    for fill in (0.4, 0.7):
        root = tmp_path / "data" / "raw" / "mine" / "free_decay" / f"fill_{fill:.3f}" / "postProcessing" / "forces"
        for start, stop in ((0, 260), (200, 400)):  # restart at the 200th step rewrites 200-259
            t = 0.01 * np.arange(start, stop) + 0.01
            m = 30 * fill * np.exp(-xi * omega * t) * np.cos(omega * np.sqrt(1 - xi**2) * t)
            fy, fz = -m / 0.3, -900.0 + 0 * t  # any forces: M_x,O = M_x,C - R F_y
            for kind, (x, y, z) in (("moment", (m, 0 * t, 0 * t)), ("force", (0 * t, fy, fz))):
                d = root / f"{t[0] - 0.01:g}"
                d.mkdir(parents=True, exist_ok=True)
                (d / f"{kind}.dat").write_text(ESI.replace("# Moment", f"# {kind.title()}") + "".join(
                    f"{a!r}\t{b!r}\t{c!r}\t{e!r}\t{b!r}\t{c!r}\t{e!r}\t0\t0\t0\n"
                    for a, b, c, e in zip(t.tolist(), x.tolist(), y.tolist(), z.tolist())))
    dataset = {"description": "test free decay (synthetic)", "provenance": "synthetic", "fills": "auto",
               "moments": "data/raw/mine/{excitation}/fill_{fill}/postProcessing/forces", "format": "openfoam",
               "moment_column": "total_x", "moment_sign": -1.0, "moment_about": "axis",
               "excitations": ["free_decay"]}
    proc = _dry_run(tmp_path, dataset, "results/parameters/mine.nc", dry=False)
    assert proc.returncode == 0, proc.stderr[-3000:]
    moments = xr.open_dataset(tmp_path / "results/moments/mine.nc")
    assert moments.fill.values.tolist() == [0.4, 0.7]
    decisions = json.loads(moments.attrs["read_decisions"])
    assert any("join" in n and "replaces 60 row(s)" in n for n in decisions[0]["notes"])
    assert any("moved from 'axis'" in n for n in decisions[0]["notes"])
    params = xr.open_dataset(tmp_path / "results/parameters/mine.nc")
    p = params.sel({"identification": "decay_theory_mass"})
    np.testing.assert_allclose(p.natural_frequency, omega, rtol=1e-3)
    assert params.sel({"identification": "constrained"}).flags.values[0].startswith("skipped")
