"""The one plotting style of loosejam, and the one writer of figure files.

Style: single-column width (3.4 in, a two-column journal's column; 7.0 in for a
full-width figure), 8 pt text, the Okabe-Ito colour-blind-safe palette for lines
and markers, and a diverging map centred on Delta = 0 for maps of Delta (blue =
below mono, the valley; red = above).

Files: ``save(fig, stem, provenance)`` writes ``stem.pdf`` and ``stem.png`` that are
byte-identical across reruns of the same data and code: no timestamps (PDF
CreationDate removed, no PNG time chunk), fixed DPI, fixed metadata. The provenance
(git commit, config hash; from the datasets' attributes) goes into the PDF's Subject
and Keywords and into PNG text chunks.
"""

from __future__ import annotations

import hashlib
import os
import tempfile
from collections.abc import Mapping
from contextlib import contextmanager
from pathlib import Path

import matplotlib as mpl

mpl.use("Agg")  # files only: never a window (Snakemake jobs and CI have no display)

import matplotlib.pyplot as plt
from matplotlib.colors import Normalize

from ..io import umask_mode

COLUMN_WIDTH = 3.4
FULL_WIDTH = 7.0
DPI = 300

#: Okabe & Ito (2008), "Color Universal Design": distinguishable under the common
#: colour-vision deficiencies. Black first for the reference (mono) quantities.
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky_blue": "#56B4E9",
    "bluish_green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish_purple": "#CC79A7",
}
#: order of the line colours (one per R_r).
PALETTE = [OKABE_ITO[k] for k in ("blue", "vermillion", "bluish_green", "orange",
                                  "reddish_purple", "sky_blue", "black")]
#: diverging map for Delta (ColorBrewer RdBu, colour-blind safe), blue = negative.
DIVERGING_CMAP = "RdBu_r"

RC = {
    "font.size": 8,
    "axes.labelsize": 8,
    "axes.titlesize": 8,
    "legend.fontsize": 6.5,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "font.family": "DejaVu Sans",
    "mathtext.fontset": "dejavusans",
    "axes.linewidth": 0.6,
    "lines.linewidth": 1.1,
    "lines.markersize": 3.5,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "legend.frameon": False,
    "axes.prop_cycle": mpl.cycler(color=PALETTE),
    "savefig.dpi": DPI,
    "figure.dpi": 100,
    "pdf.fonttype": 42,
    "svg.hashsalt": "loosejam",
    "path.simplify": False,
}

#: labels in the paper's symbols.
LABELS = {
    "Rr": r"$R_r = d_s/d_l$",
    "Xs": r"$X_s$",
    "phi_s": r"$\phi_s$",
    "delta": r"$\Delta\bar{\phi}^b_{RCP}$",
    "r": r"$r/d_l$",
    "p": r"$p(r)$",
}


@contextmanager
def house_style():
    """Context in which every figure of loosejam is drawn (rcParams of ``RC``)."""
    with mpl.rc_context(RC):
        yield


def symmetric_norm(values, floor: float = 1e-4) -> Normalize:
    """Linear norm on [-m, m], m = max |values| (at least ``floor``): 0 is the centre."""
    import numpy as np

    finite = np.abs(np.asarray(values, dtype=float))
    finite = finite[np.isfinite(finite)]
    m = max(float(finite.max()) if finite.size else 0.0, floor)
    return Normalize(vmin=-m, vmax=m)


def config_hash(config_json: str) -> str:
    """First 16 hex digits of the SHA-256 of the resolved config's JSON string."""
    return hashlib.sha256(config_json.encode()).hexdigest()[:16]


def provenance_from_attrs(attrs: Mapping[str, object]) -> dict[str, str]:
    """Provenance of a figure from a dataset's global attributes (io.provenance_attrs)."""
    config_json = str(attrs.get("config_json", ""))
    # code_digest names the code that made the dataset (io.provenance_attrs); datasets
    # written before it carry the checkout's git_commit instead.
    made_by = ("code_digest", str(attrs["code_digest"])) if "code_digest" in attrs else \
        ("git_commit", str(attrs.get("git_commit", "unknown")))
    return {
        made_by[0]: made_by[1],
        "config_sha256": config_hash(config_json) if config_json else "none",
        "source": str(attrs.get("source", "loosejam")),
        "config_json": config_json,
    }


def made_by_line(provenance: Mapping[str, str]) -> str:
    """The comment line of a table that names the code it was made by:
    ``# code_digest: ...`` (``# git_commit: ...`` for datasets made before it)."""
    key = "code_digest" if "code_digest" in provenance else "git_commit"
    return f"# {key}: {provenance.get(key, 'unknown')}"


def save(fig, stem: str | Path, provenance: Mapping[str, str]) -> list[Path]:
    """Write ``stem.pdf`` and ``stem.png``, byte-stable, with provenance; close ``fig``.

    ``provenance``: ``config_sha256`` and ``code_digest`` (or, for datasets made
    before it, ``git_commit``; see ``provenance_from_attrs``); every item also goes
    into the PNG as a text chunk. The metadata holds no date and names no machine
    (CreationDate/ModDate/Producer off, fixed Software), so the same figure drawn
    again gives the same bytes. Returns the two paths. Raises ValueError if a key is
    missing.
    """
    made_by = next((k for k in ("code_digest", "git_commit") if k in provenance), None)
    for key in (made_by or "code_digest", "config_sha256"):
        if key not in provenance:
            raise ValueError(f"provenance must hold {key!r}, got keys {sorted(provenance)}")
    stem = Path(stem)
    stem.parent.mkdir(parents=True, exist_ok=True)
    label = "code" if made_by == "code_digest" else "git"
    summary = f"{label} {provenance[made_by]}; config sha256 {provenance['config_sha256']}"
    creator = f"{provenance.get('source', 'loosejam')} (matplotlib {mpl.__version__})"
    pdf_meta = {
        "Title": stem.name,
        "Subject": summary,
        "Keywords": summary,
        "Creator": creator,
        "Producer": None,
        "CreationDate": None,
        "ModDate": None,
    }
    png_meta = {"Title": stem.name, "Software": creator, "Description": summary}
    png_meta.update({k: str(v) for k, v in sorted(provenance.items())})
    pdf, png = stem.with_suffix(".pdf"), stem.with_suffix(".png")
    with house_style():
        fig.savefig(pdf, metadata=pdf_meta)
        fig.savefig(png, metadata=png_meta, dpi=DPI)
    plt.close(fig)
    return [pdf, png]


def write_text_lines(path: str | Path, lines: list[str]) -> Path:
    """Write ``lines`` (LF-terminated) to ``path`` atomically, mode as the umask says;
    returns the path.

    A crash leaves either the old file or the new one, never half a table. Raises
    OSError as the file system does.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="\n") as handle:
            handle.write("\n".join(lines) + "\n")
        os.chmod(tmp, umask_mode())  # mkstemp makes it 0600 whatever the umask
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
