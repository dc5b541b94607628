"""The workflow under Ctrl-C, under two umasks, and with damaged datasets (issue #37).

One reduced workflow (9 jam jobs at N = 1200) in a scratch copy, in order: a run stopped
by SIGINT to its whole process group (a terminal's Ctrl-C); the rerun under umask 077,
which must keep every packing that was finished bit for bit; then garbage in
phi_rcp.nc and theory.nc, which stops the reading rule in one line and is rebuilt by
the next run, to the same bytes.
"""

from __future__ import annotations

import base64
import hashlib
import os
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from .workflow_copy import job_counts, snakemake, workflow_copy

CONFIG = {
    "output_dir": "results_int", "figures_dir": "results_int/figures",
    "grid": {"size_ratio": [0.85, 1.0], "x_small": [0.0, 0.1, 0.5], "seeds": [1, 2, 3]},
    "simulation": {"n_particles": 1200,
                   "save_positions": [{"size_ratio": 0.85, "x_small": 0.1}]},
    "theory": {"fine_grid": {"n_size_ratio": 21, "n_x_small": 21}},
}
ARGS = ["--configfile", "tests/config_int.yaml"]


def _digests(folder: Path) -> dict[str, tuple[str, int]]:
    # keyed <group>/<name>: the archive's packings/<group>/<stem>_<key>.nc
    return {f"{p.parent.name}/{p.name}": (hashlib.sha256(p.read_bytes()).hexdigest(),
                                          p.stat().st_mtime_ns)
            for p in folder.glob("*/*.nc")}


def _incomplete(workdir: Path) -> set[str]:
    root = workdir / ".snakemake" / "incomplete"
    names = set()
    for marker in root.rglob("*"):
        if marker.is_file() and marker.name != "migration_underway":
            encoded = "".join(part.lstrip("@") for part in marker.relative_to(root).parts)
            names.add(base64.urlsafe_b64decode(encoded).decode())
    return names


def _mode(path: Path) -> int:
    return stat.S_IMODE(path.stat().st_mode)


@pytest.fixture(scope="module")
def stopped(tmp_path_factory):
    """The workdir after a Ctrl-C'd run: (workdir, packings before the rerun, output)."""
    workdir = workflow_copy(tmp_path_factory.mktemp("interrupt"))
    (workdir / "tests" / "config_int.yaml").write_text(yaml.safe_dump(CONFIG))
    packings = workdir / "results_int" / "packings"
    logs = workdir / "results_int" / "logs" / "jam"

    def start():  # a terminal's child: SIGINT at its default, umask 022
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        os.umask(0o022)

    with open(workdir / "run1.txt", "w") as out:
        proc = subprocess.Popen(
            [sys.executable, "-m", "snakemake", "results_int/phi_rcp.nc", "--cores", "2",
             *ARGS], cwd=workdir, stdout=out, stderr=subprocess.STDOUT,
            start_new_session=True, preexec_fn=start)
        deadline = time.monotonic() + 300
        while time.monotonic() < deadline:  # 2 packings done, 1 job inside its kernels
            done = {p.stem for p in packings.glob("*/*.nc")}
            busy = [log for log in logs.glob("*/*.log") if log.stem not in done
                    and "] start" in log.read_text()] if logs.exists() else []
            if len(done) >= 2 and busy:
                break
            time.sleep(0.2)
        else:
            proc.kill()
            raise AssertionError("the run never had 2 packings done and 1 running")
        sent = time.monotonic()
        os.killpg(proc.pid, signal.SIGINT)
        proc.wait(timeout=120)
    took = time.monotonic() - sent
    return workdir, _digests(packings), (workdir / "run1.txt").read_text(), proc.returncode, took


def test_ctrl_c_stops_the_run_quickly_and_leaves_only_whole_packings(stopped):
    workdir, finished, output, returncode, took = stopped
    packings = workdir / "results_int" / "packings"
    assert returncode != 0 and took < 30, (returncode, took)
    assert "Segmentation fault" not in output and "Traceback" not in output
    assert 2 <= len(finished) < 9
    assert [p.name for p in packings.glob("*/*") if not p.name.endswith(".nc")] == []  # no scratch
    # Every file there is a complete packing, and none is marked incomplete: a job that
    # finished during the shutdown unmarked its own output (loosejam.interrupt).
    assert not {f"results_int/packings/{name}" for name in finished} & _incomplete(workdir)
    stopped_logs = [p for p in (workdir / "results_int/logs/jam").glob("*/*.log")
                    if "interrupted by SIGINT" in p.read_text()]
    assert stopped_logs, "no running job was stopped"
    for log in stopped_logs:
        assert log.read_text().splitlines()[-1].startswith("jam: interrupted by SIGINT: stopped")
        assert not (packings / log.parent.name / (log.stem + ".nc")).exists()
    for name in finished:
        assert _mode(packings / name) == 0o644  # umask 022


def test_rerun_keeps_every_finished_packing_bit_for_bit_and_follows_umask(stopped):
    workdir, finished, _, _, _ = stopped
    packings = workdir / "results_int" / "packings"
    done = subprocess.run(
        [sys.executable, "-m", "snakemake", "results_int/phi_rcp.nc", "--cores", "2", *ARGS],
        cwd=workdir, capture_output=True, text=True, timeout=600,
        preexec_fn=lambda: os.umask(0o077))
    assert done.returncode == 0, done.stderr[-3000:]
    assert job_counts(done.stdout + done.stderr).get("jam") == 9 - len(finished)
    after = _digests(packings)
    assert len(after) == 9
    for name, digest in finished.items():
        assert after[name] == digest, f"{name} was redone or changed"
    for name in set(after) - set(finished):
        assert _mode(packings / name) == 0o600  # umask 077
    assert _mode(workdir / "results_int" / "phi_rcp.nc") == 0o600


@pytest.mark.parametrize("damaged, target, reader", [
    ("phi_rcp.nc", "results_int/valley.nc", "valley"),
    ("theory.nc", "results_int/figures/fig1a.pdf", "figures"),
])
def test_damaged_dataset_stops_its_reader_in_one_line_and_the_next_run_rebuilds_it(
        stopped, damaged, target, reader):
    workdir = stopped[0]
    results = workdir / "results_int"
    assert snakemake(workdir, target, "--cores", "2", *ARGS).returncode == 0
    path = results / damaged
    good = hashlib.sha256(path.read_bytes()).hexdigest()
    path.write_bytes(b"\x89HDF garbage, an interrupted copy\n" * 40)
    failed = snakemake(workdir, target, "--cores", "2", *ARGS)
    output = failed.stdout + failed.stderr
    line = (f"error: results_int/{damaged} is unreadable (ValueError: did not find a match "
            "in any of xarray's currently installed IO backends")
    assert failed.returncode != 0 and line in output
    assert "lost sys.stderr" not in output and "Traceback" not in output
    log = (results / "logs" / f"{reader}.log").read_text().splitlines()
    assert len(log) == 1 and log[0].startswith(line) and log[0].endswith("rebuild it")
    assert not path.exists()
    again = snakemake(workdir, target, "--cores", "2", *ARGS)  # no --forcerun
    assert again.returncode == 0, again.stderr[-3000:]
    # rebuilt from the same packings by the same code: the same bytes
    assert hashlib.sha256(path.read_bytes()).hexdigest() == good
