"""The user documentation: README.md and docs/*.md.

Checks that the README stays a short user's page, that nothing the docs point at is
dangling (relative links, and repository paths written in backticks or code blocks),
and that the README's two quick-start commands are the ones CI runs.
"""

from __future__ import annotations

import fnmatch
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = sorted((ROOT / "docs").glob("*.md"))
PAGES = [README, *DOCS]
README_MAX_CHARS = 12_000

# Top-level folders whose paths, written in backticks or code blocks, are checked.
REPO_PREFIXES = (
    "benchmarks", "docs", "envs", "figures", "profiles", "report", "results", "rules",
    "scripts", "src", "tests",
)
# Outputs that the workflow or a documented command writes, not committed. Patterns
# (fnmatch); each is named on a docs page with the command or rule that writes it.
GENERATED = (
    "results/theory.nc",
    "results/packings/*",
    "results/logs/*.log",  # every rule's log (Snakefile, rules/*.smk)
    "results/logs/jam/*",
    "results/robustness/*",
    "results/polydisperse/*",
    "results/benchmarks/*",
    "results/pair_correlation.nc",
    "results/valley.nc",
    "results/robustness.nc",
    "results/polydisperse.nc",
    "results/polydisperse_theory.nc",
    "figures/robustness.*",
    "figures/polydisperse.*",
)

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
FENCE = re.compile(r"^```[^\n]*\n(.*?)^```", re.S | re.M)
SPAN = re.compile(r"`([^`]+)`")  # an inline code span may continue on the next line
PREFIX_ALTERNATION = "|".join(REPO_PREFIXES)
PATH = re.compile(rf"(?<![\w./~-])((?:{PREFIX_ALTERNATION})/[\w./~*{{}}<>-]*)")


def _code_text(text: str) -> list[str]:
    """The code blocks and inline code spans of a Markdown text."""
    blocks = FENCE.findall(text)
    rest = FENCE.sub("", text)
    return blocks + SPAN.findall(rest)


def _alternatives(path: str) -> list[str]:
    """`figures/x.pdf/.png` names two files; any other path names itself."""
    m = re.fullmatch(r"(.*)\.(\w+)/\.(\w+)", path)
    return [f"{m[1]}.{m[2]}", f"{m[1]}.{m[3]}"] if m else [path]


def _exists(path: str) -> bool:
    """A repository path exists: a file or folder, a glob match, or a stem of files.

    `{name}` placeholders count as wildcards; `figures/fig1a` (no suffix) exists when
    `figures/fig1a.*` does.
    """
    pattern = re.sub(r"\{[^}]*\}|<[^>]*>", "*", path.rstrip("/"))
    if (ROOT / pattern).exists():
        return True
    return bool(list(ROOT.glob(pattern)) or list(ROOT.glob(pattern + ".*")))


def _generated(path: str) -> bool:
    """A documented generated output, or the folder that holds such outputs."""
    path = path.rstrip("/")
    return any(fnmatch.fnmatch(path, g) or (g.endswith("/*") and path == g[:-2])
               for g in GENERATED)


def repo_paths(text: str) -> set[str]:
    """Every repository-looking path in the code of a Markdown text."""
    found = set()
    for code in _code_text(text):
        for raw in PATH.findall(code):
            path = raw.rstrip(".,:;")
            found.update(_alternatives(path))
    return found


def test_readme_is_a_short_page():
    n = len(README.read_text(encoding="utf-8"))
    assert n <= README_MAX_CHARS, f"README.md has {n} characters (at most {README_MAX_CHARS})"


def test_docs_folder_has_the_pages_the_readme_promises():
    names = {p.name for p in DOCS}
    assert {"theory.md", "dem.md", "jamming.md", "accuracy.md", "pipeline.md",
            "verdict.md"} <= names


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_relative_links_resolve(page):
    missing = []
    for target in LINK.findall(page.read_text(encoding="utf-8")):
        if re.match(r"[a-z]+:", target) or target.startswith("#"):
            continue
        path = (page.parent / target.split("#", 1)[0]).resolve()
        if not path.exists():
            missing.append(target)
    assert not missing, f"{page.name}: dangling links {missing}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_repository_paths_exist_or_are_generated(page):
    text = page.read_text(encoding="utf-8")
    missing = sorted(p for p in repo_paths(text) if not (_exists(p) or _generated(p)))
    assert not missing, f"{page.name}: paths neither in the repository nor generated: {missing}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_retired_entry_points_or_outside_references(page):
    text = page.read_text(encoding="utf-8")
    retired = re.findall(r"python -m loosejam\.\w+\.bench", text)
    outside = re.findall(r"shared/spec|/work/", text)
    assert not retired, f"{page.name}: use `loosejam bench ...`, not {retired}"
    assert not outside, f"{page.name}: refers outside the repository: {outside}"


