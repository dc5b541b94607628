"""The workflow on a real single-node Slurm (tests/slurm/cluster.sh), as a user runs it.

The module fixture starts the cluster and runs a slice of the reduced grid (its
first seed, X_s in {0, 0.1}: two jam jobs) twice through
``--executor slurm`` with ``profiles/slurm``, its two SITE values filled in for this
cluster: first the default target with a fault, jam jobs asking for less memory
than Python needs, so that SLURM kills them (theory, which needs no packing, still
completes); then, after ``--unlock``, the two packings without the fault, as one
group job (the rules after jam are single jobs like theory, and each DAG level costs
a poll cycle and two Snakefile parses). The faulty run submits jam jobs
one by one: for a group job Snakemake drops the executor's message that names the
SLURM state. The tests read what each run left in sacct and in results_ci/, and
compare with the session's local run.
Where the platform cannot run Slurm (not root, no apt-get) the tests skip with the
reason; with LOOSEJAM_REQUIRE_SLURM=1 (set by .ci/run) they fail instead.
"""

from __future__ import annotations

import fcntl
import os
import re
import subprocess
import time
from dataclasses import dataclass
from datetime import datetime, timedelta
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from ..workflow_copy import ROOT, job_counts, snakemake, workflow_copy

CLUSTER_SH = Path(__file__).with_name("cluster.sh")
RUN_LIMIT_S = 600  # a SLURM run of the slice takes ~1 min on an idle 2-core machine
# On top of the profile: the first status check after 1 s, not 40 (it nearly doubles
# a short run; after each check that finds nothing finished, the plugin waits 10 s
# longer, whatever --seconds-between-status-checks says); 4 submissions at once are
# plenty for one node.
SLURM = ["--jobs", "4", "--slurm-init-seconds-before-status-checks", "1"]
FAULT = ["--set-resources", "jam:mem_mb=50"]  # a Python process alone needs ~150 MB
# tests/config_ci.yaml's first seed and X_s in {0, 0.1}: mono + (0.85, 0.1), the packings
# of the local run with the same keys (the same positions flags). Each jam job of a
# group runs after the other (one CPU), ~10 s each with the Snakefile parsed twice.
SLICE = {"grid": {"x_small": [0.0, 0.1], "seeds": [1]}}
CI = ["--configfile", "tests/config_ci.yaml", "tests/config_slurm.yaml"]
JAM_POINTS = 2


def _cluster(command: str) -> subprocess.CompletedProcess:
    return subprocess.run([str(CLUSTER_SH), command], capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="module")
