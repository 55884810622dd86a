"""`mpirun -n N vtolkit mc` (docs/cluster.md): the files are the bytes of the one-process run for
N = 2 and N = 3 (three ranks on two cores, --oversubscribe) and thread counts 1 and 2; an MPI job
stopped by SIGINT to its ranks exits 130 and `--resume` with another N completes it; a job whose
rank 1 (a worker) or rank 0 (the writer) was killed (SIGKILL) is completed by `--resume` without
mpirun. Every comparison is against a one-process run of the
same campaign (the path that test_campaign_faults.py checks against an uninterrupted run).

Skipped when the CLI was built without MPI (VTOLKIT_MPI=OFF) or mpirun is missing, and in the
sanitizer build (tests/CMakeLists.txt: LeakSanitizer reports leaks inside Open MPI's own
MPI_Init/MPI_Finalize).
"""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest

from cli_support import run_cli, vtolkit_bin

# 300 runs x 2 controllers of 1 s: about a second on one core, long enough to stop in the middle
CAMPAIGN = """\
scenario:
  model: {type: pvtol, gravity: 1.0, epsilon: 0.0}
  controller: {type: cascade}
  initial_state: {theta: 0}
  simulation: {duration: 1, sample_period: 1, integrator: rk4, fixed_step: 4.0e-4}
controllers:
  conventional: {thrust_law: conventional}
  modified-nonnegative: {thrust_law: modified-nonnegative}
runs: 300
seed: 18
sampling:
  - {type: thesis-3.64}
"""
FILES = ("runs.csv", "summary.json", "campaign.yaml")


def _built_with_mpi() -> bool:
    flag = os.environ.get("VTOLKIT_MPI")
    if flag is not None:
        return flag.upper() in ("1", "ON", "TRUE", "YES")
    # the MPI part is the module next to the executable (src/campaign/campaign_mpi.hpp)
    return (Path(vtolkit_bin()).resolve().parent / "vtolkit_mpi.so").is_file()


pytestmark = [
    pytest.mark.skipif(not _built_with_mpi(), reason="vtolkit built without MPI (VTOLKIT_MPI=OFF)"),
    pytest.mark.skipif(shutil.which("mpirun") is None, reason="no mpirun (Debian: openmpi-bin)"),
    pytest.mark.skipif(os.environ.get("VTOLKIT_SANITIZE", "").upper() in ("1", "ON"),
                       reason="sanitizer build: LeakSanitizer reports leaks inside Open MPI's MPI_Init/Finalize"),
]

# CI may run as root; Open MPI refuses that unless told
MPI_ENV = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1"}


def mpi_command(n: int, *args) -> list[str]:
    return ["mpirun", "-n", str(n), "--oversubscribe", vtolkit_bin(), *map(str, args)]


