"""Test-wide settings: numba's cache lives in the workflow's git-ignored folder and
numba stays single-threaded (the machine has 2 cores; tests must not oversubscribe).
One session fixture: the reduced workflow run locally (pipeline and SLURM tests)."""

import hashlib
import os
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


#: The slowest test files, slowest first (seconds of one worker, `pytest --durations=0`
#: on a 2-core machine). The two workers take whole files in this order and the rest
#: after them in collection order, so the run ends on short files instead of one worker
#: finishing a two-minute file while the other idles. A file missing here only runs later.
SLOWEST_FIRST = (
    "test_migrate.py", "test_archive.py", "test_interrupt_pipeline.py", "test_pipeline.py",
    "slurm/test_slurm.py", "test_accuracy_pipeline.py", "test_robustness_pipeline.py",
    "dem/test_friction.py", "test_finite_size_pipeline.py", "test_doc_commands.py",
    "test_reproduction.py", "test_friction_pipeline.py", "test_bad_input.py",
    "test_polydisperse_pipeline.py", "test_cf.py", "test_config.py",
    "jamming/test_protocols.py", "figures/test_figures.py", "jamming/test_registry.py",
    "jamming/test_friction_protocol.py", "dem/test_scene.py", "jamming/test_bench_md.py",
    "test_cli.py", "jamming/test_dynamic.py",
)


def pytest_collection_modifyitems(items):
    """Order the collected tests by file as :data:`SLOWEST_FIRST` says (a stable sort:
    every worker collects the same order, and tests keep theirs within a file)."""
    rank = {name: k for k, name in enumerate(SLOWEST_FIRST)}
    tests = Path(__file__).resolve().parent

    def key(item):
        path = Path(str(item.fspath)).resolve()
        name = path.relative_to(tests).as_posix() if path.is_relative_to(tests) else ""
        return rank.get(name, len(rank))

    items.sort(key=key)


@dataclass(frozen=True)
class LocalRun:
    """The reduced workflow (tests/config_ci.yaml), run locally once per session."""

    workdir: Path          # a copy of the repository that later tests may edit and rerun
    phi_j: xr.DataArray    # results_ci/phi_rcp.nc's phi_j(Rr, Xs, seed) right after the run
    stdout: str = ""       # what the terminal showed on stdout (one summary line per packing)


@pytest.fixture(scope="session")
def ci_local_run(tmp_path_factory) -> LocalRun:
    """The local run that the pipeline tests use and the SLURM run is compared with."""
    workdir = workflow_copy(tmp_path_factory.mktemp("workflow"))
    done = snakemake(workdir, "--cores", "2", *CI)
    assert done.returncode == 0, done.stderr[-3000:]
    with xr.open_dataset(workdir / "results_ci" / "phi_rcp.nc") as ds:
        return LocalRun(workdir, ds.phi_j.load(), done.stdout)
