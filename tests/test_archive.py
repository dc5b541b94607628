"""The packing archive (loosejam.archive): a packing is reused exactly when it is what
the current code and settings compute.

Unit tests change a copy of the package and compare the source part of the key.
The workflow tests build a tiny archive once (N = 64, two packings: the mono one and
(0.85, 0.1), which keeps its positions), commit it in a temporary git repository and
dry-run Snakemake in fresh ``git clone``s of it (no .snakemake metadata, modification
times from the checkout), with the clone's own sources first on the path.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import netCDF4
import pytest
import yaml

from loosejam import archive
from loosejam.archive.store import packing_paths
from loosejam.workflow.job import binary_job, packing_spec, simulation_knobs

from .workflow_copy import ROOT, job_counts, workflow_copy

TINY = "tests/tiny.yaml"
PACKAGE = ROOT / "src" / "loosejam"


def _package_copy(target: Path) -> Path:
    shutil.copytree(PACKAGE, target, ignore=shutil.ignore_patterns("__pycache__"))
    return target


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"{old!r} not in {path}"
    path.write_text(text.replace(old, new, 1))


# --------------------------------------------------------------------------------------
# the key (pure functions)
# --------------------------------------------------------------------------------------

def test_source_part_ignores_comments_docstrings_and_code_outside_the_engine(tmp_path):
    before = archive.source_digests(_package_copy(tmp_path / "a"))
    pkg = _package_copy(tmp_path / "b")
    _edit(pkg / "dem" / "forces.py", "R_FLOOR = 1e-150",
          "# a comment\n\n\nR_FLOOR = 1e-150  # another one")
    _edit(pkg / "dem" / "forces.py", '"""', '"""A rewritten module docstring.\n\n')
    _edit(pkg / "jamming" / "protocols" / "driver.py", '"""A copy with some fields',
          '"""A copy, reworded, with some fields')
    _edit(pkg / "figures" / "style.py", "DPI = 300", "DPI = 301")
    _edit(pkg / "theory" / "zaccone.py", "PHI_XATOL = 1e-15", "PHI_XATOL = 1e-14")
    _edit(pkg / "analysis" / "valley.py", "import numpy as np", "import numpy as np\nX = 1")
    _edit(pkg / "bench" / "dem.py", "SEED = 20250722", "SEED = 1")
    _edit(pkg / "workflow/grid.py", "def aggregate(",
          "def unused():\n    return 1\n\n\ndef aggregate(")
    _edit(pkg / "io.py", '"omega": {"long_name": "exponent Omega',
          '"omega": {"long_name": "the exponent Omega')
    _edit(pkg / "io.py", 'f"numpy {numpy.__version__};', 'f"numpy: {numpy.__version__};')
    assert archive.source_digests(pkg) == before


@pytest.mark.parametrize("file, old, new, entry", [
    ("dem/forces.py", "R_FLOOR = 1e-150", "R_FLOOR = 1e-140", "dem/forces.py"),
    ("dem/laws.py", "import numpy as np", "import numpy as np\nX = 2", "dem/laws.py"),
    # an effect reached only through its package's registration import
    ("dem/effects/viscous_damping.py", "import numpy as np", "import numpy as np\nX = 4",
     "dem/effects/viscous_damping.py"),
    ("jamming/protocols/extrapolate.py", "for _attempt in range(7):",
     "for _attempt in range(8):", "jamming/protocols/extrapolate.py"),
    ("analysis/order.py", "import numpy as np", "import numpy as np\nX = 3", "analysis/order.py"),
    ("io.py", "ds.to_netcdf(tmp, engine=\"netcdf4\", encoding=encoding)",
     "ds.to_netcdf(tmp, engine=\"netcdf4\", encoding=encoding, format=\"NETCDF4_CLASSIC\")",
     "io.py:write_dataset"),
    ("io.py", '"phi_j": {"long_name": "jamming packing fraction',
     '"phi_j": {"long_name": "the jamming packing fraction', "io.py:VARIABLES"),
    ("io.py", '"positions": {"long_name": "particle centres',
     '"positions": {"long_name": "the particle centres', "io.py:VARIABLES"),
    ("workflow/job.py", 'result = jam_packing(float(point["Rr"]), float(point["Xs"]), seed,',
     'result = jam_packing(float(point["Rr"]), float(point["Xs"]), seed + 1,',
     "workflow/job.py:run_job"),
])
def test_source_part_changes_with_the_engine_and_only_there(tmp_path, file, old, new, entry):
    before = archive.source_digests(_package_copy(tmp_path / "a"))
    pkg = _package_copy(tmp_path / "b")
    _edit(pkg / file, old, new)
    after = archive.source_digests(pkg)
    assert {name for name in before if before[name] != after[name]} == {entry}


