"""Shared fixtures: one run of the whole pipeline on the small test config, for every test that needs it."""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
#: Targets of the pipeline fixture `workdir` (and of its report): the default run and the test config's sweep.
TARGETS = ("all", "sweep")


def circular_wall_liquid(tank, fill: float, *, share: float, omega: float, xi: float):
    """Liquid of `tank` at `fill` with a test equivalent model: m1 = share x liquid mass, k1 = m1 omega^2,
    c1 = 2 xi omega m1 and the circular-wall heights h0 = R, h1 = R - g / omega^2 (docs/model.md)."""
    from sloshride import GRAVITY
    from sloshride.vehicle.halfcar import LiquidParameters

    m1 = share * float(tank.liquid_mass(fill))
    return LiquidParameters.from_tank(tank, fill, sloshing_mass=m1, stiffness=m1 * omega**2,
                                      damping=2 * xi * omega * m1, fixed_height=tank.radius,
                                      sloshing_height=tank.radius - GRAVITY / omega**2)


def largest_line_above(moment_file: Path, f_min: float = 2.0, duration: float = 5.0) -> float:
    """Frequency (Hz) of the largest spectral line above `f_min` of a committed tipping-moment history
    (resampled on 1 ms over `duration` s, mean removed; resolution 1 / duration)."""
    from sloshride.cfd.post import read_forces_dat, tipping_moment
    m = read_forces_dat(moment_file)
    grid = np.linspace(0, duration, int(round(1000 * duration)), endpoint=False)
    y = np.interp(grid, m["time"], tipping_moment(m))
    spectrum = np.abs(np.fft.rfft(y - y.mean()))
    freqs = np.fft.rfftfreq(grid.size, grid[1] - grid[0])
    return float(freqs[np.argmax(np.where(freqs > f_min, spectrum, 0.0))])


def gmsh_or_skip():
    """The gmsh module, or skip the test where the package or its X11/OpenGL libraries are missing (the wheel
    raises OSError then, which pytest.importorskip does not catch)."""
    from sloshride.cfd.section_mesh import load_gmsh
    try:
        return load_gmsh()
    except RuntimeError as err:
        pytest.skip(str(err))


def config_with(extra: str = "slurm.yaml") -> str:
    """tests/config/test.yaml as YAML text with each top-level block of tests/config/<extra> replacing its own."""
    config = yaml.safe_load((ROOT / "tests/config/test.yaml").read_text())
    config.update(yaml.safe_load((ROOT / "tests/config" / extra).read_text()))
    return yaml.safe_dump(config, sort_keys=False)


def run_snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    """Run the repository's Snakefile in `workdir` with two cores."""
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir),
           "-j2", *args]
    return subprocess.run(cmd, check=False, capture_output=True, text=True, timeout=1200)


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    """A temporary directory holding data/, the test config as config.yaml, and the results of a full run.

    The run is the default target and the test config's tiny sweep (`all sweep`), so the report of the same
    targets has the sweep's design maps (tests/test_report.py).
    """
    wd = tmp_path_factory.mktemp("pipeline")
    shutil.copytree(ROOT / "data", wd / "data")
    shutil.copy(ROOT / "tests/config/test.yaml", wd / "config.yaml")
    proc = run_snakemake(wd, *TARGETS)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return wd


@pytest.fixture(scope="session")
def default_workdir(tmp_path_factory):
    """A temporary directory holding data/, the shipped config.yaml, and the results of the default run."""
    wd = tmp_path_factory.mktemp("default")
    shutil.copytree(ROOT / "data", wd / "data")
    shutil.copy(ROOT / "config.yaml", wd / "config.yaml")
    proc = run_snakemake(wd)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return wd
