"""Stopping a packing job with Ctrl-C or a batch system's TERM: quickly, cleanly, losing nothing.

Why a child process: a numba kernel holds the interpreter for as long as it runs
(seconds to minutes at N = 5000) and Python runs a signal handler only between
bytecodes. Worse, a SIGINT that arrives during a kernel is handled when the kernel
returns, while numba boxes its result: a kernel that returns a NamedTuple (the
engine's ``FireOutcome``) calls the tuple's Python constructor, which raises the
pending KeyboardInterrupt inside numba's boxing code, and numba does not check for
it: the process dies with a segmentation fault (rc 139). A plain numba loop that
returns a float raises KeyboardInterrupt as usual, which is why this is the project's.

So ``run_in_child`` computes in a forked child that ignores SIGINT (it never sees a
pending signal, so it never crashes) while the parent, which runs no numba, waits on
a pipe and so takes SIGINT and SIGTERM at once: it kills the child, removes the
child's scratch folder and raises ``Interrupted``. ``write_packing`` puts the file in
place with one rename only after the child has finished: an interrupted job leaves
no file, a finished one a complete file. ``loosejam jam`` prints one line and exits
with ``EXIT_INTERRUPTED`` + the signal number's offset (130 for SIGINT, 143 for
SIGTERM, the shells' convention).

Under Snakemake, ``mark_complete`` removes Snakemake's "incomplete" marker of the
output that the job has just put in place (see its docstring): a job that finishes
while Snakemake shuts down after a Ctrl-C keeps its packing, and the profile's
``rerun-incomplete`` does not redo it.
"""

from __future__ import annotations

import base64
import os
import pickle
import shutil
import signal
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: exit status of an interrupted job: 128 + the signal number (130 SIGINT, 143 SIGTERM).
EXIT_INTERRUPTED = 128
#: the signals that stop a job cleanly.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class Interrupted(Exception):
    """The job was stopped by ``signum`` (SIGINT or SIGTERM); nothing was written.

    ``exit_status``: 128 + signum, what the CLI and the jam rule's script exit with.
    """

    def __init__(self, signum: int):
        self.signum = int(signum)
        self.exit_status = EXIT_INTERRUPTED + self.signum
        super().__init__(f"interrupted by {signal.Signals(self.signum).name}")


class ChildFailed(RuntimeError):
    """The child process died without a result (killed by a signal, e.g. out of memory)."""


def _raise_interrupted(signum, frame):
    raise Interrupted(signum)


def _die_with_parent() -> None:
    """Ask Linux to SIGKILL this process when its parent dies (prctl PR_SET_PDEATHSIG)."""
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):  # not Linux: an orphan finishes its packing alone
        pass


def run_in_child(func: Callable[..., Any], *args: Any, **kwargs: Any) -> Any:
    """``func(*args, **kwargs)`` computed in a forked child; its (picklable) return value.

    The child ignores SIGINT; a SIGINT or SIGTERM to the parent (or its process
    group) kills the child at once and raises ``Interrupted`` in the parent, within
    milliseconds whatever the child is computing. An exception of ``func`` is raised
    again in the parent (``ChildFailed`` if it cannot be pickled, or if the child
    dies without a result). The child's stdout and stderr are the parent's.
    POSIX only (os.fork).
    """
    read_end, write_end = os.pipe()
    sys.stdout.flush()
    sys.stderr.flush()
    previous = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    for s in STOP_SIGNALS:  # installed before the fork: no signal can fall in between
        signal.signal(s, _raise_interrupted)
    pid = os.fork()
    if pid == 0:  # the child: compute, send the result, leave without cleanup
        status = 0
        try:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            signal.signal(signal.SIGTERM, signal.SIG_DFL)
            _die_with_parent()
            os.close(read_end)
            try:
                payload = pickle.dumps((True, func(*args, **kwargs)))
            except BaseException as exc:
                try:
                    payload = pickle.dumps((False, exc))
                except Exception:
                    payload = pickle.dumps((False, ChildFailed(f"{type(exc).__name__}: {exc}")))
            with os.fdopen(write_end, "wb") as pipe:
                pipe.write(payload)
            sys.stdout.flush()
            sys.stderr.flush()
        except BaseException:
            status = 1
        finally:
            os._exit(status)
    os.close(write_end)
    try:
        with os.fdopen(read_end, "rb") as pipe:
            payload = pipe.read()
        _, wait_status = os.waitpid(pid, 0)
    except Interrupted:
        _kill(pid)
        raise
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
    if not payload:
        raise ChildFailed(f"the job's process ended without a result ({_describe(wait_status)})")
    ok, value = pickle.loads(payload)
    if not ok:
        raise value
    return value


