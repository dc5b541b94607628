"""Commands quoted in the docs that finish in seconds print what the docs say they print.

``COMMANDS`` is the one list: (page, command, a regular expression its stdout+stderr
must match); a command must appear verbatim in its page. Extend it with any quick
command a page quotes (README.md's included). Also: every option of every CLI command
has help text.
"""

from __future__ import annotations

import re
import shlex
import subprocess
import sys

import pytest

from .workflow_copy import ROOT

COMMANDS = [
    ("docs/pipeline.md", "loosejam jam --size-ratio 0.9 --x-small 0.1 --seed 1 --n 64 --out s.nc",
     re.escape("[jam] Rr=0.9000 Xs=0.1000 seed=1 N=64: ok phi_J=0.6479193 +- 4.7e-07 "
               "cpu=") + r"\d+\.\ds " + re.escape("evals=6066 capped=0")),
    ("docs/pipeline.md", "loosejam jam --size-ratio 0.9 --x-small 0.1 --seed 1 --n 64 --out s.nc",
     r"numba kernels compiled or loaded in \d+\.\d s CPU \(not in cpu=\)"),
    ("docs/jamming.md", "loosejam jam --size-ratio 0.85 --x-small 0.1 --seed 3 --n 5000 "
     "--out packing.nc --set quench_phi=0.3",
     re.escape("loosejam jam: error: --set quench_phi: quench_phi=0.3 is below "
               "phi_start=0.55: the quench goes up from the random start; set quench_phi "
               ">= phi_start")),
    ("docs/pipeline.md", "compliance-checker --test=cf:1.8 results/phi_rcp.nc",
     "All tests passed!"),
    ("README.md", "loosejam jam --size-ratio 0.9 --x-small 0.1 --seed 1 --n 64 --out s.nc",
     re.escape("[jam] Rr=0.9000 Xs=0.1000 seed=1 N=64: ok phi_J=0.6479193 +- 4.7e-07 "
               "cpu=") + r"\d+\.\ds " + re.escape("evals=6066 capped=0")),
    ("docs/pipeline.md", "loosejam archive verify --n 0",
     r"archive verify: 0 re-jammed bit for bit identical \(\) in \d+ s; ledger chain ok; "
     r"\d+ of \d+ needed packings archived, 0 stale, [1-9]\d* ledger entries"),
]


def _quoted(page: str, command: str) -> bool:
    text = " ".join((ROOT / page).read_text().replace("\\\n", " ").split())
    words = command.split()
    # a quoted command may leave out its trailing options (e.g. --set for the error)
    return any(" ".join(words[:k]) in text
               for k in range(len(words), min(len(words), 5) - 1, -1))


@pytest.mark.parametrize("page, command, expected", COMMANDS,
                         ids=[f"{p}: {c[:60]}" for p, c, _ in COMMANDS])
def test_documented_command_prints_what_its_page_says(tmp_path, page, command, expected):
    assert _quoted(page, command), f"{command!r} is not quoted in {page}"
    words = shlex.split(command)
    if words[0] == "loosejam":
        words = [sys.executable, "-m", "loosejam", *words[1:]]
    # commands that read the committed results or archive run in the repository
    cwd = ROOT if "results/" in command or " archive " in command else tmp_path
    done = subprocess.run(words, cwd=cwd, capture_output=True, text=True, timeout=300)
    assert re.search(expected, done.stdout + done.stderr), done.stdout + done.stderr


HELP = [["jam"], ["warm"], ["archive", "verify"], ["archive", "migrate"], ["archive", "prune"],
        ["bench", "jam"],
        ["bench", "md"], ["bench", "dem"], ["bench", "theory"]]


@pytest.mark.parametrize("command", HELP, ids=" ".join)
def test_every_option_has_help_text(command):
    done = subprocess.run([sys.executable, "-m", "loosejam", *command, "--help"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.rstrip().endswith(":")
                 and ("options" in line or "arguments" in line))
    for i, line in enumerate(lines[start:], start):
        match = re.match(r"^  (-\S+|\w+)(?:[ ,]\S+)*( {2,}(\S.*))?$", line)
        if not match or line.strip().startswith("-h"):
            continue
        described = match.group(3) or (i + 1 < len(lines) and lines[i + 1].startswith(" " * 8))
        assert described, f"loosejam {' '.join(command)}: {line.strip()} has no help text"
