"""Figures on synthetic datasets: non-empty files, byte-stable reruns, provenance, p(r)."""

import os
import subprocess
import sys
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
import xarray as xr
from PIL import Image

from loosejam.analysis import (
    SHELL_NAMES,
    pair_correlation_panels,
    seed_averaged_pair_correlation,
    shell_peaks,
    valley_verdict,
)
from loosejam.figures import (
    figure_1a,
    figure_1b,
    figure_2,
    make_figures,
    provenance_from_attrs,
    save,
    write_valley_csv,
)
from loosejam.figures.fig1 import resolved_zero_lines
from loosejam.workflow.grid import write_pair_correlation, write_valley

from .synthetic import (
    ATTRS,
    packing_dataset,
    phi_rcp_dataset,
    theory_dataset,
)

PROVENANCE = provenance_from_attrs(ATTRS)
PANELS = [(0.85, 0.0), (0.85, 0.05)]


def _fig2_data():
    packings = {p: [packing_dataset(*p, seed=s) for s in (1, 2)] for p in PANELS}
    return pair_correlation_panels(PANELS, packings, r_max=3.2, bin_width=0.05)


def _render_all(out: Path) -> list[Path]:
    ds, theory = phi_rcp_dataset(), theory_dataset()
    files = save(figure_1a(ds, theory), out / "fig1a", PROVENANCE)
    files += save(figure_1b(ds, theory, valley_verdict(ds), PANELS), out / "fig1b", PROVENANCE)
    files += save(figure_2(_fig2_data()), out / "fig2", PROVENANCE)
    files.append(write_valley_csv(valley_verdict(ds), out / "valley.csv", PROVENANCE, "x"))
    return files


def test_backend_is_agg():
    assert matplotlib.get_backend().lower() == "agg"


def test_figures_render_to_non_empty_pdf_and_png(tmp_path):
    files = _render_all(tmp_path)
    assert [f.name for f in files] == ["fig1a.pdf", "fig1a.png", "fig1b.pdf", "fig1b.png",
                                       "fig2.pdf", "fig2.png", "valley.csv"]
    for f in files:
        assert f.stat().st_size > 1000 or f.suffix == ".csv"
        if f.suffix == ".pdf":
            assert f.read_bytes().startswith(b"%PDF")
        if f.suffix == ".png":
            with Image.open(f) as image:
                assert image.size[0] > 500 and image.size[1] > 300


def test_rerun_is_byte_identical(tmp_path):
    first, second = _render_all(tmp_path / "a"), _render_all(tmp_path / "b")
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_provenance_is_in_the_files_and_no_timestamp(tmp_path):
    pdf, png = save(figure_2(_fig2_data()), tmp_path / "fig2", PROVENANCE)
    with Image.open(png) as image:
        text = image.text
    assert text["git_commit"] == ATTRS["git_commit"]
    assert text["config_sha256"] == PROVENANCE["config_sha256"]
    assert text["config_json"] == ATTRS["config_json"]
    raw = pdf.read_bytes()
    assert ATTRS["git_commit"].encode() in raw
    assert b"CreationDate" not in raw and b"ModDate" not in raw
    with pytest.raises(ValueError, match="config_sha256"):
        save(figure_2(_fig2_data()), tmp_path / "x", {"git_commit": "abc"})


def test_valley_csv_reads_back_with_the_verdict(tmp_path):
    ds = phi_rcp_dataset()
    path = write_valley_csv(valley_verdict(ds), tmp_path / "valley.csv", PROVENANCE, "line")
    lines = path.read_text().splitlines()
    assert lines[1] == f"# git_commit: {ATTRS['git_commit']}"
    assert lines[2] == f"# config_sha256: {PROVENANCE['config_sha256']}"
    table = pd.read_csv(path, comment="#")
    assert list(table.columns) == ["Rr", "Xs", "phi_s", "n_seeds", "delta", "delta_err",
                                   "t_stat", "p_value", "significant"]
    assert len(table) == ds.sizes["Rr"] * ds.sizes["Xs"]
    row = table[(table.Rr == 0.9) & (table.Xs == 0.05)].iloc[0]
    assert bool(row.significant) and row.delta == pytest.approx(float(ds.delta.sel(
        Rr=0.9, Xs=0.05)), rel=1e-6)


def test_pair_correlation_is_in_units_of_the_packings_large_diameter():
    data = _fig2_data()
    # r_max lowered to half the box in d_l: fcc(3) has L = 3 sqrt(2) nn.
    assert data.attrs["r_max"] == pytest.approx(1.5 * np.sqrt(2.0), rel=1e-12)
    first = data.peak_position.sel(shell="contact").values
    np.testing.assert_allclose(first, 1.0, atol=0.02)  # FCC contact shell at r = d_l
    assert bool(data.n_packings.values.tolist() == [2, 2])


