"""The archive's verified migration (loosejam archive migrate) and its ledger.

A tiny archive of every study (N = 32, one seed) is jammed once with the package's
code. Each test changes a copy of the package and runs ``loosejam archive migrate``
(and ``verify``) with that copy first on the path, on a copy of the archive: a
refactor that leaves every trajectory bit-identical migrates, a one-ulp change of a
kernel constant or a reordered floating-point sum makes it refuse and change nothing,
a hand-edited ledger entry fails ``verify``.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from loosejam.archive import current_packings, source_digests
from loosejam.archive.ledger import entry_digest, read_ledger
from loosejam.workflow.job import run_job

from .workflow_copy import ROOT

PACKAGE = ROOT / "src" / "loosejam"
N = 32
TINY = {
    "output_dir": "results",
    "grid": {"size_ratio": [0.9, 1.0], "x_small": [0.0, 0.1], "seeds": [1]},
    "simulation": {"n_particles": N, "save_positions": [{"size_ratio": 0.9, "x_small": 0.1}]},
    "robustness": {"n_particles": N, "seeds": [1, 2], "protocols": ["extrapolate", "paper_z6"],
                   "points": [{"size_ratio": 1.0, "x_small": 0.0},
                              {"size_ratio": 0.9, "x_small": 0.1}]},
    "polydisperse": {"n_particles": N, "families": ["lognormal"],
                     "polydispersity": [0.0, 0.1], "seeds": [1, 2]},
    "accuracy": {"methods": [{"name": "extrapolate", "protocol": "extrapolate",
                              "knob": "pressure_floor", "levels": [1.0e-4, 1.0e-5],
                              "n_particles": [N], "seeds": [1, 2]}],
                 "strategy": {"method": "extrapolate", "level": 1}},
    "finite_size": {"points": [{"size_ratio": 1.0, "x_small": 0.0},
                               {"size_ratio": 0.9, "x_small": 0.1}],
                    "sizes": [{"n_particles": 24, "n_seeds": 2}, {"n_particles": N, "n_seeds": 2},
                              {"n_particles": 48, "n_seeds": 2}]},
    # the study's defaults are 110 packings of N = 5000: a tiny one instead
    "friction": {"n_particles": N, "mono_mu": [0.0, 1.0], "mono_seeds": [1, 2],
                 "points": [{"size_ratio": 1.0, "x_small": 0.0},
                            {"size_ratio": 0.9, "x_small": 0.1}],
                 "delta_mu": [1.0], "delta_seeds": [1, 2],
                 "variants": {"half_rate": {"friction_rate": 5.0e-5}}, "variant_mu": [1.0],
                 "protocol_settings": {"friction_rate": 1.0e-4}},
}


def _files(work: Path) -> dict[str, bytes]:
    return {p.relative_to(work).as_posix(): p.read_bytes()
            for p in sorted((work / "results").rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def archive_dir(tmp_path_factory) -> Path:
    """A working directory with config.yaml and the tiny archive jammed by this code."""
    work = tmp_path_factory.mktemp("archive")
    (work / "config.yaml").write_text(yaml.safe_dump(TINY))
    cwd = os.getcwd()
    os.chdir(work)
    try:
        packings = current_packings(TINY)
        for p in packings.values():
            run_job(p.inputs["job"], p.paths, attrs=p.attrs(), summary=(), progress=None)
    finally:
        os.chdir(cwd)
    return work


@pytest.fixture(scope="module")
def package_dir(tmp_path_factory) -> Path:
    """One folder the tests put their edited package copy in, one after another (the
    file's tests run on one worker): numba's cache is per source path, so kernels of
    unedited files compile once for the whole file, not once per test. Its cache
    starts as a copy of this session's (:func:`_seed_numba_cache`)."""
    folder = tmp_path_factory.mktemp("package")
    _seed_numba_cache(folder / "numba", folder / "src" / "loosejam")
    return folder


def _numba_cache_subpath(source_folder: Path) -> str:
    """The folder numba (0.5x-0.6x) caches a source folder's kernels in, below
    NUMBA_CACHE_DIR: the folder's name and the SHA-1 of its absolute path."""
    return f"{source_folder.name}_{hashlib.sha1(str(source_folder).encode()).hexdigest()}"


def _seed_numba_cache(cache: Path, copy: Path) -> None:
    """Copy this session's compiled kernels to where numba looks for those of the
    package copy at ``copy`` (cache folder ``cache``).

    numba finds a kernel's cache by its source folder's path and accepts it when the
    source file's content hash matches: the copy's unedited files load the session's
    kernels instead of compiling them all again (~100 s on CI), an edited file's
    kernels compile. As within this file before, a kernel cached in another file keeps
    the code of the callee it was compiled with (numba tracks no dependencies): the
    edits here are in forces.py, whose force kernels the dynamics calls from Python.
    Where numba names its folders otherwise nothing is found and everything compiles.
    """
    session = Path(os.environ.get("NUMBA_CACHE_DIR", "/nonexistent"))
    for folder in [PACKAGE, *sorted(p for p in PACKAGE.rglob("*") if p.is_dir())]:
        compiled = session / _numba_cache_subpath(folder)
        if compiled.is_dir():
            target = cache / _numba_cache_subpath(copy / folder.relative_to(PACKAGE))
            shutil.copytree(compiled, target, dirs_exist_ok=True)


def _copy(tmp_path: Path, archive_dir: Path, package_dir: Path, file: str = "",
          old: str = "", new: str = "") -> Path:
    """A copy of the archive, and the package copied to ``package_dir`` (replacing the
    previous test's) with ``file`` edited (old -> new)."""
    work = tmp_path / "work"
    shutil.copytree(archive_dir, work)
    target = package_dir / "src" / "loosejam"
    shutil.rmtree(target, ignore_errors=True)
    shutil.copytree(PACKAGE, target, ignore=shutil.ignore_patterns("__pycache__"))
    if file:
        path = target / file
        text = path.read_text()
        assert old in text, f"{old!r} not in {file}"
        path.write_text(text.replace(old, new, 1))
    (work / "src").symlink_to(package_dir / "src")
    return work


def _loosejam(work: Path, *args: str) -> subprocess.CompletedProcess:
    src = (work / "src").resolve()
    env = {**os.environ, "PYTHONPATH": str(src), "NUMBA_CACHE_DIR": str(src.parent / "numba")}
    return subprocess.run([sys.executable, "-m", "loosejam", "archive", *args], cwd=work,
                          env=env, capture_output=True, text=True, timeout=900)


def test_comment_and_docstring_edits_are_no_digest_change(tmp_path):
    copy = tmp_path / "loosejam"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    forces = copy / "dem" / "forces.py"
    text = forces.read_text()
    forces.write_text(text.replace('"""', '"""Reworded. ', 1)
                      .replace("R_FLOOR = 1e-150", "R_FLOOR = 1e-150  # why: r = 0 guard"))
    assert source_digests(copy) == source_digests(PACKAGE)


def test_a_bit_identical_refactor_migrates_and_verify_checks_the_ledger(tmp_path, archive_dir,
                                                                       package_dir):
    before = _files(archive_dir)
    work = _copy(tmp_path, archive_dir, package_dir, "dem/forces.py",
                 "                inv_sig = 1.0 / sig\n"
                 "                e_ij, fn = pair_energy_force(law, 1.0 - r * inv_sig, inv_sig)",
                 "                inv_sigma_ij = 1.0 / sig\n"
                 "                e_ij, fn = pair_energy_force(law, 1.0 - r * inv_sigma_ij,"
                 " inv_sigma_ij)")
    stale = _loosejam(work, "verify", "--n", "0")
    assert stale.returncode == 1 and "STALE" in stale.stdout, stale.stdout + stale.stderr
    # one worker: this first migration compiles the copy's kernels that the session's
    # cache lacks, and two workers would each compile them (the refusal tests run two)
    done = _loosejam(work, "migrate")
    assert done.returncode == 0, done.stdout + done.stderr[-3000:]
    assert "all agree; ledger entry 1" in done.stdout
    entries = read_ledger(work / "results" / "packings")
    assert len(entries) == 1
    entry = entries[0]
    # every (study, group, composition) re-jammed: grid mono/binary, robustness
    # extrapolate and paper_z6 mono/binary, polydisperse mono/polydisperse, accuracy
    # mono/binary
    strata = {tuple(r["stratum"]) for r in entry["rejammed"]}
    assert {s[0] for s in strata} == {"grid", "robustness", "polydisperse", "accuracy",
                                      "finite_size", "friction"}
    assert all(r["result"] == "bit for bit" for r in entry["rejammed"])
    # files renamed, content untouched (each keeps its bytes, only names changed)
    after = _files(work)
    moved = sorted(v for k, v in after.items() if k.endswith(".nc"))
    assert moved == sorted(v for k, v in before.items() if k.endswith(".nc"))
    assert entry["moved"] == len(current_packings(TINY))
    ok = _loosejam(work, "verify", "--entry", "1")
    assert ok.returncode == 0, ok.stdout + ok.stderr[-3000:]
    assert "ledger entry 1:" in ok.stdout and "bit for bit identical" in ok.stdout
    # a hand-edited entry, its digests recomputed so that the chain holds: the packing
    # no longer re-jams to what it records
    ledger = work / "results" / "packings" / "ledger.yaml"
    data = yaml.safe_load(ledger.read_text())
    data["entries"][0]["rejammed"][0]["content"] = "0123456789abcdef"
    data["entries"][0]["digest"] = entry_digest(data["entries"][0])
    ledger.write_text(yaml.safe_dump(data, sort_keys=False))
    forged = _loosejam(work, "verify", "--entry", "1")
    assert forged.returncode == 1, forged.stdout
    assert "the ledger records 0123456789abcdef" in forged.stdout
    # an edit without recomputing the digest breaks the chain before any re-jam
    data["entries"][0]["moved"] += 1
    ledger.write_text(yaml.safe_dump(data, sort_keys=False))
    broken = _loosejam(work, "verify", "--n", "0")
    assert broken.returncode == 1 and "was edited" in broken.stdout, broken.stdout


@pytest.mark.parametrize("file, old, new", [
    # one ulp of a kernel constant: 0.5 -> nextafter(0.5, 1)
    ("dem/forces.py", "            sig = 0.5 * (di + d[j])\n            if r2 < sig * sig:",
     "            sig = 0.5000000000000001 * (di + d[j])\n            if r2 < sig * sig:"),
    # the same floating-point sum in another order
    ("dem/forces.py", "            r2 = dx * dx + dy * dy + dz * dz\n            sig = 0.5 * (di",
     "            r2 = dz * dz + dy * dy + dx * dx\n            sig = 0.5 * (di"),
], ids=["one_ulp_constant", "reordered_sum"])
def test_a_change_of_the_bits_makes_migrate_refuse_and_change_nothing(tmp_path, archive_dir,
                                                                      package_dir, file, old,
                                                                      new):
    work = _copy(tmp_path, archive_dir, package_dir, file, old, new)
    before = _files(work)
    done = _loosejam(work, "migrate", "--jobs", "2")  # the first mismatch cancels the rest
    assert done.returncode == 1, done.stdout + done.stderr[-3000:]
    line = done.stdout.strip().splitlines()[-1]
    assert "REFUSED" in line and "re-jams differently" in line and "nothing changed" in line
    assert "archived/recomputed" in line  # names the variable(s)
    assert _files(work) == before


def test_migrate_with_nothing_to_move_says_so(tmp_path, archive_dir, package_dir):
    work = _copy(tmp_path, archive_dir, package_dir)
    done = _loosejam(work, "migrate")
    assert done.returncode == 0, done.stderr[-2000:]
    assert "nothing to migrate" in done.stdout
    listed = json.dumps(sorted(_files(work)))
    assert "ledger" not in listed