def test_closure_holds_the_engine_not_benchmarks_figures_or_theory():
    names = set(archive.source_digests())
    for needed in ("dem/forces.py", "dem/fire.py", "dem/neighbours.py", "dem/laws.py",
                   "dem/effects/registry.py", "dem/effects/viscous_damping.py",
                   "dem/effects/friction.py", "jamming/protocols/driver.py", "jamming/packing.py",
                   "jamming/job.py", "analysis/observables.py", "analysis/order.py",
                   "io.py:write_dataset", "io.py:VARIABLES", "workflow/job.py:run_job",
                   "jamming/accuracy.py", "jamming/dynamic.py"):
        assert needed in names
    # Of theory, only the size distributions a packing's diameters come from, and the
    # closures that config.py (which the protocols' settings records read their
    # defaults from) names.
    allowed_theory = {"theory/distributions.py", "theory/closures.py"}
    for name in names:
        assert not name.startswith(("figures/", "bench/")), name
        assert not name.startswith("theory/") or name in allowed_theory, name
        assert name.split(":")[0] not in {
            "analysis/valley.py", "analysis/pair_correlation.py", "analysis/lattices.py",
            "analysis/accuracy.py", "analysis/robustness.py", "theory/zaccone.py",
            "theory/grid.py", "theory/mixture.py", "workflow/grid.py",
            "workflow/accuracy.py", "archive/store.py"}, name


def _spec(simulation=None, point=(0.85, 0.1, 1), positions=False) -> dict:
    sim = {"n_particles": 64, "protocol": "extrapolate", "law": "hertz",
           "protocol_settings": {"force_tol": 1.0e-7}, **(simulation or {})}
    knobs = simulation_knobs(sim["protocol"], sim["law"], sim["protocol_settings"])
    return packing_spec(knobs, sim["n_particles"], *point, positions)


def _key(simulation=None, point=(0.85, 0.1, 1), positions=False):
    return archive.packing_key(archive.key_inputs(_spec(simulation, point, positions)))


def test_key_is_the_resolved_settings_point_seed_and_positions():
    same = [_key(), _key({"protocol_settings": {}}),  # the default written or not
            _key({"protocol_settings": {"force_tol": 1.0e-7, "pressure_floor": 5.0e-7}})]
    assert len(set(same)) == 1
    assert _key({"protocol_settings": {"max_dphi": 1}}) == \
        _key({"protocol_settings": {"max_dphi": 1.0}})  # int for a float field
    different = [_key(), _key({"protocol_settings": {"force_tol": 2.0e-7}}),
                 _key({"n_particles": 96}), _key({"law": "harmonic"}),
                 _key({"protocol": "bisect"}), _key(point=(0.85, 0.1, 2)),
                 _key(point=(0.9, 0.1, 1)), _key(point=(0.85, 0.2, 1)), _key(positions=True)]
    assert len(set(different)) == len(different)
    assert len(_key()) == 64 and set(_key()) <= set("0123456789abcdef")
    inputs = archive.key_inputs(_spec(point=(1.0, 0.0, 3)))
    assert set(inputs["libraries"]) == {"numpy", "scipy", "numba", "llvmlite"}
    job = binary_job("grid", _spec()["simulation"], 64, 1.0, 0.0, 3)
    assert packing_paths("out", job, _key()).__getitem__(0).as_posix() == \
        f"out/packings/extrapolate/n~64_Rr~1.0_Xs~0.0_seed~3_{_key()[:12]}.nc"


# --------------------------------------------------------------------------------------
# the workflow: a tiny committed archive, fresh clones
# --------------------------------------------------------------------------------------

def _tiny_config() -> dict:
    cfg = yaml.safe_load((ROOT / "tests" / "config_ci.yaml").read_text())
    cfg.update({"output_dir": "results_tiny", "figures_dir": "results_tiny/figures"})
    cfg["grid"] = {"size_ratio": [0.85, 1.0], "x_small": [0.0, 0.1], "seeds": [1]}
    cfg["simulation"]["n_particles"] = 64
    return cfg


