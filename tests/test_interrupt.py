"""Ctrl-C and TERM stop a jam job within a second, in one line, leaving no file.

Every child here starts with SIGINT at its default disposition (``_default_sigint``):
a background job of a non-interactive shell inherits SIGINT *ignored*, and a test that
sends SIGINT to such a process would test nothing.
"""

from __future__ import annotations

import hashlib
import signal
import subprocess
import sys
import textwrap
import time
import types
from pathlib import Path

import pytest

from loosejam.interrupt import Interrupted, mark_complete, run_in_child

JAM = [sys.executable, "-m", "loosejam", "jam", "--size-ratio", "0.8", "--x-small", "0.3",
       "--seed", "1", "--n", "5000"]


def _default_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _wait_for(path: Path, text: str, timeout: float = 180.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if path.exists() and text in path.read_text():
            return
        time.sleep(0.1)
    raise AssertionError(f"{text!r} never appeared in {path}")


@pytest.mark.parametrize("signum, status", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_ends_a_running_jam_in_one_line_and_leaves_no_file(tmp_path, signum, status):
    kept = tmp_path / "finished.nc"
    kept.write_bytes(b"a finished packing of another job")
    digest = hashlib.sha256(kept.read_bytes()).hexdigest()
    out, err = tmp_path / "p.nc", tmp_path / "err.txt"
    with open(err, "w") as stderr:
        proc = subprocess.Popen([*JAM, "--out", str(out)], stdout=subprocess.PIPE,
                                stderr=stderr, text=True, preexec_fn=_default_sigint)
        _wait_for(err, "[jam Rr=0.8 Xs=0.3 seed=1] start")  # inside the FIRE kernels
        time.sleep(1.0)
        sent = time.monotonic()
        proc.send_signal(signum)
        stdout, _ = proc.communicate(timeout=30)
    took = time.monotonic() - sent
    lines = [line for line in err.read_text().splitlines() if not line.startswith("[jam ")]
    name = signal.Signals(signum).name
    assert proc.returncode == status, (proc.returncode, lines)
    assert lines == [f"loosejam jam: interrupted by {name}: stopped, {out} not written"]
    assert stdout == ""  # no summary line: no packing
    # The kernel does not delay the stop: finishing this N = 5000 packing would take a
    # minute or more; the bound is loose because a loaded shared machine (load 9 on 2
    # cores, seen here) delays any process by seconds. Measured unloaded: ~0.4 s.
    assert took < 15.0, took
    assert sorted(p.name for p in tmp_path.iterdir()) == ["err.txt", "finished.nc"]
    assert hashlib.sha256(kept.read_bytes()).hexdigest() == digest


def test_pending_sigint_crashes_a_kernel_returning_a_namedtuple_but_not_in_a_child(tmp_path):
    # The root cause (loosejam.interrupt): numba boxes a NamedTuple result by calling its
    # Python constructor, which raises the pending KeyboardInterrupt inside numba's C
    # code: a segmentation fault. run_in_child's parent runs no kernel and stops at once.
    script = tmp_path / "kernel.py"
    script.write_text(textwrap.dedent("""
        import sys
        from typing import NamedTuple
        import numpy as np
        from numba import njit
        from loosejam.interrupt import Interrupted, run_in_child

        class Out(NamedTuple):
            steps: int
            value: float

        @njit
        def spin(n):
            s = 0.0
            for i in range(n):
                s += np.sin(i * 1e-3)
            return Out(n, s)

        spin(10)
        print("ready", flush=True)
        if sys.argv[1] == "direct":
            spin(400_000_000)
        else:
            try:
                run_in_child(spin, 4_000_000_000)
            except Interrupted as exc:
                print(exc, flush=True)
                sys.exit(exc.exit_status)
    """))
    results = {}
    for mode in ("direct", "child"):
        proc = subprocess.Popen([sys.executable, str(script), mode], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, preexec_fn=_default_sigint)
        assert proc.stdout.readline() == "ready\n"
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        out, _ = proc.communicate(timeout=120)
        results[mode] = (proc.returncode, out)
    assert results["direct"][0] == -signal.SIGSEGV
    assert results["child"] == (130, "interrupted by SIGINT\n")


def test_an_error_in_the_child_is_raised_in_the_parent():
    with pytest.raises(ZeroDivisionError):
        run_in_child(divmod, 1, 0)
    assert run_in_child(divmod, 7, 2) == (3, 1)
    assert Interrupted(signal.SIGTERM).exit_status == 143


@pytest.mark.parametrize("output", ["results/packings/Rr~0.85_Xs~0.1_seed~1_0123456789ab.nc",
                                    "results/" + "x" * 400 + ".nc"])
def test_mark_complete_removes_the_marker_snakemake_wrote(tmp_path, output):
    from snakemake.persistence.file import FilePersistence

    incomplete = tmp_path / ".snakemake" / "incomplete"
    incomplete.mkdir(parents=True)
    # Snakemake's own path of the marker (its FilePersistence, long names split in '@' dirs)
    fake = types.SimpleNamespace(_fetch_max_len=lambda subject: 255)
    marker = Path(FilePersistence._record_path(fake, str(incomplete), output))
    marker.parent.mkdir(parents=True, exist_ok=True)
    marker.write_text('{"external_jobid": null}')
    other = incomplete / "b3RoZXI="
    other.write_text("{}")
    assert mark_complete(output, tmp_path)
    assert not marker.exists() and other.exists()
    assert sorted(p.name for p in incomplete.iterdir()) == ["b3RoZXI="]  # '@' dirs gone
    assert not mark_complete(output, tmp_path)
    assert not mark_complete(output, tmp_path / "not-a-workdir")


def test_a_warm_up_that_diverges_does_not_fail_the_job(capsys):
    # The frictional protocol with doubled damping (the friction study's double_damping
    # variant at mu = 0.1): stable for the job's d = 1 spheres (gamma_rot dt / (2 I) =
    # 1.0), unstable for the warm-up's d = 0.8 ones (1.56): the 32-sphere warm-up blows
    # up. It used to fail every such job in seconds; now it reports one line and returns.
    from loosejam.interrupt import warm_kernels
    from loosejam.jamming import jam_packing, settings_for

    simulation = {"protocol": "friction", "law": "hertz",
                  "protocol_settings": {"friction_mu": 0.1, "friction_gamma": 0.4}}
    settings = settings_for({**simulation["protocol_settings"], "law": "hertz",
                             "protocol": "friction"})
    with pytest.raises(ValueError, match="positions must be finite"):
        jam_packing(0.8, 0.5, 0, 32, settings, progress=None)  # the warm-up's packing
    warm_kernels(simulation)
    err = capsys.readouterr().err
    assert "the 32-sphere warm-up failed (positions must be finite)" in err
    assert err.count("\n") == 1
    # a bad simulation is still an error of the job, not of the warm-up
    with pytest.raises(ValueError):
        warm_kernels({**simulation, "protocol_settings": {"friction_mu": -1.0}})
