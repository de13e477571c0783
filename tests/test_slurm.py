"""The sweep through workflow/profiles/slurm on a real single-node SLURM, bit for bit against a local run.

The fixture brings up SLURM from Debian's packages (``apt-get install -y slurm-wlm munge``) on this host:
munged on a private socket and key, slurmctld and slurmd on free ports, state and logs in a temporary
directory, no accounting database (``accounting_storage/none``, so the executor queries ``squeue``; completed
jobs stay visible for ``MinJobAge``), no cgroups (``proctrack/linuxproc``, ``task/none``). The configuration
goes to /etc/slurm/slurm.conf because the executor's job step drops every ``SLURM_*`` variable, SLURM_CONF
included, before its inner ``srun``; the test refuses to touch a slurm.conf it did not write, and removes its
own afterwards. Every daemon it starts is stopped by its process handle.
"""

import importlib.util
import os
import shutil
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from conftest import ROOT, config_with

SLURM_CONF = Path("/etc/slurm/slurm.conf")
MARKER = "# written by sloshride tests/test_slurm.py; removed when the test ends; pid "
COMMANDS = ("munged", "mungekey", "munge", "slurmctld", "slurmd", "sbatch", "srun", "squeue", "sinfo", "scontrol",
            "scancel")
#: Global attributes allowed to differ between the two runs (none: both write the same provenance).
ATTRS_ALLOWED_TO_DIFFER: tuple[str, ...] = ()

pytestmark = pytest.mark.slow


def _skip_reason() -> str | None:
    missing = [c for c in COMMANDS if shutil.which(c) is None]
    if missing:
        return f"SLURM is not installed ({', '.join(missing)} not found): apt-get install -y slurm-wlm munge"
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return "the executor plugin is not installed: pip install snakemake-executor-plugin-slurm"
    if os.geteuid() != 0:
        return "slurmd must run as root to start jobs; run this test as root (as CI does)"
    if SLURM_CONF.exists():
        first = SLURM_CONF.read_text().partition("\n")[0]
        if not first.startswith(MARKER):
            return f"{SLURM_CONF} exists and was not written by this test; it is not overwritten"
        if Path(f"/proc/{first.removeprefix(MARKER)}").exists():
            return f"{SLURM_CONF} belongs to another running session of this test ({first})"
    return None


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _wait(what: str, check, timeout: float) -> None:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if check():
            return
        time.sleep(0.5)
    raise RuntimeError(f"{what} did not happen within {timeout} s")


def _ok(*cmd: str) -> bool:
    return subprocess.run(cmd, capture_output=True, timeout=30).returncode == 0


