"""Bad input of every kind stops before any work, in one line naming the flag, key or file.

Three sources: the ``loosejam jam`` flags (the CLI, in process: a rejected call returns
2 long before a kernel could compile), the workflow's config (``check_workflow_config``,
what the Snakefile runs first) and the dataset files the rules read
(``loosejam.io.read_dataset``). One test per kind (issue #37: at least 20 kinds).
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from loosejam.__main__ import main
from loosejam.config import ConfigError
from loosejam.io import DamagedInput, read_dataset, write_dataset
from loosejam.preflight import box_side, check_workflow_config, min_particles

ROOT = Path(__file__).resolve().parents[1]
BINARY = ["--size-ratio", "0.8", "--x-small", "0.3", "--seed", "1"]

# (kind, flags before --out, the text the one error line must hold)
CLI_CASES = [
    ("n below the schema minimum", [*BINARY, "--n", "1"], "--n: 1 is less than the minimum of 2"),
    ("n too few for the box (mono)", ["--size-ratio", "1", "--x-small", "0", "--seed", "1",
                                      "--n", "9"], "--n 9 spheres are too few"),
    ("n too few for the box (binary)", [*BINARY, "--n", "13"], "allowed: N >= 14"),
    ("n beyond the memory", [*BINARY, "--n", "100000000000"], "GB, this machine has"),
    ("x_small rounds to no small sphere", ["--size-ratio", "0.8", "--x-small", "0.001",
                                           "--seed", "1", "--n", "64"],
     "--x-small X_s = 0.001 at N = 64 rounds to 0 small spheres"),
    ("x_small rounds to no large sphere", ["--size-ratio", "0.8", "--x-small", "0.999",
                                           "--seed", "1", "--n", "64"], "no large sphere"),
    ("seed negative", [*BINARY[:-2], "--seed", "-1", "--n", "64"], "--seed: -1 is less than"),
    ("seed beyond int32", [*BINARY[:-2], "--seed", "2147483648", "--n", "64"],
     "maximum of 2147483647"),
    ("size ratio zero", ["--size-ratio", "0", "--x-small", "0.3", "--seed", "1", "--n", "64"],
     "--size-ratio"),
    ("size ratio above one", ["--size-ratio", "1.5", "--x-small", "0.3", "--seed", "1",
                              "--n", "64"], "--size-ratio"),
    ("x_small above one", ["--size-ratio", "0.8", "--x-small", "1.5", "--seed", "1",
                           "--n", "64"], "--x-small"),
    ("unknown protocol setting", [*BINARY, "--n", "64", "--set", "sikn=1"], "--set"),
    ("quench below start", [*BINARY, "--n", "64", "--set", "quench_phi=0.3"],
     "quench_phi=0.3 is below phi_start=0.55"),
    ("set without =", [*BINARY, "--n", "64", "--set", "skin"], "expected key=value"),
    ("unknown protocol", [*BINARY, "--n", "64", "--protocol", "fast"], "--protocol"),
    ("unknown law", [*BINARY, "--n", "64", "--law", "hooke"], "--law"),
    ("distribution too wide", ["--distribution", "lognormal", "--polydispersity", "0.8",
                               "--seed", "1", "--n", "64"], "exceeds the supported"),
    ("fractions without diameters", ["--fractions", "0.5,0.5", "--seed", "1", "--n", "64"],
     "--diameters and --fractions go together"),
]


@pytest.mark.parametrize("flags, needle", [c[1:] for c in CLI_CASES],
                         ids=[c[0] for c in CLI_CASES])
def test_bad_jam_flag_is_one_line_naming_it_before_any_work(tmp_path, capsys, flags, needle):
    out = tmp_path / "p.nc"
    start = time.process_time()
    assert main(["jam", *flags, "--out", str(out)]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("loosejam jam: error: "), lines
    assert needle in lines[0], lines[0]
    assert not out.exists() and list(tmp_path.iterdir()) == []
    assert time.process_time() - start < 5.0  # no kernel compiled, no packing jammed


def _out_cases(tmp_path: Path):
    folder = tmp_path / "existing.nc"
    folder.mkdir()
    return {
        "existing folder": (folder, "is a folder"),
        "missing parent": (tmp_path / "nowhere" / "p.nc", "does not exist"),
        # /proc refuses new files even to root (a chmod 555 folder would not stop root)
        "read-only place": (Path("/proc/loosejam-p.nc"), "cannot write in /proc"),
    }


@pytest.mark.parametrize("kind", ["existing folder", "missing parent", "read-only place"])
def test_out_that_cannot_be_written_is_refused_before_the_packing(tmp_path, capsys, kind):
    out, needle = _out_cases(tmp_path)[kind]
    assert main(["jam", *BINARY, "--n", "64", "--out", str(out)]) == 2
    (line,) = capsys.readouterr().err.strip().splitlines()
    assert line.startswith(f"loosejam jam: error: --out {out}: ") and needle in line, line


def test_composition_that_rounds_says_what_was_made(tmp_path, capsys):
    out = tmp_path / "p.nc"
    assert main(["jam", "--size-ratio", "0.8", "--x-small", "0.1", "--seed", "1", "--n", "64",
                 "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert "X_s = 0.1 at N = 64 is 6 small spheres: the packing has X_s = 0.09375" in err
    with xr.open_dataset(out) as ds:
        assert ds.n_small.values.item() == 6


def test_not_converged_packing_has_its_own_exit_status_and_is_written(tmp_path, capsys):
    out = tmp_path / "p.nc"
    assert main(["jam", *BINARY, "--n", "64", "--set", "max_force_evaluations=3000",
                 "--out", str(out)]) == 3
    assert "not converged" in capsys.readouterr().out
    with xr.open_dataset(out) as ds:
        assert ds.status.values.item() == 1 and np.isnan(ds.phi_j.values.item())


def test_box_rule_is_the_minimum_image_at_the_densest_fraction():
    # Mono: L^3 = N pi / (6 phi) > 8 at phi = 0.74 first holds at N = 12 (48 phi/pi = 11.3).
    assert min_particles(1.0, 0.0) == 12
    assert box_side(11, 1.0, 0.0, 0.74) < 2.0 < box_side(12, 1.0, 0.0, 0.74)
    # Small spheres fill less volume: (0.8, 0.3) needs 14 spheres.
    assert min_particles(0.8, 0.3) == 14
    assert box_side(13, 0.8, 0.3, 0.74) < 2.0 < box_side(14, 0.8, 0.3, 0.74)


def _config(**over) -> dict:
    base = yaml.safe_load((ROOT / "config.yaml").read_text())
    for key, value in over.items():
        section, _, name = key.partition("__")
        if name:
            base[section][name] = value
        elif value is None:
            base.pop(section)
        else:
            base[section] = value
    return base


CONFIG_CASES = [
    ("no grid", dict(grid=None), "'grid': missing"),
    ("grid without seeds", dict(grid={"size_ratio": [0.9], "x_small": [0.1]}),
     "'grid.seeds': missing"),
    ("save_positions off the grid",
     dict(simulation__save_positions=[{"size_ratio": 0.85, "x_small": 0.4}]),
     "'simulation.save_positions.0': (R_r, X_s) = (0.85, 0.4) is not a grid point"),
    ("n_particles too few for the box", dict(simulation__n_particles=9),
     "'simulation.n_particles': 9 spheres are too few"),
    ("n_particles beyond the memory", dict(simulation__n_particles=10**11),
     "'simulation.n_particles': 100000000000 spheres need about"),
    ("unknown key", dict(simulation__n_particle=64), "unknown key(s) ['n_particle']"),
    ("negative seed", dict(grid={"size_ratio": [0.9], "x_small": [0.1], "seeds": [-1]}),
     "'grid.seeds.0'"),
]


@pytest.mark.parametrize("over, needle", [c[1:] for c in CONFIG_CASES],
                         ids=[c[0] for c in CONFIG_CASES])
def test_bad_workflow_config_is_one_line_naming_the_key(over, needle):
    with pytest.raises(ConfigError) as info:
        check_workflow_config(_config(**over))
    message = str(info.value)
    assert "\n" not in message and needle in message, message


def test_the_committed_configs_pass_the_workflow_checks():
    assert check_workflow_config(_config())["grid"]["seeds"] == [1, 2, 3, 4, 5]
    ci = yaml.safe_load((ROOT / "tests" / "config_ci.yaml").read_text())
    merged = _config(**{k: v for k, v in ci.items() if k not in ("simulation",)})
    merged["simulation"].update(ci["simulation"])
    assert check_workflow_config(merged)["simulation"]["n_particles"] == 256


def _netcdf(path: Path) -> Path:
    ds = xr.Dataset({"phi_j": (("Rr",), [0.64])}, coords={"Rr": [0.9]})
    return write_dataset(ds, path)


FILE_CASES = {
    "garbage": lambda p: p.write_bytes(b"not a netCDF file\n" * 50),
    "truncated": lambda p: p.write_bytes(_netcdf(p).read_bytes()[:300]),
    "empty": lambda p: p.write_bytes(b""),
    "html error page": lambda p: p.write_text("<html><body>502 Bad Gateway</body></html>"),
}


@pytest.mark.parametrize("kind", sorted(FILE_CASES))
def test_damaged_dataset_is_named_in_one_line_and_removed(tmp_path, kind):
    path = tmp_path / "phi_rcp.nc"
    FILE_CASES[kind](path)
    with pytest.raises(DamagedInput) as info:
        read_dataset(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{path} is unreadable (")
    assert message.endswith("removed; rerun snakemake to rebuild it")
    assert not path.exists()


def test_readable_dataset_loads_and_a_missing_one_is_not_damage(tmp_path):
    path = _netcdf(tmp_path / "ok.nc")
    assert float(read_dataset(path).phi_j[0]) == 0.64 and path.exists()
    with pytest.raises(FileNotFoundError):
        read_dataset(tmp_path / "absent.nc")
    assert os.path.exists(path)