def quick_start_commands() -> list[str]:
    """The ```bash blocks of the README's "Quick start" section, one command each."""
    text = README.read_text(encoding="utf-8")
    section = text.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    blocks = re.findall(r"```bash\n(.*?)```", section, re.S)
    return [b.strip() for b in blocks]


def ci_command() -> str:
    """The command line of .ci/run that installs and tests (the one that makes the venv;
    after it only the archive's drift guard runs)."""
    lines = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    commands = [ln.strip() for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    (command,) = [c for c in commands if c.startswith("python3 -m venv")]
    after = commands[commands.index(command) + 1:]
    assert after == ["loosejam archive verify --n 2"], after
    return command


def test_quick_start_has_two_one_line_commands_with_one_install():
    commands = quick_start_commands()
    assert len(commands) == 2 and all("\n" not in c for c in commands), commands
    reproduce, test = commands
    install, tail = reproduce.rsplit(" && ", 1)
    assert tail == "snakemake --cores 2"
    assert test == f"{install} && ruff check . && pytest"
    for requirement in re.findall(r"pip install -r (\S+)", install):
        assert (ROOT / requirement).is_file(), f"the quick start installs from {requirement}"


def test_readme_test_command_is_what_ci_runs():
    assert quick_start_commands()[1] == ci_command()


def _short(value: float, digits: int = 1) -> str:
    """A number as the README writes it: -3.115e-04 -> '-3.1e-4'."""
    mantissa, exponent = f"{value:.{digits}e}".split("e")
    return f"{mantissa}e{int(exponent)}"


def test_readme_verdict_quotes_the_committed_valley_table():
    # The verdict's numbers are the committed run's (figures/valley.csv, written by the
    # workflow): a regenerated table with a README left behind fails here.
    header = [line for line in (ROOT / "figures" / "valley.csv").read_text().splitlines()
              if line.startswith("#")]
    valley = next(line for line in header if line.startswith("# valley:"))
    scatter = next(line for line in header if line.startswith("# measured per-seed"))
    m = re.search(r"min Delta = (\S+) \+- (\S+) \(SE, (\d+) seeds\) at R_r = (\S+), "
                  r"X_s = (\S+?): .*Welch p = ([\d.]+)\); (\d+) of (\d+) binary points", valley)
    assert m, valley
    verdict = README.read_text().split("## Verdict", 1)[1].split("\n## ", 1)[0]
    flat = " ".join(verdict.split())
    expected = [f"{_short(float(m[1]))} +- {_short(float(m[2]))} (SE)",
                f"(R_r, X_s) = ({float(m[4]):g}, {float(m[5]):g})", f"p = {m[6]}",
                f"{m[7]} of the {m[8]} points"]
    s = re.search(r"\(pooled\) = (\S+) \(mono phi_J = (\S+)\)", scatter)
    expected += [f"{_short(float(s[1]))}", f"mono phi_J = {s[2]}"]
    for text in expected:
        assert text in flat, f"README verdict lacks {text!r} (figures/valley.csv: {valley})"


def test_readme_verdict_quotes_the_committed_robustness_table():
    # The verdict's per-protocol numbers are the robustness study's (figures/robustness.csv,
    # header lines written from results/robustness.nc): a rerun with a stale README fails.
    pattern = re.compile(
        r"# (\w+): (\d+) seeds per point ok; Delta < -2 SE at (\d+) and > \+2 SE at (\d+) of "
        r"(\d+) binary points; the paper's \S+ lies (\S+) to (\S+) SE from Delta; per-seed "
        r"s\.d\. (\S+) to (\S+) \(paper")
    header = (ROOT / "figures" / "robustness.csv").read_text().splitlines()
    found = [m for m in map(pattern.match, header) if m]
    assert [m[1] for m in found] == ["extrapolate", "paper_z6", "paper_md_z6", "paper_md_knee"]
    verdict = README.read_text().split("## Verdict", 1)[1].split("\n## ", 1)[0]
    flat = " ".join(verdict.split())
    for m in found:
        part = flat.split(f"`{m[1]}`", 1)[1]
        part = part.split("`", 1)[0]
        seen = "no valley" if m[3] == "0" else "a valley"
        for text in (f"{m[2]} seeds", seen, f"below -2 SE at {m[3]} of {m[5]}",
                     f"above +2 SE at {m[4]} of {m[5]}", f"{m[6]} to {m[7]} SE",
                     f"s.d. {_short(float(m[8]))} to {_short(float(m[9]))}"):
            assert text in part, f"README verdict on {m[1]} lacks {text!r}"