def _slurm_conf(d: Path, host: str, node_line: str) -> str:
    return f"""{MARKER}{os.getpid()}
ClusterName=sloshride-test
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={_free_port()}
SlurmdPort={_free_port()}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={d}/munge.socket
CredType=cred/munge
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MinJobAge=600
InactiveLimit=0
KillWait=5
{node_line} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    reason = _skip_reason()
    if reason:
        pytest.skip(reason)
    d = tmp_path_factory.mktemp("slurm")
    for sub in ("state", "spool"):
        (d / sub).mkdir()
    host = socket.gethostname().split(".")[0]
    node_line = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout.splitlines()[0]
    assert node_line.startswith(f"NodeName={host} "), node_line
    daemons: list[subprocess.Popen] = []

    def start(*cmd: str) -> None:
        with open(d / f"{Path(cmd[0]).name}.out", "w") as out:
            daemons.append(subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT))

    wrote_conf = False
    try:
        subprocess.run(["mungekey", "-c", "-k", str(d / "munge.key")], check=True, capture_output=True)
        start("munged", "-F", "-f", f"--socket={d}/munge.socket", f"--key-file={d}/munge.key",
              f"--pid-file={d}/munged.pid", f"--seed-file={d}/munged.seed", f"--log-file={d}/munged.log")
        _wait("munged answering", lambda: _ok("munge", "-n", "-S", f"{d}/munge.socket"), 30)
        SLURM_CONF.parent.mkdir(parents=True, exist_ok=True)
        SLURM_CONF.write_text(_slurm_conf(d, host, node_line))
        wrote_conf = True
        start("slurmctld", "-D", "-i", "-f", str(SLURM_CONF))
        start("slurmd", "-D", "-N", host, "-f", str(SLURM_CONF))
        try:
            _wait("the node becoming idle", lambda: subprocess.run(["sinfo", "-h", "-N", "-o", "%T"],
                                                                   capture_output=True, text=True).stdout.strip()
                  == "idle", 60)
        except RuntimeError as err:
            logs = "".join(f"\n--- {f.name}\n{f.read_text()[-1500:]}" for f in sorted(d.glob("*.out")))
            raise RuntimeError(f"{err}{logs}") from None
        yield d
    finally:
        if wrote_conf:
            subprocess.run(["scancel", "--full", "--user", "root"], capture_output=True, timeout=30)
        for p in reversed(daemons):  # slurmd, slurmctld, munged: each by its own handle
            p.terminate()
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(timeout=30)
        if wrote_conf:
            SLURM_CONF.unlink(missing_ok=True)


def _workdir(path: Path) -> Path:
    path.mkdir()
    shutil.copytree(ROOT / "data", path / "data")
    (path / "config.yaml").write_text(config_with())  # the test config with slurm.yaml's sweep
    return path


def _snakemake(workdir: Path, *args: str) -> subprocess.CompletedProcess:
    cmd = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"), "--directory", str(workdir),
           *args, "sweep"]
    proc = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, timeout=1500)
    (workdir / "snakemake.out").write_text(proc.stdout + proc.stderr)
    return proc


def test_sweep_on_slurm_matches_the_local_run_bit_for_bit(slurm, tmp_path):
    local = _workdir(tmp_path / "local")
    proc = _snakemake(local, "--workflow-profile", str(ROOT / "workflow/profiles/default"))
    assert proc.returncode == 0, proc.stderr[-4000:]

    cluster = _workdir(tmp_path / "cluster")
    # squeue: there is no accounting database to answer sacct; 2 s: the first status check comes soon
    proc = _snakemake(cluster, "--profile", str(ROOT / "workflow/profiles/slurm"), "--slurm-status-command", "squeue",
                      "--slurm-init-seconds-before-status-checks", "2")
    assert proc.returncode == 0, proc.stderr[-4000:] + (slurm / "slurmctld.log").read_text()[-2000:]

    # the jobs really ran as SLURM jobs: sweep batches, gather, design maps and their upstream parameter job,
    # all COMPLETED
    jobs = subprocess.run(["squeue", "--states=all", "-h", "-o", "%k|%T"], capture_output=True, text=True,
                          check=True).stdout.split()
    rules = [j.split("|")[0].removeprefix("rule_").split("_wildcards_")[0] for j in jobs]
    assert sorted(rules) == ["sweep_batch"] * 3 + ["sweep_gather", "sweep_maps", "table4_parameters"], jobs
    assert all(j.endswith("|COMPLETED") for j in jobs), jobs

    a = xr.open_dataset(local / "results/sweep/small.nc")
    b = xr.open_dataset(cluster / "results/sweep/small.nc")
    assert set(a.data_vars) == set(b.data_vars) and set(a.coords) == set(b.coords)
    for name in [*a.data_vars, *a.coords]:
        assert a[name].dims == b[name].dims, name
        assert a[name].dtype == b[name].dtype, name
        va, vb = a[name].values, b[name].values
        if va.dtype.kind == "f":  # same bits, NaN where NaN
            assert np.array_equal(va.view(f"u{va.itemsize}"), vb.view(f"u{vb.itemsize}")), name
        else:
            assert np.array_equal(va, vb), name
        assert a[name].attrs == b[name].attrs, name
    differ = {k for k in a.attrs.keys() | b.attrs.keys() if a.attrs.get(k) != b.attrs.get(k)}
    assert differ <= set(ATTRS_ALLOWED_TO_DIFFER), differ