def _run(workdir: Path, *args: str, own_src: bool = False, timeout: float = 300):
    env = dict(os.environ)
    if own_src:  # the clone's sources, as after `pip install -e .` in the clone
        env["PYTHONPATH"] = str(workdir / "src")
    return subprocess.run(["timeout", "-k", "30", str(timeout), sys.executable, *args],
                          cwd=workdir, env=env, capture_output=True, text=True,
                          timeout=timeout + 60)


def _dry(workdir: Path, *configfiles: str, targets: tuple[str, ...] = ()) -> tuple[dict, str]:
    args = ["--configfile", TINY, *configfiles]  # one flag: a repeated one replaces
    done = _run(workdir, "-m", "snakemake", *targets, "-n", "--cores", "2", *args, own_src=True)
    out = done.stdout + done.stderr
    assert done.returncode == 0, out[-3000:]
    return job_counts(out), out


def _git(workdir: Path, *args: str) -> None:
    subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=workdir,
                   check=True, capture_output=True)


@pytest.fixture(scope="module")
def origin(tmp_path_factory) -> Path:
    """A repository with the tiny archive committed (its run left .snakemake here)."""
    work = workflow_copy(tmp_path_factory.mktemp("origin"))
    _package_copy(work / "src" / "loosejam")
    for name in ("README.md", ".gitignore"):
        shutil.copy(ROOT / name, work / name)
    (work / TINY).write_text(yaml.safe_dump(_tiny_config()))
    done = _run(work, "-m", "snakemake", "results_tiny/phi_rcp.nc", "--cores", "2",
                "--configfile", TINY)
    assert done.returncode == 0, done.stderr[-3000:]
    _git(work, "init", "-q")
    _git(work, "add", "Snakefile", "config.yaml", "scripts", "envs", "profiles", "report",
         "rules", "tests", "src", "README.md", ".gitignore", "results_tiny/packings")
    _git(work, "commit", "-q", "-m", "tiny archive")
    return work


def _clone(origin: Path, target: Path) -> Path:
    subprocess.run(["git", "clone", "-q", str(origin), str(target)], check=True)
    return target


def _packings(workdir: Path) -> list[Path]:
    return sorted((workdir / "results_tiny" / "packings").glob("*/*.nc"))


def test_fresh_clone_schedules_no_jam_job(origin, tmp_path):
    clone = _clone(origin, tmp_path / "clone")
    assert not (clone / ".snakemake").exists()
    names = [p.name for p in _packings(clone)]
    keys = archive.current_packings({**_tiny_config()}, studies=["grid"])
    assert sorted(names) == sorted(p.paths[0].name for p in keys.values())
    planned, out = _dry(clone)
    assert "jam" not in planned, out[-3000:]
    assert planned.get("aggregate") == 1


def _override(clone: Path, **sections) -> str:
    (clone / "tests" / "change.yaml").write_text(yaml.safe_dump(sections))
    return "tests/change.yaml"


@pytest.mark.parametrize("change, expected", [
    ("engine", {"Rr~0.85_Xs~0.1_seed~1_", "Rr~1.0_Xs~0.0_seed~1_"}),
    ("protocol_setting", {"Rr~0.85_Xs~0.1_seed~1_", "Rr~1.0_Xs~0.0_seed~1_"}),
    ("n_particles", {"Rr~0.85_Xs~0.1_seed~1_", "Rr~1.0_Xs~0.0_seed~1_"}),
    ("law", {"Rr~0.85_Xs~0.1_seed~1_", "Rr~1.0_Xs~0.0_seed~1_"}),
    ("positions", {"Rr~1.0_Xs~0.0_seed~1_"}),  # the mono packing no longer keeps them
    ("grid_point", {"Rr~0.85_Xs~0.5_seed~1_"}),
    ("seed", {"Rr~0.85_Xs~0.1_seed~2_", "Rr~1.0_Xs~0.0_seed~2_"}),
])
def test_a_change_reruns_exactly_the_packings_it_alters(origin, tmp_path, change, expected):
    clone = _clone(origin, tmp_path / "clone")
    configs = []
    if change == "engine":
        _edit(clone / "src/loosejam/dem/forces.py", "R_FLOOR = 1e-150", "R_FLOOR = 1e-140")
    elif change == "protocol_setting":
        configs.append(_override(clone, simulation={"protocol_settings": {"force_tol": 2.0e-7}}))
    elif change == "n_particles":
        configs.append(_override(clone, simulation={"n_particles": 96}))
    elif change == "law":
        configs.append(_override(clone, simulation={"law": "harmonic"}))
    elif change == "positions":
        configs.append(_override(clone, simulation={
            "save_positions": [{"size_ratio": 0.85, "x_small": 0.1}]}))
    elif change == "grid_point":
        configs.append(_override(clone, grid={"x_small": [0.0, 0.1, 0.5]}))
    else:
        configs.append(_override(clone, grid={"seeds": [1, 2]}))
    planned, out = _dry(clone, *configs)
    assert planned.get("jam") == len(expected), out[-3000:]
    scheduled = {line.split("/")[-1].rsplit("_", 1)[0].split("_", 1)[1] + "_"
                 for line in out.splitlines()
                 if line.strip().startswith("output:") and "/packings/" in line}
    assert scheduled == expected


