"""Helpers that run the Snakemake workflow in a throw-away copy of the repository."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CI = ["--configfile", "tests/config_ci.yaml"]  # the reduced grid, into results_ci/


def workflow_copy(target: Path) -> Path:
    """Copy the workflow files (not results) into ``target`` and return it."""
    target.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / name, target / name)
    for folder in ("scripts", "envs", "profiles", "report", "rules"):
        if (ROOT / folder).exists():
            shutil.copytree(ROOT / folder, target / folder, dirs_exist_ok=True)
    (target / "tests").mkdir(exist_ok=True)
    shutil.copy(ROOT / "tests" / "config_ci.yaml", target / "tests" / "config_ci.yaml")
    return target


def snakemake(workdir: Path, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    """Run snakemake in ``workdir`` (targets before options: --configfile takes several).

    Under coreutils timeout: TERM to the whole process group after ``timeout`` s, KILL
    30 s later, because Snakemake ignores TERM while it waits on cluster jobs. Exit
    status 124 (or -9, once KILL was needed) means it ran out of time.
    """
    return subprocess.run(
        ["timeout", "-k", "30", str(timeout), sys.executable, "-m", "snakemake", *args],
        cwd=workdir, capture_output=True, text=True, timeout=timeout + 60,
    )


def job_counts(output: str) -> dict[str, int]:
    """Jobs per rule from the "Job stats" table Snakemake prints (dry run or run)."""
    jobs, started = {}, False
    for line in output.splitlines():
        parts = line.split()
        if parts[:2] == ["job", "count"]:
            started = True
            continue
        if started and len(parts) == 2 and parts[1].isdigit():
            if parts[0] == "total":
                break
            jobs[parts[0]] = int(parts[1])
    return jobs