def test_seed_average_of_identical_packings_equals_one_packing():
    one = packing_dataset(0.85, 0.0, seed=3)
    r1, g1 = seed_averaged_pair_correlation([one], 2.0, 0.05)
    r2, g2 = seed_averaged_pair_correlation([one, one.copy()], 2.0, 0.05)
    np.testing.assert_array_equal(r1, r2)
    np.testing.assert_allclose(g1, g2, rtol=1e-14)
    with pytest.raises(ValueError, match="packings"):
        seed_averaged_pair_correlation([], 2.0, 0.05)


def _split_second_layer(r, sqrt3_height, two_height):
    return (1.0 + 5 * np.exp(-((r - 1.0) / 0.02) ** 2)
            + sqrt3_height * np.exp(-((r - 1.73) / 0.05) ** 2)
            + two_height * np.exp(-((r - 2.0) / 0.05) ** 2)
            + 0.4 * np.exp(-((r - 2.6) / 0.1) ** 2))


@pytest.mark.parametrize(("sqrt3_height", "two_height"), [(0.8, 1.2), (1.2, 0.8)])
def test_shell_peaks_find_both_second_layer_subpeaks_whichever_is_higher(sqrt3_height,
                                                                         two_height):
    # Figure 2 used to label only the higher sub-peak: 1.96 in some panels, 1.74 in others.
    r = np.arange(0.005, 3.0, 0.01)
    g = _split_second_layer(r, sqrt3_height, two_height)
    peaks = shell_peaks(r, g)
    assert list(SHELL_NAMES) == ["contact", "second_sqrt3", "second_2", "third"]
    np.testing.assert_allclose(peaks, [1.0, 1.73, 2.0, 2.6], atol=0.01)


def test_figure_2_writes_both_subpeak_labels_in_every_panel():
    r = np.arange(0.01, 3.2, 0.02)
    curves = [_split_second_layer(r, 0.8, 1.2), _split_second_layer(r, 1.2, 0.8)]
    peaks = [shell_peaks(r, g) for g in curves]
    data = xr.Dataset(
        {"pair_correlation": (("panel", "r"), np.array(curves)),
         "peak_position": (("panel", "shell"), np.array(peaks)),
         "n_packings": ("panel", [2, 2])},
        coords={"r": r, "shell": list(SHELL_NAMES), "Rr": ("panel", [0.85, 0.85]),
                "Xs": ("panel", [0.05, 0.5])},
        attrs={"r_max": 3.2, "bin_width": 0.02})
    fig = figure_2(data)
    for ax in fig.axes[:2]:
        labels = sorted(float(t.get_text()) for t in ax.texts if t.get_text()[0].isdigit())
        np.testing.assert_allclose(labels, [1.0, 1.73, 2.0, 2.6], atol=0.011)
    plt.close(fig)


def test_dem_zero_line_is_drawn_only_beside_a_resolved_point():
    xs, rr = np.array([0.0, 0.1, 0.2, 0.3]), np.array([0.8, 0.9, 1.0])
    z = np.ones((3, 4))
    z[1, 1] = -1.0  # one negative cell: the contour closes a loop around it
    noisy = np.zeros_like(z, dtype=bool)
    assert resolved_zero_lines(xs, rr, z, noisy) == []
    resolved = noisy.copy()
    resolved[1, 1] = True
    lines = resolved_zero_lines(xs, rr, z, resolved)
    vertices = np.concatenate(lines)
    # the loop crosses the four edges out of (0.9, 0.1) at their midpoints
    expected = {(0.05, 0.9), (0.15, 0.9), (0.1, 0.85), (0.1, 0.95)}
    assert {tuple(np.round(v, 12)) for v in vertices} == expected
    # significant only on the positive side of one edge: only that crossing is resolved,
    # and a single resolved vertex makes no segment
    one_side = noisy.copy()
    one_side[1, 2] = True
    assert resolved_zero_lines(xs, rr, z, one_side) == []
    with pytest.raises(ValueError, match="shape"):
        resolved_zero_lines(xs, rr, z[:2], noisy)


def test_figure_1b_draws_the_zero_line_around_the_significant_point_only():
    # synthetic: (0.9, 0.05) is significantly negative; make (0.85, 0.05) negative too,
    # but within its noise: the contour around it (y = 0.85 crossings) is not drawn.
    ds = phi_rcp_dataset()
    ds["delta"] = ds.delta.where(~((ds.Rr == 0.85) & (ds.Xs == 0.05)), -1e-6)
    verdict = valley_verdict(ds)
    assert not bool(verdict.significant.sel(Rr=0.85, Xs=0.05))
    fig = figure_1b(ds, theory_dataset(), verdict)
    dotted = [ln for ln in fig.axes[0].get_lines() if ln.get_linestyle() == ":"]
    assert len(dotted) == 1
    y = dotted[0].get_ydata()
    assert y.size == 3 and np.all(np.abs(y - 0.85) > 0.04)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any(r"DEM (beside $|\Delta| > 2$ SE)" in t for t in labels)
    plt.close(fig)
    noisy = ds.copy()
    noisy["delta"] = ds.delta.where(~((ds.Rr == 0.9) & (ds.Xs == 0.05)), -1e-6)
    fig = figure_1b(noisy, theory_dataset(), valley_verdict(noisy))
    assert [ln for ln in fig.axes[0].get_lines() if ln.get_linestyle() == ":"] == []
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("DEM (not resolved)" in t for t in labels)
    plt.close(fig)