def test_changes_that_cannot_alter_a_packing_rerun_none(origin, tmp_path):
    clone = _clone(origin, tmp_path / "clone")
    src = clone / "src" / "loosejam"
    _edit(src / "dem/forces.py", "R_FLOOR = 1e-150", "# why this floor\nR_FLOOR = 1e-150  # !")
    _edit(src / "dem/fire.py", '"""', '"""Reworded docstring. ')
    _edit(src / "figures/style.py", "DPI = 300", "DPI = 200")
    _edit(src / "theory/zaccone.py", "PHI_XATOL = 1e-15", "PHI_XATOL = 1e-14")
    with open(clone / "README.md", "a") as readme:
        readme.write("\nA new paragraph.\n")
    _edit(clone / "scripts/figures.py", '"""Snakemake script', '"""The Snakemake script')
    theory = _override(clone, theory={"z_target": 6.1})
    planned, out = _dry(clone, theory)
    assert "jam" not in planned, out[-3000:]
    assert {"aggregate", "theory"} <= set(planned)


def test_with_metadata_a_docstring_edit_reruns_nothing(origin, tmp_path):
    """Where the jobs ran here (.snakemake exists), params and code triggers agree."""
    work = tmp_path / "work"
    shutil.copytree(origin, work, symlinks=True)
    assert (work / ".snakemake").is_dir()
    target = ("results_tiny/phi_rcp.nc",)
    _edit(work / "src/loosejam/dem/forces.py", '"""', '"""Reworded docstring. ')
    planned, out = _dry(work, targets=target)
    assert planned == {}, out[-3000:]  # nothing: phi_rcp.nc was made here too
    _edit(work / "src/loosejam/dem/forces.py", "R_FLOOR = 1e-150", "R_FLOOR = 1e-140")
    planned, out = _dry(work, targets=target)
    assert planned.get("jam") == 2, out[-3000:]


def test_a_stale_key_asked_for_by_name_is_refused(origin, tmp_path):
    clone = _clone(origin, tmp_path / "clone")
    done = _run(clone, "-m", "snakemake",
                "results_tiny/packings/extrapolate/n~64_Rr~0.85_Xs~0.1_seed~1_0123456789ab.nc",
                "-n", "--cores", "1", "--configfile", TINY, own_src=True)
    assert done.returncode != 0
    assert "not a packing of the current code" in done.stdout + done.stderr


# --------------------------------------------------------------------------------------
# verify (the drift guard) and prune
# --------------------------------------------------------------------------------------

def _archive_cmd(workdir: Path, *args: str, configs=(TINY,)):
    extra = [f for c in configs for f in ("--configfile", c)]
    return _run(workdir, "-m", "loosejam", "archive", *args, *extra)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_verify_rejams_a_mono_and_a_binary_packing_bit_for_bit(origin, tmp_path, jobs):
    clone = _clone(origin, tmp_path / "clone")
    done = _archive_cmd(clone, "verify", "--n", "2", "--jobs", jobs)  # the same line
    assert done.returncode == 0, done.stdout + done.stderr[-3000:]
    lines = done.stdout.splitlines()
    assert len(lines) == 1 and "2 re-jammed bit for bit identical" in lines[0]
    assert "Rr~1.0_Xs~0.0_seed~1_" in lines[0] and "Rr~0.85_Xs~0.1_seed~1_" in lines[0]
    assert re.search(r"2 of \d+ needed packings archived, 0 stale, 0 ledger entries",
                     lines[0]), lines[0]
    for path in _packings(clone):  # the key is recorded in the file as well
        with netCDF4.Dataset(path) as nc:
            assert path.stem.endswith(nc.getncattr("archive_key")[:12])
            inputs = json.loads(nc.getncattr("archive_key_inputs"))
            assert inputs["job"]["n_particles"] == 64
            assert inputs["job"]["positions"] == ("positions" in nc.variables)


