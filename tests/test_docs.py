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
    "results/finite_size.nc",  # snakemake finite_size (rules/finite_size.smk)
    "figures/finite_size.*",
    "results/friction.nc",  # snakemake friction (rules/friction.smk)
    "figures/friction.*",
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
    assert after == ["loosejam archive verify --n 5 --jobs 2"], after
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
    """A number as the README writes it: -3.115e-04 -> '-3.1e-4' (NaN: 'nan')."""
    if value != value:
        return "nan"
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


def test_readme_verdict_table_is_the_committed_robustness_table():
    # Each cell of the README's verdict table is a row of figures/robustness.csv (written
    # from results/robustness.nc): Delta +- SE (how many SE the paper's depth lies away);
    # the last row the mono phi_J. A rerun with a stale README fails here.
    import csv

    lines = [line for line in (ROOT / "figures" / "robustness.csv").read_text().splitlines()
             if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    protocols = list(dict.fromkeys(r["protocol"] for r in rows))
    assert protocols == ["extrapolate", "paper_z6", "paper_md_z6", "paper_md_knee"]
    text = README.read_text()
    table = [line for line in text.split("## Verdict", 1)[1].split("\n## ", 1)[0]
             .splitlines() if line.startswith("| ")]
    header = [c.strip().split()[0].strip("`") for c in table[0].strip("|").split("|")][1:]
    assert header == protocols
    cells = {line.split("|")[1].strip(): [c.strip() for c in line.strip("|").split("|")[1:]]
             for line in table[2:]}

    def signed(value: float) -> str:
        s = _short(value)
        return s if s.startswith("-") else "+" + s

    for r in rows:
        column = protocols.index(r["protocol"])
        if float(r["size_ratio"]) == 1.0:
            assert cells["mono phi_J"][column] == f"{float(r['phi_j_mean']):.5f}"
            continue
        assert int(r["n_ok"]) == 10
        point = f"({float(r['size_ratio']):g}, {float(r['x_small']):g})"
        want = (f"{signed(float(r['delta']))} +- {_short(float(r['delta_err']))} "
                f"({float(r['paper_depth_sigma']):.1f})")
        assert cells[point][column] == want, (point, r["protocol"])
    # the figure and the table are read at a glance: both inside the first 3,000 characters
    assert text.index("figures/fig1b.png") < 3000 and text.index("| mono phi_J") < 3000
    assert "10 seeds per point" in text[:3000]


def _signed(value: float, digits: int = 1) -> str:
    s = _short(value, digits)
    return s if s.startswith("-") else "+" + s


def friction_rows(path: Path = ROOT / "results" / "friction.nc") -> list[str]:
    """The table rows docs/verdict.md ("Frictional spheres") quotes from the committed
    friction study: mono phi_J(mu), z_J(mu) beside Silbert's; Delta(mu) per binary point;
    the protocol variants' shift. ``python -c "from tests.test_docs import
    friction_rows; print(*friction_rows(), sep='\\n')"`` prints them."""
    import numpy as np
    import xarray as xr

    rows = []
    with xr.open_dataset(path) as ds:
        mono = ds.isel(point=0)
        for mu in ds.mu.values:
            p = mono.sel(mu=mu)
            rows.append(
                f"| {mu:g} | {int(p.n_ok)} | {float(p.phi_j_mean):.5f} +- "
                f"{_short(float(p.phi_j_sem))} | {float(ds.silbert_phi_c.sel(mu=mu)):.3f} | "
                f"{float(p.z_backbone_mean):.2f} +- {float(p.z_backbone_sem):.2f} | "
                f"{float(ds.silbert_z_c.sel(mu=mu)):.2f} | {float(p.sliding_fraction_mean):.2f} | "
                f"{float(ds.theory_phi_mono.sel(mu=mu)):.4f} | {float(p.cpu_seconds_median):.0f} |")
        for a in range(1, ds.sizes["point"]):
            p = ds.isel(point=a)
            for mu in ds.mu.values:
                q = p.sel(mu=mu)
                if not np.isfinite(float(q.delta)):
                    continue
                pairs = int((p.phi_j.sel(mu=mu).notnull()
                             & mono.phi_j.sel(mu=mu).notnull()).sum())
                rows.append(
                    f"| ({float(p.size_ratio):g}, {float(p.x_small):g}) | {mu:g} | {pairs} | "
                    f"{_signed(float(q.delta))} +- {_short(float(q.delta_err))} | "
                    f"{float(q.delta / q.delta_err):+.1f} | "
                    f"{_signed(float(ds.theory_delta.isel(point=a).sel(mu=mu)))} |")
        for label in ds.variant.values:
            for mu in ds.mu.values:
                v = ds.sel(variant=label, mu=mu)
                if not np.isfinite(float(v.variant_shift)):
                    continue
                rows.append(
                    f"| {label} | {mu:g} | {int(v.variant_phi_j.notnull().sum())} | "
                    f"{_signed(float(v.variant_shift))} +- {_short(float(v.variant_shift_err))} | "
                    f"{_short(float(ds.phi_j_sd.isel(point=0).sel(mu=mu)))} | "
                    f"{float(v.variant_cpu_seconds.median()):.0f} |")
    return rows


def test_verdict_friction_tables_are_the_committed_friction_study():
    # docs/verdict.md quotes results/friction.nc (written by `snakemake friction`): every
    # row of its three tables, so a rerun with stale docs fails here. The study is the
    # issue's design, complete: every mu with >= 5 mono seeds, 10 pairs per binary point
    # at mu = 0.1 and 1, 5 seeds per protocol variant; the README's one line quotes the
    # Delta +- SE of both binary points at mu = 1.
    import xarray as xr

    with xr.open_dataset(ROOT / "results" / "friction.nc") as ds:
        assert int(ds.n_ok.isel(point=0).min()) >= 5, ds.n_ok.isel(point=0).values
        assert int(ds.n_ok.sel(mu=[0.1, 1.0]).min()) == 10
        assert int(ds.variant_phi_j.sel(mu=[0.1, 1.0]).notnull().sum()) == 20
        at_one = [f"{_signed(float(ds.delta.isel(point=a).sel(mu=1.0)))} +- "
                  f"{_short(float(ds.delta_err.isel(point=a).sel(mu=1.0)))}"
                  for a in range(1, ds.sizes["point"])]
    text = (ROOT / "docs" / "verdict.md").read_text().split("## Frictional spheres", 1)[1]
    for row in friction_rows():
        assert row in text, f"docs/verdict.md lacks the friction row {row!r}"
    verdict = " ".join(README.read_text().split("## Verdict", 1)[1].split("\n## ", 1)[0]
                       .split())
    for quoted in at_one:
        assert quoted in verdict, f"README verdict lacks the friction Delta {quoted!r}"


def finite_size_rows(path: Path = ROOT / "results" / "finite_size.nc") -> list[str]:
    """The table rows docs/verdict.md ("Finite size") quotes from the committed
    finite-size study: phi_J, s.d. and Delta per (point, N); the fits per point; the cost
    per N. ``python -c "from tests.test_docs import finite_size_rows;
    print(*finite_size_rows(), sep='\\n')"`` prints them."""
    import xarray as xr

    rows = []
    with xr.open_dataset(path) as ds:
        names = [f"({float(r):.3g}, {float(x):g})" for r, x in
                 zip(ds.size_ratio.values, ds.x_small.values, strict=True)]
        for k, name in enumerate(names):
            for n in ds.n_particles.values:
                p = ds.isel(point=k).sel(n_particles=n)
                delta = ("" if k == 0 else
                         f"{_signed(float(p.delta), 2)} +- {_short(float(p.delta_err))}")
                rows.append(f"| {name} | {int(n)} | {int(p.n_ok)} | "
                            f"{float(p.phi_j_mean):.5f} +- {_short(float(p.phi_j_sem))} | "
                            f"{_short(float(p.phi_j_sd))} | {delta} |")
        for k, name in enumerate(names):
            p = ds.isel(point=k)
            delta = ("" if k == 0 else
                     f"{_signed(float(p.delta_inf), 2)} +- {_short(float(p.delta_inf_err))}")
            rows.append(f"| {name} | {float(p.phi_inf):.5f} +- {_short(float(p.phi_inf_err))} | "
                        f"{delta} | {float(p.sd_exponent):.2f} +- {float(p.sd_exponent_err):.2f} | "
                        f"{_short(float(p.n_paper_scatter))} +- "
                        f"{_short(float(p.n_paper_scatter_err))} |")
        for n in ds.n_particles.values:
            p = ds.sel(n_particles=n)
            cpu = float(p.cpu_seconds_median)
            cpu_text = f"{cpu:.3g}" if cpu < 100 else f"{cpu:.0f}"  # no 1.91e+03
            rows.append(f"| {int(n)} | {cpu_text} | "
                        f"{_short(float(p.force_evaluations_median), 2)} | "
                        f"{float(p.peak_memory_mb_max):.0f} |")
    return rows


def test_verdict_finite_size_tables_are_the_committed_finite_size_study():
    # docs/verdict.md quotes results/finite_size.nc (written by `snakemake finite_size`):
    # every row of its three tables, so a rerun with stale docs fails here. The study is
    # the design, complete: >= 10 seeds up to N = 5000, 6 at 10000 and 20000, 4 at
    # 50000, every seed ok; the README's one line quotes phi_inf +- SE of mono and
    # Delta_inf of (0.9, 0.1).
    import xarray as xr

    with xr.open_dataset(ROOT / "results" / "finite_size.nc") as ds:
        need = {500: 10, 1000: 10, 2000: 10, 5000: 10, 10000: 6, 20000: 6, 50000: 4}
        for n, seeds in need.items():
            assert int(ds.n_ok.sel(n_particles=n).min()) >= seeds, (n, ds.n_ok.values)
        quoted = [f"{float(ds.phi_inf[0]):.5f} +- {_short(float(ds.phi_inf_err[0]))}",
                  f"{_signed(float(ds.delta_inf[1]), 2)} +- {_short(float(ds.delta_inf_err[1]))}"]
    text = (ROOT / "docs" / "verdict.md").read_text().split("## Finite size", 1)[1]
    for row in finite_size_rows():
        assert row in text, f"docs/verdict.md lacks the finite-size row {row!r}"
    verdict = " ".join(README.read_text().split("## Verdict", 1)[1].split("\n## ", 1)[0]
                       .split())
    for number in quoted:
        assert number in verdict, f"README verdict lacks the finite-size number {number!r}"
