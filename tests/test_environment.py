"""pyproject.toml, requirements.lock, envs/loosejam.yaml and the installed packages agree.

pyproject.toml holds version ranges (library use); requirements.lock the exact pins the
README's commands and .ci/run install; envs/loosejam.yaml the same packages for conda.
"""

import re
import tomllib
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import yaml
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
#: The README's test command (quick start command 2), what .ci/run runs.
TEST_COMMAND = ("python3 -m venv .venv && . .venv/bin/activate && pip install -r "
                "requirements.lock && pip install --no-deps -e . && ruff check . && pytest")


def _requirements(group: str | None) -> list[Requirement]:
    """pyproject's requirements of the core (None) or an extra, without loosejam itself."""
    lines = PROJECT["dependencies"] if group is None else \
        PROJECT["optional-dependencies"][group]
    return [r for r in map(Requirement, lines) if canonicalize_name(r.name) != "loosejam"]


def _all_requirements() -> list[Requirement]:
    return [r for group in (None, *PROJECT["optional-dependencies"]) for r in _requirements(group)]


def _lock() -> dict[str, Version]:
    pins: dict[str, Version] = {}
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        req = Requirement(line)
        (spec,) = req.specifier  # exactly one specifier ...
        assert spec.operator == "==" and "*" not in spec.version, line  # ... an exact pin
        assert not req.extras and req.marker is None and req.url is None, line
        name = canonicalize_name(req.name)
        assert name not in pins, f"{req.name} pinned twice"
        pins[name] = Version(spec.version)
    return pins


def test_lock_pins_every_dependency_within_pyprojects_range():
    pins = _lock()
    assert "loosejam" not in pins  # installed from the work tree, not pinned
    # numba's compiler and the checker's units library are transitive: pinned too.
    assert {"llvmlite", "cf-units", "cftime", "setuptools", "snakemake-interface-common"} <= \
        set(pins)
    for req in _all_requirements():
        name = canonicalize_name(req.name)
        assert name in pins, f"{req} is not pinned in requirements.lock"
        assert req.specifier.contains(pins[name], prereleases=True), \
            f"requirements.lock pins {name}=={pins[name]}, outside pyproject's {req}"


def test_installed_packages_are_the_locked_versions():
    pins = _lock()
    for req in _all_requirements():
        name = canonicalize_name(req.name)
        try:
            installed = Version(version(name))
        except PackageNotFoundError:
            raise AssertionError(f"{name} (pyproject {req}) is not installed") from None
        assert installed == pins[name], \
            f"{name} {installed} installed, requirements.lock pins {pins[name]}"
    for name in ("llvmlite", "cftime", "cf-units"):
        assert Version(version(name)) == pins[name], name


def test_extras_slurm_and_test():
    extras = PROJECT["optional-dependencies"]
    assert [canonicalize_name(Requirement(r).name) for r in extras["slurm"]] == \
        ["snakemake-executor-plugin-slurm"]
    # The test extra takes the slurm extra (tests/slurm) by referring to it.
    assert "loosejam[slurm]" in extras["test"]
    assert {"pytest", "compliance-checker", "packaging"} <= \
        {canonicalize_name(r.name) for r in _requirements("test")}


def test_ci_runs_the_readmes_test_command_from_the_lock():
    lines = (ROOT / ".ci" / "run").read_text().splitlines()
    assert TEST_COMMAND in lines


def _split(requirement: str) -> tuple[str, str]:
    match = re.match(r"^\s*([A-Za-z0-9_.\-]+)\s*(.*)$", requirement)
    assert match, requirement
    return canonicalize_name(match.group(1)), match.group(2).replace(" ", "")


def test_conda_environment_matches_pyproject_dependencies():
    wanted = {canonicalize_name(r.name): str(r.specifier) for r in _all_requirements()}
    env = yaml.safe_load((ROOT / "envs" / "loosejam.yaml").read_text())
    listed = dict(
        _split(d) for d in env["dependencies"] if isinstance(d, str) and not
        d.startswith(("python", "pip"))
    )
    assert listed == wanted


def test_conda_pip_section_resolves_from_the_env_files_folder():
    """conda runs the pip section in the env file's folder: the paths point at the repo."""
    env = yaml.safe_load((ROOT / "envs" / "loosejam.yaml").read_text())
    (pip,) = [d["pip"] for d in env["dependencies"] if isinstance(d, dict)]
    assert pip == ["-r ../requirements.lock", "-e .."]
    folder = ROOT / "envs"
    assert (folder / "../requirements.lock").resolve() == ROOT / "requirements.lock"
    assert (folder / "..").resolve() == ROOT and (ROOT / "pyproject.toml").is_file()


def test_snakefile_rules_declare_no_conda_environment():
    """No rule has conda: (the copy Snakemake makes of an env file cannot resolve '..').

    tests/test_pipeline.py's lint test accepts exactly the one lint this leaves.
    """
    files = [ROOT / "Snakefile", *sorted((ROOT / "rules").glob("*.smk"))]
    for path in files:
        assert not re.search(r"^\s*conda:", path.read_text(), re.MULTILINE), path