def run_mpi(n: int, *args, timeout: float = 60) -> subprocess.CompletedProcess:
    return subprocess.run(mpi_command(n, *args), capture_output=True, text=True, env=MPI_ENV,
                          timeout=timeout)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The campaign file and its one-process output (no mpirun)."""
    d = tmp_path_factory.mktemp("mpi")
    campaign = d / "c.yaml"
    campaign.write_text(CAMPAIGN)
    r = run_cli("mc", campaign, "--output-dir", d / "ref", "--threads", "2")
    assert r.returncode == 0, r.stderr
    return campaign, d / "ref"


def assert_same_files(out: Path, ref: Path) -> None:
    for name in FILES:
        assert (out / name).read_bytes() == (ref / name).read_bytes(), name
    assert not (out / "runs.csv.partial").exists()


def rank_pids(mpirun_pid: int) -> dict[int, int]:
    """{rank: pid} of the ranks mpirun started on this node (its children)."""
    ranks = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            if ppid != mpirun_pid:
                continue
            env = (entry / "environ").read_bytes().split(b"\0")
        except (OSError, ValueError, IndexError):
            continue
        for item in env:
            if item.startswith(b"OMPI_COMM_WORLD_RANK="):
                ranks[int(item.split(b"=", 1)[1])] = int(entry.name)
    return ranks


def start_and_wait_for_rows(campaign: Path, out: Path, n: int, rows: int = 40) -> subprocess.Popen:
    """An mpirun of the campaign, once runs.csv.partial holds `rows` rows and every rank runs."""
    p = subprocess.Popen(mpi_command(n, "mc", campaign, "--output-dir", out, "--threads", "1"),
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=MPI_ENV)
    partial = out / "runs.csv.partial"
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if partial.exists() and partial.read_bytes().count(b"\n") > rows and len(rank_pids(p.pid)) == n:
            return p
        if p.poll() is not None:
            break
        time.sleep(0.005)
    p.kill()
    raise AssertionError(f"the MPI campaign did not get going: {p.communicate()}")


@pytest.mark.parametrize("ranks,threads", [(2, 1), (2, 2), (3, 1)])
def test_mpi_files_are_those_of_one_process(reference, tmp_path, ranks, threads):
    campaign, ref = reference
    r = run_mpi(ranks, "mc", campaign, "--output-dir", tmp_path / "out", "--threads", threads)
    assert r.returncode == 0, r.stderr
    assert f"on {ranks} ranks" in r.stdout
    assert_same_files(tmp_path / "out", ref)


def test_sigint_to_the_ranks_exits_130_and_resumes_with_other_rank_counts(reference, tmp_path):
    campaign, ref = reference
    out = tmp_path / "out"
    p = start_and_wait_for_rows(campaign, out, 2)
    for pid in rank_pids(p.pid).values():
        os.kill(pid, signal.SIGINT)
    _, err = p.communicate(timeout=30)
    assert p.returncode == 130, err
    assert "interrupted after" in err and "missing: runs" in err, err
    partial = (out / "runs.csv.partial").read_text().splitlines()
    assert 40 < len(partial) < 601, len(partial)  # some, not all, runs
    r = run_mpi(3, "mc", campaign, "--output-dir", out, "--threads", "1", "--resume")
    assert r.returncode == 0, r.stderr
    assert "resumed" in r.stdout
    assert_same_files(out, ref)


@pytest.mark.parametrize("killed", [0, 1])
def test_a_killed_rank_leaves_a_campaign_that_resume_completes(reference, tmp_path, killed):
    """SIGKILL to rank 1 (a worker) or rank 0 (the writer: its last row may be torn); mpirun then
    ends the job, and a one-process --resume completes it."""
    campaign, ref = reference
    out = tmp_path / "out"
    p = start_and_wait_for_rows(campaign, out, 3)
    os.kill(rank_pids(p.pid)[killed], signal.SIGKILL)
    _, err = p.communicate(timeout=30)
    assert p.returncode != 0, err
    assert f"rank {killed}" in err, err  # mpirun names the rank that died
    assert (out / "runs.csv.partial").exists()
    r = run_cli("mc", campaign, "--output-dir", out, "--threads", "2", "--resume")
    assert r.returncode == 0, r.stderr
    assert_same_files(out, ref)


def test_bad_input_under_mpirun_is_reported_once_and_writes_nothing(reference, tmp_path):
    campaign, _ = reference
    bad = tmp_path / "bad.yaml"
    bad.write_text("runs: 10\nseed: 1\n")
    r = run_mpi(2, "mc", bad, "--output-dir", tmp_path / "bad_out")
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("bad.yaml:1:1: scenario: missing required field") == 1, r.stderr
    assert not (tmp_path / "bad_out").exists()
    # rank 0 refuses to resume a different campaign; the other ranks end without waiting for it
    out = tmp_path / "out"
    assert run_cli("mc", campaign, "--output-dir", out, "--threads", "2").returncode == 0
    before = (out / "runs.csv").read_bytes()
    r = run_mpi(2, "mc", campaign, "--set", "seed=5", "--output-dir", out, "--resume")
    assert r.returncode == 2, r.stderr
    assert r.stderr.count("holds a different campaign") == 1, r.stderr
    assert (out / "runs.csv").read_bytes() == before


def test_a_plain_start_maps_no_open_mpi_library_and_a_missing_module_is_reported(tmp_path, reference):
    """Open MPI is the module vtolkit_mpi.so, loaded only under a launcher (campaign_mpi.hpp): the
    executable does not link libmpi; a copy of the executable without its module, started as if by
    a launcher (OMPI_COMM_WORLD_RANK set), exits 2 naming the module and writes nothing."""
    ldd = subprocess.run(["ldd", vtolkit_bin()], capture_output=True, text=True)
    assert ldd.returncode == 0 and "libmpi" not in ldd.stdout, ldd.stdout
    campaign, _ = reference
    lonely = tmp_path / "bin" / "vtolkit"
    lonely.parent.mkdir()
    shutil.copy(vtolkit_bin(), lonely)
    r = subprocess.run([lonely, "mc", campaign, "--output-dir", tmp_path / "out"], capture_output=True,
                       text=True, env={**os.environ, "OMPI_COMM_WORLD_RANK": "0"}, timeout=60)
    assert r.returncode == 2, r.stderr
    assert "vtolkit_mpi.so" in r.stderr and "missing" in r.stderr, r.stderr
    assert not (tmp_path / "out").exists()