def _kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
    except (ProcessLookupError, ChildProcessError):
        pass


def _describe(wait_status: int) -> str:
    if os.WIFSIGNALED(wait_status):
        return f"killed by {signal.Signals(os.WTERMSIG(wait_status)).name}"
    return f"exit status {os.waitstatus_to_exitcode(wait_status)}"


def _write_in_child(paths: list[Path], compute: Callable[..., Any], warm, args, kwargs):
    """The child's part of ``write_files``: kernels first, then the job, into ``paths``;
    returns the compile seconds and the summary text the job printed."""
    import io

    start = time.process_time()
    warm_kernels(warm)
    compiled = time.process_time() - start
    summary = io.StringIO()
    compute(paths, *args, **{**kwargs, "summary": (summary,)})
    return compiled, summary.getvalue()


def warm_kernels(simulation=None) -> None:
    """Compile or load from numba's cache the kernels a job of ``simulation`` runs.

    A 32-sphere packing with the job's protocol and law (``simulation``: a config's or
    job spec's section with protocol, law, protocol_settings; protocol ``paper_md`` is
    the damped compression; None: the defaults), so that the job's own CPU time
    (``cpu=``) counts no compilation.

    The warm-up only compiles: if its packing fails (ValueError or FloatingPointError,
    e.g. a damping that is stable for the job's spheres but not for the warm-up's
    smaller ones, d = 0.8: the explicit rotational damping needs gamma_rot dt / (2 I)
    <= 1, I = d^2 / 10), one line goes to stderr and the job runs anyway; whatever the
    warm-up did not compile, the job compiles (and counts) itself. A job that fails
    the same way still fails, in its own run.
    """
    from .jamming import jam_packing, settings_for

    if simulation is None:
        settings = settings_for({})
    else:
        protocol = simulation["protocol"]
        settings = settings_for({
            **simulation["protocol_settings"], "law": simulation["law"],
            "protocol": "paper_md_z6" if protocol == "paper_md" else protocol})
    try:
        jam_packing(0.8, 0.5, 0, 32, settings, progress=None)
    except (ValueError, FloatingPointError) as error:
        print(f"loosejam warm: the 32-sphere warm-up failed ({error}); the job compiles "
              "what it needs itself", file=sys.stderr)


def write_files(outs, compute: Callable[..., Any], *args: Any, warm=None, summary=None,
                **kwargs: Any) -> float:
    """Run ``compute(paths, *args, summary=..., **kwargs)`` in a child, then put its
    files at ``outs``.

    ``compute`` writes one file at each of ``paths`` (scratch paths with the names of
    ``outs``, in a scratch folder beside the first, on the same file system, so each
    file's own history line names its ``out``) and prints its summary lines to each
    stream of its ``summary`` keyword; once the child has finished, one rename per file
    moves them into place; the scratch folder is always removed. The files get the
    umask's mode; then the summary goes to the streams of ``summary`` (default:
    sys.stdout). ``warm``: the simulation whose kernels ``warm_kernels`` loads first.
    Returns the CPU seconds the child spent compiling or loading the numba kernels,
    which the packing's ``cpu=`` leaves out. Raises Interrupted (nothing at ``outs``
    is touched), OSError for an ``out`` that cannot be written, and what ``compute``
    raises.
    """
    from .io import follow_umask

    outs = [Path(o) for o in outs]
    streams = (sys.stdout,) if summary is None else summary
    scratch = Path(tempfile.mkdtemp(prefix=f".{outs[0].name}.", suffix=".part",
                                    dir=outs[0].parent))
    paths = [scratch / str(k) / out.name for k, out in enumerate(outs)]
    try:
        for path in paths:
            path.parent.mkdir()
        compiled, text = run_in_child(_write_in_child, paths, compute, warm, args, kwargs)
        for path, out in zip(paths, outs, strict=True):
            out.parent.mkdir(parents=True, exist_ok=True)
            os.replace(path, out)
            follow_umask(out)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    for out in outs:
        mark_complete(out)
    for stream in streams:  # once the files are in place: a summary line means a file
        stream.write(text)
        stream.flush()
    return compiled


