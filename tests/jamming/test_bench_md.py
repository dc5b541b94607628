"""The damped-compression benchmark: its recount, its pairing, its cache and its CLI."""

import math
import re

import numpy as np
import pytest

from loosejam.bench import md as bench
from loosejam.jamming.packing import composition, initial_state, set_phi
from loosejam.jamming.protocols import Driver, settings_for
from loosejam.jamming.protocols.paper_md import md_outcomes

#: a compression that jams quickly at N = 128 (the dynamics tests' FAST settings)
FAST = {"max_force_evaluations": 3_000_000, "md_probe_every": 4}


def _trace(seed=1):
    settings = settings_for({"protocol": "paper_md_z6", "md_strain_rate": 1e-4, **FAST})
    state = initial_state(composition(128, 1.0, 0.0), seed, settings.phi_start)
    set_phi(state, settings.phi_start)
    driver = Driver(settings)
    driver.minimise(state, decide=True)
    md_outcomes(driver, state)
    return driver.md_trace, settings


def test_recount_at_the_protocols_threshold_is_the_protocols_curve():
    trace, settings = _trace()
    phi, z = bench._curve(trace, settings.md_h_min)
    phi_ref, z_ref = trace.arrays("relaxed")
    np.testing.assert_array_equal(phi, phi_ref)
    np.testing.assert_array_equal(z, z_ref)
    # a higher threshold counts fewer pairs at every probe, a lower one more
    _, z_hi = bench._curve(trace, 10 * settings.md_h_min)
    _, z_lo = bench._curve(trace, 0.1 * settings.md_h_min)
    assert np.all(z_hi <= z) and np.all(z_lo >= z) and z_hi.sum() < z_lo.sum()


def test_record_is_the_protocols_stops_and_cache_resumes(tmp_path, monkeypatch, capsys):
    point, rate = (1.0, 0.0), 1e-4
    record = bench._run_one(point, 1, 128, rate, FAST, tmp_path, "src")
    trace, _ = _trace()
    assert record["z6"] == trace.z6() and record["knee"] == trace.knee()
    assert record["naive_z6"] == trace.z6("naive")
    assert record["z6"] <= record["z6_h*10"] or math.isnan(record["z6_h*10"])
    # the stop's probe: Z = 6 reached there, with a positive pressure and overlap
    assert record["p_z6"] > 0 and 0 < record["h_z6"] < 0.05
    assert len(list(tmp_path.glob("*.json"))) == 1
    # the probes only measure: a compression without them has the same naive curve
    naive = bench.naive_record(point, 1, 128, rate, FAST)
    assert naive["naive_z6"] == record["naive_z6"] and naive["evals"] < record["evals"]
    assert naive["p_naive_z6"] > record["p_z6"]  # the moving state's viscous stress
    monkeypatch.setattr(bench, "compression_record", lambda *a: pytest.fail("not cached"))
    assert bench._run_one(point, 1, 128, rate, FAST, tmp_path, "src") == record
    # another engine source is another compression
    with pytest.raises(pytest.fail.Exception):
        bench._run_one(point, 1, 128, rate, FAST, tmp_path, "other")


def test_summary_pairs_delta_by_seed_and_reports_the_slowest_rate_step(capsys):
    seeds, rates = [1, 2], [1e-4, 1e-5]
    mono, other = (1.0, 0.0), (0.9, 0.1)
    records = {}
    for s in seeds:
        for r in rates:
            base = {k: 0.63 + 1e-3 * s for k in bench.STOPS}
            records[mono, s, r] = base
            # other = mono * (1 + 2e-3) at every seed: paired Delta exactly 2e-3, SE 0
            records[other, s, r] = {k: v * (1 + 2e-3) for k, v in base.items()}
    records[mono, 1, 1e-5] = {**records[mono, 1, 1e-5], "z6": 0.63 + 1e-3 + 4e-4}
    worst = bench.summarise(records, [mono, other], seeds, rates)
    out = capsys.readouterr().out
    delta = re.search(r"delta Rr=0.9000 Xs=0.1000 rate=0.0001 stop=z6: delta=(\S+) se=(\S+)",
                      out)
    assert float(delta.group(1)) == pytest.approx(2e-3, rel=1e-9)
    assert float(delta.group(2)) == pytest.approx(0.0, abs=1e-12)
    # mono z6 moved by +4e-4 on seed 1 and 0 on seed 2 between the rates: mean 2e-4
    assert worst == pytest.approx(2e-4, rel=1e-6)
    assert "rate_step Rr=1.0000 Xs=0.0000 stop=z6 0.0001->1e-05: change=+2.00e-04" in out


def test_cli_rejects_bad_rates_and_settings_before_any_work(capsys):
    with pytest.raises(SystemExit):
        bench.main(["--rates", "1e-4,-1"])
    assert "every rate a finite number > 0" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        bench.main(["--set", "md_strain_rat=1e-5"])
    assert "--set" in capsys.readouterr().err
