"""The provenance commit: "+dirty" marks modified sources, not the workflow's outputs."""

from __future__ import annotations

import subprocess
from pathlib import Path

from loosejam.io import git_commit


def _git(repo: Path, *args: str) -> str:
    return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
                          cwd=repo, check=True, capture_output=True, text=True).stdout.strip()


def test_outputs_rewritten_by_a_run_do_not_make_the_tree_dirty(tmp_path):
    repo = tmp_path / "repo"
    for name in ("src/m.py", "results/phi_rcp.nc", "figures/fig1a.png", "README.md"):
        (repo / name).parent.mkdir(parents=True, exist_ok=True)
        (repo / name).write_text("v1\n")
    _git(repo.parent, "init", "-q", str(repo))
    _git(repo, "add", ".")
    _git(repo, "commit", "-q", "-m", "one")
    head = _git(repo, "rev-parse", "HEAD")
    assert git_commit(repo) == head
    # a run rewrites tracked outputs before a later job records the commit
    (repo / "results" / "phi_rcp.nc").write_text("v2\n")
    (repo / "figures" / "fig1a.png").write_text("v2\n")
    (repo / "results" / "untracked.nc").write_text("new\n")
    assert git_commit(repo) == head
    assert git_commit(repo / "results") == head  # asked from a subfolder: the same
    # a modified source or document is a dirty tree
    (repo / "src" / "m.py").write_text("v2\n")
    assert git_commit(repo) == head + "+dirty"
    _git(repo, "checkout", "-q", "src/m.py")
    (repo / "README.md").write_text("v2\n")
    assert git_commit(repo) == head + "+dirty"


def test_outside_a_repository_the_commit_is_unknown(tmp_path):
    assert git_commit(tmp_path) == "unknown"


def test_code_digest_follows_the_code_not_its_documentation(tmp_path):
    from loosejam.io import code_digest

    pkg = tmp_path / "pkg"
    pkg.mkdir()
    (pkg / "m.py").write_text('"""Doc."""\n\ndef f(x):\n    """Twice."""\n    return 2 * x\n')
    first = code_digest(pkg)
    assert len(first) == 16 and int(first, 16) >= 0
    # docstrings, comments and blank lines are documentation: the same digest
    (pkg / "m.py").write_text('"""Other."""\n# why\n\n\ndef f(x):\n    """2x."""\n'
                              '    return 2 * x  # double\n')
    assert code_digest(pkg) == first
    (pkg / "m.py").write_text('"""Doc."""\n\ndef f(x):\n    return 3 * x\n')
    assert code_digest(pkg) != first
    # a copy elsewhere (a clone) has the same digest: no path, commit or time in it
    other = tmp_path / "clone" / "pkg"
    other.parent.mkdir()
    other.mkdir()
    (other / "m.py").write_text((pkg / "m.py").read_text())
    assert code_digest(other) == code_digest(pkg)
