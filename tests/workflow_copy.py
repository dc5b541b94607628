"""Helpers that run the Snakemake workflow in a throw-away copy of the repository."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def workflow_copy(target: Path) -> Path:
    """Copy the workflow files (not results) into ``target`` and return it."""
    target.mkdir(parents=True, exist_ok=True)
    for name in ("Snakefile", "config.yaml"):
        shutil.copy(ROOT / name, target / name)
    for folder in ("scripts", "envs", "profiles", "report"):
        if (ROOT / folder).exists():
            shutil.copytree(ROOT / folder, target / folder, dirs_exist_ok=True)
    (target / "tests").mkdir(exist_ok=True)
    shutil.copy(ROOT / "tests" / "config_ci.yaml", target / "tests" / "config_ci.yaml")
    return target


def snakemake(workdir: Path, *args: str, timeout: float = 600) -> subprocess.CompletedProcess:
    """Run snakemake in ``workdir`` (targets before options: --configfile takes several)."""
    return subprocess.run(
        [sys.executable, "-m", "snakemake", *args],
        cwd=workdir, capture_output=True, text=True, timeout=timeout,
    )
