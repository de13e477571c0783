"""Datasets as users have them: per-dataset fills, `fills: auto`, postProcessing directories (dry runs)."""

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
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


def _dry_run(tmp_path, dataset):
    shutil.copytree(ROOT / "data", tmp_path / "data", dirs_exist_ok=True)
    cfg = yaml.safe_load((ROOT / "config.yaml").read_text())
    cfg["datasets"]["mine"] = dataset
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(cfg))
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(tmp_path),
           "-n", "-j1", "--printshellcmds", "results/moments/mine.nc"]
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
