"""Test-wide settings: numba's cache lives in the workflow's git-ignored folder and
numba stays single-threaded (the machine has 2 cores; tests must not oversubscribe).
One session fixture: the reduced workflow run locally (pipeline and SLURM tests),
once per session however many xdist workers ask for it."""

import fcntl
import hashlib
import json
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest
import xarray as xr

from .workflow_copy import CI, snakemake, workflow_copy

ROOT = Path(__file__).resolve().parents[1]
# Keyed by the source hash: numba checks only each kernel's own file for staleness.
_digest = hashlib.sha256()
for _path in sorted((ROOT / "src" / "loosejam").rglob("*.py")):
    _digest.update(_path.read_bytes())
os.environ.setdefault("NUMBA_CACHE_DIR", str(ROOT / ".numba_cache" / _digest.hexdigest()[:16]))
os.environ.setdefault("NUMBA_NUM_THREADS", "1")


@dataclass(frozen=True)
class LocalRun:
    """The reduced workflow (tests/config_ci.yaml), run locally once per session."""

    workdir: Path          # a copy of the repository that later tests may edit and rerun
    phi_j: xr.DataArray    # results_ci/phi_rcp.nc's phi_j(Rr, Xs, seed) right after the run
    stdout: str = ""       # what the terminal showed on stdout (one summary line per packing)


@pytest.fixture(scope="session")
def ci_local_run(tmp_path_factory, worker_id) -> LocalRun:
    """The local run that the pipeline tests use and the SLURM run is compared with.

    Run once per pytest session: under xdist the first worker to ask builds it in the
    workers' shared base folder (a lock keeps the other waiting), and every worker,
    the builder too, takes its own copy (tests edit and rerun it), so the pristine run
    is never touched. Copies keep mtimes, so Snakemake sees the copy up to date."""
    if worker_id == "master":  # no xdist: one process, no sharing
        workdir = workflow_copy(tmp_path_factory.mktemp("workflow"))
        done = snakemake(workdir, "--cores", "2", *CI)
        assert done.returncode == 0, done.stderr[-3000:]
        return _local_run(workdir, done.stdout)
    shared = tmp_path_factory.getbasetemp().parent / "ci_local_run"
    with open(f"{shared}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (shared / "done.json").exists():
            pristine = workflow_copy(shared / "workflow")
            done = snakemake(pristine, "--cores", "2", *CI)
            (shared / "done.json").write_text(json.dumps(
                {"returncode": done.returncode, "stdout": done.stdout,
                 "stderr": done.stderr[-3000:]}))
    done = json.loads((shared / "done.json").read_text())
    assert done["returncode"] == 0, done["stderr"]
    workdir = tmp_path_factory.mktemp("workflow")
    shutil.copytree(shared / "workflow", workdir, symlinks=True, dirs_exist_ok=True)
    return _local_run(workdir, done["stdout"])


def _local_run(workdir: Path, stdout: str) -> LocalRun:
    with xr.open_dataset(workdir / "results_ci" / "phi_rcp.nc") as ds:
        return LocalRun(workdir, ds.phi_j.load(), stdout)