def test_verify_names_a_tampered_packing(origin, tmp_path):
    clone = _clone(origin, tmp_path / "clone")
    binary = next(p for p in _packings(clone) if "Rr~0.85" in p.name)
    with netCDF4.Dataset(binary, "a") as nc:
        nc["phi_j"][:] = nc["phi_j"][:] + 1e-11  # above the round-off tolerance (1e-12)
    done = _archive_cmd(clone, "verify", "--n", "2", "--jobs", "2")  # re-jams in a pool
    assert done.returncode == 1
    assert len(done.stdout.splitlines()) == 1
    assert "MISMATCH" in done.stdout and binary.name in done.stdout and "phi_j" in done.stdout
    # A file whose recorded key is not its name's fails before any re-jam.
    mono = next(p for p in _packings(clone) if "Rr~1.0" in p.name)
    with netCDF4.Dataset(mono, "a") as nc:
        nc.setncattr("archive_key", "0" * 64)
    done = _archive_cmd(clone, "verify", "--n", "0")
    assert done.returncode == 1 and mono.name in done.stdout and "recorded key" in done.stdout


def test_verify_fails_on_a_stale_archive_and_passes_on_none(origin, tmp_path):
    clone = _clone(origin, tmp_path / "clone")
    stale = _override(clone, simulation={"protocol_settings": {"force_tol": 2.0e-7}})
    done = _archive_cmd(clone, "verify", "--n", "2", configs=(TINY, stale))
    assert done.returncode == 1, done.stderr[-3000:]
    assert len(done.stdout.splitlines()) == 1
    assert "STALE" in done.stdout and "loosejam archive migrate" in done.stdout
    elsewhere = _override(clone, output_dir="results_none")
    done = _archive_cmd(clone, "verify", configs=(TINY, elsewhere))
    assert done.returncode == 0
    assert len(done.stdout.splitlines()) == 1
    assert "nothing to verify: 0 of" in done.stdout and "(no archive yet)" in done.stdout


def test_prune_removes_only_what_no_current_key_names(origin, tmp_path):
    clone = _clone(origin, tmp_path / "clone")
    kept = _packings(clone)
    old = kept[0].with_name(kept[0].name.rsplit("_", 1)[0] + "_0123456789ab.nc")
    shutil.copy(kept[0], old)
    done = _archive_cmd(clone, "prune", "--dry-run")
    assert "would remove 1 stale files; kept 2" in done.stdout and old.exists()
    done = _archive_cmd(clone, "prune")
    assert done.returncode == 0 and "removed 1 stale files; kept 2" in done.stdout
    assert _packings(clone) == kept


def test_key_leaves_out_the_settings_its_protocol_never_reads():
    # Tuning the damped compression (md_*) or the paper rule's knobs must not invalidate
    # the archived default packings, but must rerun the packings of those protocols.
    md = {"protocol_settings": {"md_strain_rate": 3.0e-6}}
    paper = {"protocol_settings": {"strain_step": 1.0e-4, "paper_z_target": 5.5}}
    assert _key(md) == _key() and _key(paper) == _key()
    for protocol, changes in (("paper_md", md), ("paper_z6", paper)):
        base = {"protocol": protocol}
        changed = {"protocol": protocol, **changes}
        assert _key(changed) != _key(base), protocol
    resolved = simulation_knobs("extrapolate", "hertz", {})
    assert not any(name.startswith("md_") for name in resolved["protocol_settings"])
    assert "force_tol" in resolved["protocol_settings"]


def test_drift_guard_tells_roundoff_from_drift(tmp_path):
    import xarray as xr

    from loosejam.archive import ROUNDOFF_RTOL
    from loosejam.archive import differences as _differences

    def packing(name, spread, phi):
        path = tmp_path / name
        xr.Dataset({"realised_polydispersity": ((), spread), "phi_j": ((), phi),
                    "realised_skewness": ((), 1.0 if spread else 0.0),  # 0/0 of one size
                    "status": ((), 0)}).to_netcdf(path)
        return path

    archived = packing("a.nc", 3.372627522643249e-15, 0.6428922)
    other_cpu = packing("b.nc", 0.0, 0.6428922 + 1e-16)  # the reduction's last bits
    drifted = packing("c.nc", 0.0, 0.6428922 + 1e-7)  # a changed trajectory
    assert _differences(archived, other_cpu) != []  # not bit for bit
    assert _differences(archived, other_cpu, ROUNDOFF_RTOL) == []
    assert [d.split()[0] for d in _differences(archived, drifted, ROUNDOFF_RTOL)] == ["phi_j"]


