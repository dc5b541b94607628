"""The protocol benchmark: --jobs gives the serial table, --bisect-tol and --cache work."""

import re

import numpy as np
import pytest

from loosejam.bench import jam as bench
from loosejam.jamming.protocols import DEFAULTS


def _table(capsys, jobs):
    bench.compare([(1.0, 0.0), (0.9, 0.5)], [1, 2], 32,
                  ("extrapolate/quench", "extrapolate/compress"), jobs=jobs)
    out = capsys.readouterr().out
    phis = sorted(re.findall(r"(Rr=\S+ Xs=\S+ seed=\d+ .*?): status=ok phi_j=(\S+)", out))
    summary = [re.sub(r" cpu_median=\S+", "", line)
               for line in out.splitlines() if line.startswith("protocol=")]
    return phis, summary


def test_compare_parallel_equals_serial(capsys):
    serial = _table(capsys, 1)
    parallel = _table(capsys, 2)
    assert len(serial[0]) == 8 and len(serial[1]) == 4
    # same packings, bit for bit (printed to 7 digits), same summary apart from CPU time
    assert parallel == serial


def test_cli_rejects_bad_jobs(capsys):
    with pytest.raises(SystemExit):
        bench.main(["compare", "--jobs", "0"])
    assert "--jobs must be >= 1, got 0" in capsys.readouterr().err


@pytest.mark.parametrize("flag, value", [("--seeds", "1..8"), ("--points", "0.9")])
def test_cli_rejects_a_malformed_list_before_any_work(capsys, flag, value):
    with pytest.raises(SystemExit) as exit_info:
        bench.main(["compare", flag, value])
    assert exit_info.value.code == 2  # argparse's usage error, not a traceback
    err = capsys.readouterr().err
    assert "--seeds/--points" in err and "study=" not in err


def test_bisect_tol_is_passed_to_the_bisection(capsys):
    bench.compare([(1.0, 0.0)], [1], 32, ("bisect",), bisect_tol=1e-3)
    out = capsys.readouterr().out
    line = next(x for x in out.splitlines() if "'bisect'" in x)
    assert "'bisect_tol': 0.001" in line
    # the reported uncertainty is half the final bracket, below half the tolerance
    err = float(line.split(" err=")[1].split()[0])
    assert 0 < err <= 5e-4


def test_cache_makes_the_comparison_resumable(capsys, tmp_path, monkeypatch):
    args = ([(1.0, 0.0)], [1, 2], 32, ("extrapolate/quench",))
    bench.compare(*args, cache=tmp_path)
    first = capsys.readouterr().out
    assert len(list(tmp_path.glob("*.json"))) == 2 and not list(tmp_path.glob("*.tmp"))
    calls = []
    real = bench._jam
    monkeypatch.setattr(bench, "_jam", lambda *a: calls.append(a) or real(*a))
    bench.compare(*args, cache=tmp_path)
    assert calls == [] and capsys.readouterr().out == first  # read back, CPU times included
    # another setting is another packing: run, not read
    bench.compare(*args, bisect_tol=1e-3, cache=tmp_path)  # bisect not among protocols
    assert calls == []
    bench.compare([(1.0, 0.0)], [1, 2], 32, ("bisect",), bisect_tol=1e-3, cache=tmp_path)
    assert len(calls) == 2 and len(list(tmp_path.glob("*.json"))) == 4


def test_delta_lines_are_paired_by_seed(capsys):
    # Brute force from the printed packings: Delta = phi(point) - phi(mono) per seed,
    # averaged; the offset shift is Delta minus the reference protocol's Delta.
    bench.compare([(1.0, 0.0), (0.9, 0.5)], [1, 2, 3], 32,
                  ("extrapolate/quench", "extrapolate/compress"))
    out = capsys.readouterr().out
    phi = {(rr, "preparation': 'compress" in cfg, int(seed)): float(p) for rr, seed, cfg, p in
           re.findall(r"Rr=(\S+) Xs=\S+ seed=(\d+) (\{.*?\}): status=ok phi_j=(\S+)", out)}
    lines = {m[0]: (float(m[1]), float(m[2]), float(m[3])) for m in re.findall(
        r"delta protocol=(\S+) Rr=0.9 Xs=0.5 n=32: delta=(\S+) delta_sem=(\S+) "
        r"offset_shift=(\S+)", out)}

    def delta(compress):
        return np.array([phi["0.9000", compress, s] - phi["1.0000", compress, s]
                         for s in (1, 2, 3)])

    for name, compress in (("extrapolate/quench", False), ("extrapolate/compress", True)):
        mean, sem, shift = lines[name]
        d = delta(compress)
        assert mean == pytest.approx(d.mean(), rel=1e-2, abs=1e-6)
        assert sem == pytest.approx(d.std(ddof=1) / np.sqrt(3), rel=5e-2, abs=1e-6)
        assert shift == pytest.approx((d - delta(False)).mean(), rel=1e-2, abs=1e-6)
    assert lines["extrapolate/quench"][2] == 0.0  # the reference against itself