def _pipeline_datasets(tmp_path):
    """The figures rule's inputs as the workflow's steps write them."""
    ds, theory = phi_rcp_dataset(), theory_dataset()
    ds.to_netcdf(tmp_path / "phi_rcp.nc")
    theory.to_netcdf(tmp_path / "theory.nc")
    files = []
    for seed in (1, 2):
        path = tmp_path / f"Rr~0.85_Xs~0.05_seed~{seed}.nc"
        packing_dataset(0.85, 0.05, seed).to_netcdf(path)
        files.append(path)
    panels = [{"size_ratio": 0.85, "x_small": 0.05, "packing": [0.85, 0.05]},
              {"size_ratio": 0.85, "x_small": 0.0, "packing": [1.0, 0.0]}]
    write_valley(tmp_path / "phi_rcp.nc", tmp_path / "valley.nc")
    write_pair_correlation(files, panels, tmp_path / "pair_correlation.nc", bin_width=0.05)
    return [tmp_path / name for name in ("phi_rcp.nc", "theory.nc", "valley.nc",
                                         "pair_correlation.nc")]


def test_analysis_steps_write_the_datasets_the_figures_draw(tmp_path, capsys):
    inputs = _pipeline_datasets(tmp_path)
    err = capsys.readouterr().err
    assert "min Delta" in err and "2 packings" in err and "0 packings" in err
    with xr.open_dataset(inputs[2]) as verdict:
        assert verdict.significant.dtype == bool and verdict.is_mono.dtype == bool
        assert "min Delta" in verdict.attrs["summary"]
        assert verdict.attrs["git_commit"] == ATTRS["git_commit"]
        expected = valley_verdict(phi_rcp_dataset())
        for name in ("delta", "delta_err", "t_stat", "p_value", "significant", "phi_mono"):
            np.testing.assert_array_equal(verdict[name].values, expected[name].values)
    with xr.open_dataset(inputs[3]) as data:
        assert data.n_packings.values.tolist() == [2, 0]
        assert list(data.shell.values) == list(SHELL_NAMES)
        assert data.pair_correlation.attrs["long_name"] and data.r.attrs["units"] == "d_l"
        np.testing.assert_allclose(data.peak_position.sel(shell="contact")[0], 1.0, atol=0.02)


def test_make_figures_draws_the_datasets_byte_identically_to_in_memory(tmp_path):
    inputs = _pipeline_datasets(tmp_path)
    written = make_figures(*inputs, tmp_path / "figures")
    assert {p.name for p in written} == {"fig1a.pdf", "fig1a.png", "fig1b.pdf", "fig1b.png",
                                         "fig2.pdf", "fig2.png", "valley.csv"}
    # the same figures drawn from the in-memory analysis: the files do not differ
    ds, theory = phi_rcp_dataset(), theory_dataset()
    packings = {(0.85, 0.05): [packing_dataset(0.85, 0.05, s) for s in (1, 2)]}
    points = [(0.85, 0.05), (0.85, 0.0)]
    data = pair_correlation_panels(points, packings, r_max=3.2, bin_width=0.05)
    direct = tmp_path / "direct"
    save(figure_2(data), direct / "fig2", PROVENANCE)
    save(figure_1b(ds, theory, valley_verdict(ds), points), direct / "fig1b", PROVENANCE)
    for name in ("fig2.pdf", "fig2.png", "fig1b.pdf", "fig1b.png"):
        assert (direct / name).read_bytes() == (tmp_path / "figures" / name).read_bytes(), name


def test_figures_never_import_the_engine_theory_or_analysis(tmp_path):
    inputs = _pipeline_datasets(tmp_path)
    code = (
        "import sys\n"
        "from loosejam.figures import make_figures, make_accuracy_figure\n"
        f"make_figures(*{[str(p) for p in inputs]!r}, {str(tmp_path / 'out')!r})\n"
        "bad = sorted(m for m in sys.modules if m.startswith(('loosejam.dem', "
        "'loosejam.theory', 'loosejam.analysis', 'loosejam.jamming')) or m == 'numba')\n"
        "assert not bad, bad\n"
        "print('figures-only', len(sys.modules))\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, check=False, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "figures-only" in done.stdout
    assert (tmp_path / "out" / "fig2.png").stat().st_size > 1000