def test_engine_digest_is_the_source_part_in_one_value(tmp_path):
    # What the bench caches key their engine by: a docstring edit keeps it, a code edit
    # of the engine changes it.
    # (the digests are cached per package folder: each edit gets its own copy)
    before = archive.engine_digest(_package_copy(tmp_path / "a"))
    assert len(before) == 16
    reworded = _package_copy(tmp_path / "b")
    _edit(reworded / "jamming" / "protocols" / "driver.py", '"""A copy with some fields',
          '"""A copy, reworded, with some fields')
    assert archive.engine_digest(reworded) == before
    edited = _package_copy(tmp_path / "c")
    _edit(edited / "dem" / "forces.py", "R_FLOOR = 1e-150", "R_FLOOR = 1e-140")
    assert archive.engine_digest(edited) != before


def test_the_md_cache_key_follows_the_bench_records_code_the_archive_key_does_not(tmp_path):
    # loosejam bench md caches records that its own functions compute (the recounts at
    # other contact thresholds, ...) from the damped compression: its key names them
    # through ``extra``; the archive's key does not depend on them.
    from loosejam.bench.md import MD_SOURCE

    base = _package_copy(tmp_path / "a")
    plain, md = archive.engine_digest(base), archive.engine_digest(base, extra=MD_SOURCE)
    assert md != plain
    edited = _package_copy(tmp_path / "b")
    _edit(edited / "bench" / "md.py", 'THRESHOLD_FACTORS = {"h/10": 0.1, "h*10": 10.0}',
          'THRESHOLD_FACTORS = {"h/10": 0.2, "h*10": 10.0}')
    assert archive.engine_digest(edited) == plain
    assert archive.engine_digest(edited, extra=MD_SOURCE) != md
    # the damped compression itself is in both (protocols/paper_md.py imports jamming/dynamic.py)
    compression = _package_copy(tmp_path / "c")
    _edit(compression / "jamming" / "dynamic.py",
          "KNEE_FRACTIONS = (0.02, 0.05, 0.1, 0.2, 0.3)", "KNEE_FRACTIONS = (0.02, 0.05, 0.1)")
    assert archive.engine_digest(compression) != plain
    assert archive.engine_digest(compression, extra=MD_SOURCE) != md
    with pytest.raises(KeyError):
        archive.engine_digest(base, extra=[("loosejam.bench.md", "no_such_function")])


@pytest.mark.parametrize("args, files, message", [
    (["verify", "--configfile", "missing.yaml"], {}, "--configfile missing.yaml: no such file"),
    (["prune", "--configfile", "bad.yaml"], {"bad.yaml": "grid: [1, 2"}, "bad.yaml: not YAML"),
    (["verify", "--configfile", "list.yaml"], {"list.yaml": "- 1\n- 2\n"},
     "list.yaml: a config must be a mapping"),
    (["migrate", "--configfile", "key.yaml"], {"key.yaml": "simulation: {n_particles: -5}\n"},
     "simulation.n_particles"),
    (["prune", "--configfile", "key.yaml"], {"key.yaml": "no_such_key: 1\n"}, "no_such_key"),
    (["verify", "--n", "-1"], {}, "argument --n: must be >= 0, got -1"),
    (["verify", "--entry", "0"], {}, "argument --entry: must be >= 1, got 0"),
    (["migrate", "--jobs", "0"], {}, "argument --jobs: must be >= 1, got 0"),
    (["verify", "--jobs", "0"], {}, "argument --jobs: must be >= 1, got 0"),
    (["verify", "--entry", "3"], {}, "--entry must be a ledger entry 1..0, got 3"),
])
def test_archive_commands_reject_bad_input_in_one_line(tmp_path, args, files, message):
    shutil.copy(ROOT / "config.yaml", tmp_path / "config.yaml")
    (tmp_path / "config.yaml").write_text(
        (ROOT / "config.yaml").read_text().replace("output_dir: results", "output_dir: none"))
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    done = subprocess.run([sys.executable, "-m", "loosejam", "archive", *args], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert message in lines[-1], lines
    assert "Traceback" not in done.stderr
    assert not (tmp_path / "none").exists()  # nothing written