def test_set_overrides_reach_physics_and_bad_ones_fail_first(capsys):
    bench.main(["physics", "--n", "32", "--seeds", "1", "--points", "mono",
                "--set", "pressure_floor=1e-4"])
    coarse = capsys.readouterr().out
    bench.main(["physics", "--n", "32", "--seeds", "1", "--points", "mono"])
    default = capsys.readouterr().out
    # the floor is reached: the final pressure line differs, phi_J moves with the fit
    assert "pressure_floor" in coarse and coarse != default
    with pytest.raises(SystemExit):
        bench.main(["physics", "--set", "pressure_floor=-1"])
    assert "pressure_floor" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        bench.main(["precision", "--set", "pressure_floor=1e-7"])
    assert "--set applies to cost, physics and evals" in capsys.readouterr().err


def test_precision_summarises_the_printed_changes_per_notch(capsys):
    bench.precision([(1.0, 0.0)], [1, 2], 32)
    out = capsys.readouterr().out
    changes = {}
    for name, value in re.findall(r"change\[(\S+)\] .*: (\S+)", out):
        changes.setdefault(name, []).append(float(value))
    notches = {m[0]: (float(m[1]), float(m[2]), int(m[3])) for m in re.findall(
        r"notch name=(\S+) max_abs=(\S+) mean=(\S+) sd=\S+ packings=(\d+)", out)}
    assert set(notches) == set(changes) and len(changes) == len(bench.NOTCHES) - 1
    for name, values in changes.items():
        d = np.array(values)
        assert notches[name] == (pytest.approx(np.abs(d).max(), rel=1e-2, abs=1e-14),
                                 pytest.approx(d.mean(), rel=0.1, abs=1e-14), 2)
    # the path knob (another decompression ladder) is reported but not a precision notch
    worst = float(re.search(r"max_abs_change=(\S+)", out)[1])
    assert worst == pytest.approx(max(notches[k][0] for k in notches
                                      if k != "steps_per_decade+1"), rel=1e-2, abs=1e-14)


def test_evals_study_ends_with_the_median_of_its_packings(capsys):
    # Brute force from the printed packings: the last line is the median of their
    # force evaluations, the two lines before it the median CPU time and the most
    # capped minimisations of any packing.
    bench.main(["evals", "--n", "48", "--seeds", "1,2,3", "--points", "mono,0.9:0.1"])
    lines = capsys.readouterr().out.strip().splitlines()
    packings = [dict(re.findall(r"(\w+)=(\S+)", line.split(":", 1)[1]))
                for line in lines if line.startswith("packing ")]
    assert len(packings) == 6 and all(p["status"] == "ok" for p in packings)
    evals = sorted(int(p["evals"]) for p in packings)
    assert lines[-1] == f"evals_per_packing_median={0.5 * (evals[2] + evals[3]):.10g}"
    cpu = sorted(float(p["cpu"]) for p in packings)
    assert float(lines[-3].split("=")[1]) == pytest.approx(0.5 * (cpu[2] + cpu[3]), abs=0.06)
    assert lines[-2] == f"capped_minimisations_max={max(int(p['capped']) for p in packings)}"


def test_counting_only_real_contacts_stops_the_paper_rule_no_earlier(capsys):
    # fewer pairs counted (only overlaps above the energy tolerance's) -> Z = 6 later
    bench.compare([(1.0, 0.0)], [1, 2], 32, ("paper_z6", "paper_z6/above_h_min"))
    out = capsys.readouterr().out
    rows = re.findall(r"seed=(\d+) \{'protocol': 'paper_z6'(, 'paper_z6_count': "
                      r"'above_h_min')?\}: status=ok phi_j=(\S+)", out)
    phi = {(seed, bool(above)): float(value) for seed, above, value in rows}
    assert len(phi) == 4
    for seed in ("1", "2"):
        assert phi[seed, True] >= phi[seed, False]


def test_cache_key_holds_the_effective_settings():
    # a default spelt out is the same entry; a changed default would be a new one
    assert bench.settings_key({}) == bench.settings_key(
        {"force_tol": DEFAULTS["force_tol"]})
    assert bench.settings_key({})["force_tol"] == DEFAULTS["force_tol"]
    # the damped compression's knobs key only its own entries
    assert not any(k.startswith("md_") for k in bench.settings_key({}))
    md = bench.settings_key({"protocol": "paper_md_z6"})
    assert md["md_relax_max_steps"] == DEFAULTS["md_relax_max_steps"]