def cluster() -> dict[str, str]:
    """A running single-node cluster, its SLURM_CONF, account and partition; stopped
    afterwards, whatever the tests did."""
    # One test session at a time owns the cluster (fixed ports, one state folder):
    # another session's teardown would stop it under this one's runs.
    with open(os.environ.get("LOOSEJAM_SLURM_DIR", "/tmp/loosejam-slurm") + ".lock",
              "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            up = _cluster("up")
            if up.returncode == 77 and os.environ.get("LOOSEJAM_REQUIRE_SLURM") != "1":
                pytest.skip(f"no Slurm on this platform: {up.stderr.strip()}")
            assert up.returncode == 0, up.stdout + up.stderr
            site = dict(line.split("=", 1) for line in _cluster("env").stdout.split())
            with pytest.MonkeyPatch.context() as env:
                env.setenv("SLURM_CONF", site["SLURM_CONF"])
                yield site
        finally:
            down = _cluster("down")
            assert down.returncode == 0, down.stdout + down.stderr
            status = _cluster("status")
            assert "running" not in status.stdout, status.stdout


def _site_profile(workdir: Path, site: dict[str, str], name: str, grouped: bool) -> list[str]:
    """profiles/slurm with its SITE values filled in as a user of this cluster would,
    as profiles/<name> in ``workdir``; without grouping if not ``grouped``."""
    profile = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    profile["default-resources"]["slurm_account"] = site["LOOSEJAM_SLURM_ACCOUNT"]
    profile["default-resources"]["slurm_partition"] = site["LOOSEJAM_SLURM_PARTITION"]
    if not grouped:
        del profile["groups"], profile["group-components"]
    (workdir / "profiles" / name).mkdir(parents=True)
    (workdir / "profiles" / name / "config.yaml").write_text(yaml.safe_dump(profile))
    return ["--workflow-profile", f"profiles/{name}"]


def _outputs(workdir: Path) -> dict[str, int]:
    """Modification time of every file the workflow wrote, by path."""
    return {str(p.relative_to(workdir)): p.stat().st_mtime_ns
            for p in (workdir / "results_ci").rglob("*") if p.is_file()}


def _finished(outputs: dict[str, int]) -> dict[str, int]:
    """The files of finished jobs: the killed jam jobs' logs are rewritten by their rerun."""
    return {path: stamp for path, stamp in outputs.items()
            if not path.startswith("results_ci/logs/jam/")}


@dataclass(frozen=True)
class SlurmRun:
    done: subprocess.CompletedProcess
    output: str
    run_id: str                 # the executor's SLURM run ID: every job's --job-name
    jobs: dict[str, dict]       # SLURM job id -> sacct fields, steps under "steps"


def _sacct(*args: str) -> list[dict[str, str]]:
    fields = ["JobID", "JobName", "State", "Comment", "SubmitLine"]
    done = subprocess.run(["sacct", "-n", "-P", "--format", ",".join(fields), *args],
                          capture_output=True, text=True, timeout=60, check=True)
    # SubmitLine is last and may hold the separator: split off the other fields only.
    return [dict(zip(fields, line.split("|", len(fields) - 1), strict=True))
            for line in done.stdout.splitlines() if line]


def _slurm_jobs(run_id: str, since: datetime) -> dict[str, dict]:
    """The run's SLURM jobs with their steps, once accounting has them all finished."""
    start = since.strftime("%Y-%m-%dT%H:%M:%S")
    deadline = time.monotonic() + 30
    while True:
        rows = _sacct("-S", start, "--name", run_id, "-X")
        ids = [row["JobID"] for row in rows]
        steps = _sacct("-S", start, "-j", ",".join(ids)) if ids else []
        # slurmdbd records asynchronously: wait until no job or step is still open.
        if all(s["State"] not in ("PENDING", "RUNNING") for s in steps) or (
                time.monotonic() > deadline):
            break
        time.sleep(1)
    jobs = {row["JobID"]: dict(row, steps=[]) for row in rows}
    for step in steps:
        job, _, name = step["JobID"].partition(".")
        if name and name not in ("batch", "extern"):
            jobs[job]["steps"].append(step)
    return jobs


def _run_on_slurm(workdir: Path, *args: str, targets: tuple[str, ...] = ()) -> SlurmRun:
    since = datetime.now() - timedelta(minutes=1)
    done = snakemake(workdir, *targets, *SLURM, *CI, *args, timeout=RUN_LIMIT_S)
    output = done.stdout + done.stderr
    found = re.search(r"SLURM run ID: (\S+)", output)
    assert found, output[-3000:]
    return SlurmRun(done, output, found[1], _slurm_jobs(found[1], since))


@dataclass(frozen=True)
class Runs:
    workdir: Path
    fault: SlurmRun
    after_fault: dict[str, int]   # files of the jobs the faulty run finished, by mtime
    rerun: SlurmRun


@pytest.fixture(scope="module")
def runs(cluster, ci_local_run, tmp_path_factory) -> Runs:
    # ci_local_run first: the local run compiles the kernels, so neither run pays it.
    workdir = workflow_copy(tmp_path_factory.mktemp("slurm"))
    (workdir / "tests" / "config_slurm.yaml").write_text(yaml.safe_dump(SLICE))
    one_by_one = _site_profile(workdir, cluster, "slurm-site-single", grouped=False)
    grouped = _site_profile(workdir, cluster, "slurm-site", grouped=True)
    fault = _run_on_slurm(workdir, *one_by_one, *FAULT)
    after_fault = _finished(_outputs(workdir))
    # A killed run leaves the lock behind (spec pitfall); unlocking is harmless here.
    unlock = snakemake(workdir, "--unlock", *CI)
    assert unlock.returncode == 0, unlock.stderr[-3000:]
    rerun = _run_on_slurm(workdir, *grouped, targets=tuple(
        str(p.relative_to(ci_local_run.workdir)) for p in _slice_packings(ci_local_run.workdir)))
    return Runs(workdir, fault, after_fault, rerun)


def _slice_packings(workdir: Path) -> list[Path]:
    """The packing files of the slice in ``workdir``'s results_ci (keyed like the
    local run's: the same job specs)."""
    packings = workdir / "results_ci" / "packings"
    return sorted(path for stem in ("Rr~1.0_Xs~0.0_seed~1", "Rr~0.85_Xs~0.1_seed~1")
                  for path in packings.glob(f"*/n~256_{stem}_*.nc"))


def _jobs_of_rule(run: SlurmRun, rule: str) -> list[dict]:
    """The run's SLURM jobs of ``rule``, or of the group job ``rule`` names."""
    # The executor comments a job rule_<rule>[_wildcards_<values>], a group job
    # rule_<group>_<rules>.
    pattern = f"rule_{rule}(_wildcards_.*)?" if rule != "jam_batch" else "rule_jam_batch_.*"
    return [job for job in run.jobs.values() if re.fullmatch(pattern, job["Comment"])]


def test_a_jam_job_slurm_kills_fails_the_run_with_its_slurm_state(runs):
    fault = runs.fault
    assert fault.done.returncode not in (0, 124, -9), fault.output[-3000:]  # not timed out
    jam = _jobs_of_rule(fault, "jam")
    assert len(jam) == JAM_POINTS
    for job in jam:
        assert job["State"] in ("FAILED", "OUT_OF_MEMORY"), job
        assert f"SLURM-job '{job['JobID']}' failed, SLURM status is: '{job['State']}'" \
            in fault.output
    # The SLURM log of a failed job is kept, and slurmstepd wrote there why.
    logs = re.findall(r"(/\S+/rule_jam/\S+/\d+\.log)", fault.output)
    assert logs and "exceeded memory limit" in Path(logs[0]).read_text()


def test_the_rerun_completes_without_redoing_finished_jobs(runs):
    rerun = runs.rerun
    assert rerun.done.returncode == 0, rerun.output[-3000:]
    # theory is independent of jam: it finished in the faulty run, and only there.
    assert "results_ci/theory.nc" in runs.after_fault
    assert [j["State"] for j in _jobs_of_rule(runs.fault, "theory")] == ["COMPLETED"]
    assert _jobs_of_rule(rerun, "theory") == []
    assert job_counts(rerun.output) == {"jam": JAM_POINTS}
    after = _outputs(runs.workdir)
    for path, stamp in runs.after_fault.items():
        assert after[path] == stamp, f"{path} was redone"


def test_every_jam_job_ran_as_a_completed_slurm_job_step_grouped_in_one_submission(runs):
    (batch,) = _jobs_of_rule(runs.rerun, "jam_batch")  # 2 jam jobs < 20 per group
    assert batch["State"] == "COMPLETED"
    ran = [re.search(r"--target-jobs jam:(\S+)", step["SubmitLine"])[1]
           for step in batch["steps"] if step["State"] == "COMPLETED"]
    packings = sorted((runs.workdir / "results_ci" / "packings").glob("*/*.nc"))
    # <group>/<stem>_<key> (loosejam.archive.store) as Snakemake's wildcards
    expected = [f"group={p.parent.name},stem={p.stem[:-13]},key={p.stem[-12:]}"
                for p in packings]
    assert len(expected) == JAM_POINTS
    assert sorted(ran) == sorted(expected)
    assert all(job["State"] == "COMPLETED" for job in runs.rerun.jobs.values())


def test_slurm_and_local_runs_give_identical_phi_j(runs, ci_local_run):
    slurm = _slice_packings(runs.workdir)
    assert [p.name for p in slurm] == [p.name for p in _slice_packings(ci_local_run.workdir)]
    for path in slurm:  # each file's phi_j(Rr, Xs, seed), one value
        with xr.open_dataset(path) as ds:
            value = ds.phi_j.load()
        local = ci_local_run.phi_j.sel({name: value[name] for name in value.dims})
        assert np.isfinite(value.values).all()
        np.testing.assert_array_equal(value.values, local.values)  # bit for bit


def test_every_key_of_the_slurm_profile_is_documented():
    lines = (ROOT / "profiles" / "slurm" / "config.yaml").read_text().splitlines()
    for number, line in enumerate(lines):
        if re.match(r"\s*[\w-]+:", line):
            assert "#" in line or lines[number - 1].lstrip().startswith("#"), line
    assert sum("# SITE" in line and "CHANGE_ME" in line for line in lines) == 2