def _at_path(compute: Callable[..., Any]) -> Callable[..., Any]:
    def one_file(paths, *args, **kwargs):
        return compute(*args, path=paths[0], **kwargs)
    return one_file


def write_packing(out: str | os.PathLike[str], compute: Callable[..., Any], *args: Any,
                  **kwargs: Any) -> float:
    """``write_files`` for one file: ``compute(*args, path=..., **kwargs)`` (as
    ``workflow.job.run_jam_job``), its kernels warmed for ``kwargs["simulation"]``."""
    return write_files([out], _at_path(compute), *args, warm=kwargs.get("simulation"),
                       **kwargs)


def write_job(job: dict[str, Any], summary=None) -> float:
    """``write_files`` for a jam job of any study (``loosejam.archive.job_spec``:
    {"spec", "attrs", "outputs"}): ``workflow.job.run_job`` in a child."""
    from .workflow.job import run_job

    def compute(paths, summary):
        return run_job(job["spec"], paths, attrs=job["attrs"], summary=summary)

    return write_files(job["outputs"], compute, warm=job["spec"].get("simulation"),
                       summary=summary)


def mark_complete(output: str | os.PathLike[str], workdir: str | os.PathLike[str] = ".") -> bool:
    """Remove Snakemake's "incomplete" marker of ``output`` (a file now complete).

    Snakemake marks a job's outputs incomplete when it starts the job and unmarks
    them when it processes the job's success; after a Ctrl-C it stops processing, so
    a job that finishes during the shutdown stays marked and ``--rerun-incomplete``
    (the profile's setting) deletes and recomputes it. A packing is renamed into
    place whole (``write_packing``), so once it exists the marker is wrong. The marker
    is ``<workdir>/.snakemake/incomplete/<urlsafe base64 of the path as Snakemake
    names it>``, split into '@'-prefixed folders of at most NAME_MAX - 1 characters
    (snakemake.persistence.file, Snakemake 8 and 9; tests/test_interrupt.py checks
    it against a real run). Returns whether a marker was removed; does nothing outside
    a Snakemake workdir.
    """
    root = Path(workdir) / ".snakemake" / "incomplete"
    if not root.is_dir():
        return False
    encoded = base64.urlsafe_b64encode(os.fspath(output).encode()).decode()
    try:
        width = os.pathconf(root, "PC_NAME_MAX") or 255
    except (OSError, ValueError):
        width = 255
    parts = [encoded[i:i + width - 1] for i in range(0, len(encoded), width - 1)]
    marker = root.joinpath(*["@" + p for p in parts[:-1]], parts[-1])
    try:
        marker.unlink()
    except FileNotFoundError:
        return False
    for folder in marker.parents:  # Snakemake removes emptied '@' folders too
        if folder == root:
            break
        try:
            folder.rmdir()
        except OSError:
            break
    return True


def remove_partial(out: str | os.PathLike[str]) -> None:
    """Remove ``out`` and the atomic writer's temporary files beside it (``<name>.*.tmp``,
    ``loosejam.io.write_dataset``): what a job killed while writing ``out`` may leave."""
    out = Path(out)
    out.unlink(missing_ok=True)
    for tmp in out.parent.glob(f"{out.name}.*.tmp"):
        tmp.unlink(missing_ok=True)
