"""A reproduction leaves the tree byte for byte as it was (issue #37).

``snakemake --cores 2`` (the default target) in a fresh clone rebuilds the aggregate,
the theory, the valley and pair-correlation datasets and the figures from the
committed packing archive (~1 min, no jam job), and must change no tracked byte:
provenance names the code (``code_digest``), not the commit or the time, and figure
metadata holds no date. Fails when committed outputs are stale: regenerate them with
the same command and commit them.
"""

from __future__ import annotations

import os
import subprocess
import sys

from .workflow_copy import ROOT, job_counts


def test_default_target_in_a_fresh_clone_changes_no_tracked_byte(tmp_path):
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
    env = {**os.environ, "PYTHONPATH": str(clone / "src")}  # the clone's code
    env.pop("SOURCE_DATE_EPOCH", None)
    done = subprocess.run(
        ["timeout", "-k", "30", "900", sys.executable, "-m", "snakemake", "--cores", "2"],
        cwd=clone, env=env, capture_output=True, text=True, timeout=960)
    assert done.returncode == 0, done.stderr[-3000:]
    ran = job_counts(done.stdout + done.stderr)
    assert "jam" not in ran and ran.get("figures") == 1, ran  # it did rebuild
    status = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                            cwd=clone, capture_output=True, text=True, check=True).stdout
    assert status == "", status
